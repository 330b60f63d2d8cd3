# The command-line tool: one file per subcommand (cmd_*.cpp), each thin.
file(GLOB _cmd_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(fingerforge_cli main.cpp part_json.cpp ${_cmd_srcs})
set_target_properties(fingerforge_cli PROPERTIES OUTPUT_NAME fingerforge
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(fingerforge_cli PRIVATE fingerforge::fingerforge CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb
                      spdlog::spdlog fingerforge_warnings)
target_include_directories(fingerforge_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
fingerforge_have_definitions(fingerforge_cli)
