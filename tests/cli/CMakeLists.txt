fingerforge_test_module(cli FIRST "Interrupted.*:DemoCli.DemoJobRunsEndToEnd:DesignRun.*:Method.DemoJobPaperTablesAreTheOldOnesAndPhysicalRejectsByFingerCollision" fingerforge_pipeline fingerforge_design fingerforge_store nlohmann_json::nlohmann_json SQLite::SQLite3)
target_compile_definitions(cli_tests PRIVATE FINGERFORGE_EXE_DEFAULT="$<TARGET_FILE:fingerforge_cli>")
# The CLI's own pure helpers (progress.hpp's ETA, run_text.hpp) are tested directly.
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/fingerforge)
