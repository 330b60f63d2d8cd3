fingerforge_module(core
  error.cpp
  finger_shape.cpp
  io.cpp
  outcome.cpp
  random_stream.cpp
  settings.cpp
)
target_link_libraries(fingerforge_core PUBLIC Eigen3::Eigen)
