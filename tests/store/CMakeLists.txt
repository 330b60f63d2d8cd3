fingerforge_test_module(store fingerforge_store SQLite::SQLite3)
