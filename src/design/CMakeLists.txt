# The design search (SPEC §2–4, §6 Q_r, §7, §8) and its job file.
fingerforge_module(design
  job.cpp
  search.cpp
  run.cpp
  outputs.cpp
  sensitivity.cpp
  verify.cpp
  optimise.cpp
)
target_link_libraries(fingerforge_design PUBLIC nlohmann_json::nlohmann_json fingerforge_contact fingerforge_grasp fingerforge_store fingerforge_part fingerforge_core
                      PRIVATE yaml-cpp TBB::tbb NLopt::nlopt_cxx)
