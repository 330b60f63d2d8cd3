fingerforge_module(core
  error.cpp
)
target_link_libraries(fingerforge_core PUBLIC Eigen3::Eigen)
