# Grasp analysis (SPEC §5, §6, §8): being written.
fingerforge_module(grasp
  placeholder.cpp
)
target_link_libraries(fingerforge_grasp PUBLIC fingerforge_core)
