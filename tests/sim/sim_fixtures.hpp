#pragma once
// Small parts for the simulator tests, made in code.
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/sim/model.hpp"
#include "support/support.hpp"

// The sim tests are an application of the sim library: they install MuJoCo's error handler.
inline const bool kMujocoErrorHandlerInstalled = (fingerforge::sim::install_mujoco_error_handler(), true);

namespace fingerforge::test {

// A mesh in O (its COM at the origin) as the simulator's part, cut at z_c.
inline sim::SimPart sim_part_of(const std::string& name, TriangleMesh mesh, double mass_g, double mu, double z_c,
                                const FingerShape& fingers) {
  const MassProperties mp = mass_properties(mesh);
  for (Vec3& v : mesh.vertices) v -= mp.com;
  const MassProperties centred = mass_properties(mesh);
  return sim::make_sim_part(name, std::move(mesh), mass_g, mu, centred.inertia_per_density, centred.volume,
                            z_c - mp.com.z(), fingers);
}

}  // namespace fingerforge::test
