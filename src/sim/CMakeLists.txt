# Physics validation (issue 8, docs/validation.md): the chosen fingers and grasps tried in
# MuJoCo 2.2, the part's collision geometry cut into convex pieces with CGAL 5.5.
fingerforge_module(sim
  decomposition.cpp
  executor.cpp
  grip_force.cpp
  model.cpp
  statistics.cpp
  trial.cpp
  validate.cpp
)
target_link_libraries(fingerforge_sim
  PUBLIC fingerforge_design fingerforge_contact fingerforge_grasp fingerforge_store fingerforge_part fingerforge_core
         nlohmann_json::nlohmann_json
  PRIVATE mujoco::mujoco CGAL::CGAL TBB::tbb)
# GCC 12 reports -Wmaybe-uninitialized inside CGAL's Polygon_2 headers when it inlines them
# here (a false positive in third-party code); our own code stays -Wall -Wextra -Wpedantic.
set_source_files_properties(decomposition.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
