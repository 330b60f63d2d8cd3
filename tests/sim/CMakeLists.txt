# Physics validation (issue 8 item 5). The sim tests run MuJoCo at the documented settings;
# the demo test generates the demo parts (OpenCASCADE) and runs the demo design in-process.
fingerforge_test_module(sim fingerforge_sim fingerforge_pipeline fingerforge_design fingerforge_report nlohmann_json::nlohmann_json)
fingerforge_have_definitions(sim_tests)
if(FINGERFORGE_HAVE_OCCT)
  target_link_libraries(sim_tests PRIVATE fingerforge_cad)
endif()
