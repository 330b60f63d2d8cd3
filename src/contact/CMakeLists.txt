# Tip lines → contacts: the cross-section at the contact plane and its queries (SPEC §3, §4).
fingerforge_module(contact
  section.cpp
  ray_mesh.cpp
  point_band.cpp
  finger_sweep.cpp
)
target_link_libraries(fingerforge_contact PUBLIC fingerforge_part fingerforge_core)
