# Grasp analysis (SPEC §5, §6, §8): grasp matrix and SVD, the force-closure LP (in-house exact
# solver + Clp reference), the measures, the Ferrari–Canny ε,
# the hold LP of SPEC §11.3 (in-house dense simplex + Clp reference) and the load point. Depends only on core; Clp and
# Qhull stay private (their headers never reach the public grasp headers); so does nlohmann_json,
# which reads the quality command's input (quality_input.cpp).
fingerforge_module(grasp
  grasp_matrix.cpp
  lp.cpp
  lp_in_house.cpp
  lp_clp.cpp
  measures.cpp
  epsilon.cpp
  quality.cpp
  quality_input.cpp
  dense_simplex.cpp
  hold.cpp
  hold_clp.cpp
  load_point.cpp
)
target_link_libraries(fingerforge_grasp PUBLIC fingerforge_core PRIVATE PkgConfig::CLP Qhull::qhull_r nlohmann_json::nlohmann_json)
