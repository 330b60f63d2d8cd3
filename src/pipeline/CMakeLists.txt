# The pipeline of a design job: design → fingers → validation → report (pipeline.hpp).
# It may depend on every module; the CLI and bindings call it.
fingerforge_module(pipeline pipeline.cpp verify.cpp)
target_link_libraries(fingerforge_pipeline PUBLIC fingerforge_design fingerforge_report fingerforge_store fingerforge_part)
if(FINGERFORGE_HAVE_OCCT)
  target_link_libraries(fingerforge_pipeline PRIVATE fingerforge_cad)
endif()
if(FINGERFORGE_HAVE_SIM)
  target_link_libraries(fingerforge_pipeline PRIVATE fingerforge_sim TBB::tbb)
endif()
fingerforge_have_definitions(fingerforge_pipeline)
