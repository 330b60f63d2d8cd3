add_library(fingerforge_test_support STATIC support.cpp)
target_include_directories(fingerforge_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fingerforge_test_support PUBLIC fingerforge_part GTest::gtest PRIVATE nlohmann_json::nlohmann_json)
# Where the executable and the corpus are, compiled in (the environment variables of the
# same names override them).
target_compile_definitions(fingerforge_test_support PRIVATE
  FINGERFORGE_EXE_DEFAULT="$<TARGET_FILE:fingerforge_cli>"
  FINGERFORGE_SHARED_DIR_DEFAULT="${FINGERFORGE_SHARED_DIR}")
add_dependencies(fingerforge_test_support fingerforge_cli)
