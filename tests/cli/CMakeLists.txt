fingerforge_test_module(cli FIRST "Interrupted.*:DemoCli.DemoJobRunsEndToEnd" fingerforge_design fingerforge_store nlohmann_json::nlohmann_json SQLite::SQLite3)
target_compile_definitions(cli_tests PRIVATE FINGERFORGE_EXE_DEFAULT="$<TARGET_FILE:fingerforge_cli>")
