# The SQLite results store with provenance (issue 4 item 6).
fingerforge_module(store
  store.cpp
)
find_package(ZLIB REQUIRED)
target_link_libraries(fingerforge_store PUBLIC fingerforge_core PRIVATE SQLite::SQLite3 ZLIB::ZLIB)
