#pragma once
// Small parts for the simulator tests, made in code.
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/sim/model.hpp"
#include "support/support.hpp"

#include <cstdint>
#include <string>
#include <vector>

// The sim tests are an application of the sim library: they install MuJoCo's error handler.
inline const bool kMujocoErrorHandlerInstalled = (fingerforge::sim::install_mujoco_error_handler(), true);

namespace fingerforge::test {

// A mesh in O (its COM at the origin) as the simulator's part, cut at z_c.
inline sim::SimPart sim_part_of(const std::string& name, TriangleMesh mesh, double mass_g, double mu, double z_c,
                                const FingerShape& fingers, const sim::CollisionSettings& collision = {}) {
  const MassProperties mp = mass_properties(mesh);
  for (Vec3& v : mesh.vertices) v -= mp.com;
  const MassProperties centred = mass_properties(mesh);
  return sim::make_sim_part(name, std::move(mesh), mass_g, mu, centred.inertia_per_density, centred.volume,
                            z_c - mp.com.z(), fingers, collision);
}

// A box of a × b (x, y) whose side walls carry a row of vertices at each of `levels` (ascending,
// from 0 to its height) and lean in by `taper` mm per mm of height: as a scanned part's walls,
// every cut between two rows is a slightly different section, so no two slabs merge. Corner
// (0, 0) at the bottom; 8 triangles per row of walls, the caps two each.
inline TriangleMesh layered_box_mesh(double a, double b, const std::vector<double>& levels, double taper) {
  TriangleMesh m;
  for (double z : levels) {
    const double in = taper * z;
    for (const Vec2& c : {Vec2(in, in), Vec2(a - in, in), Vec2(a - in, b - in), Vec2(in, b - in)}) {
      m.vertices.emplace_back(c.x(), c.y(), z);
    }
  }
  const auto at = [](std::size_t row, std::uint32_t k) { return static_cast<std::uint32_t>(4 * row + k % 4); };
  for (std::size_t r = 0; r + 1 < levels.size(); ++r) {
    for (std::uint32_t k = 0; k < 4; ++k) {
      m.triangles.push_back({at(r, k), at(r, k + 1), at(r + 1, k + 1)});
      m.triangles.push_back({at(r, k), at(r + 1, k + 1), at(r + 1, k)});
    }
  }
  const std::size_t top = levels.size() - 1;
  m.triangles.push_back({at(0, 0), at(0, 2), at(0, 1)});
  m.triangles.push_back({at(0, 0), at(0, 3), at(0, 2)});
  m.triangles.push_back({at(top, 0), at(top, 1), at(top, 2)});
  m.triangles.push_back({at(top, 0), at(top, 2), at(top, 3)});
  return m;
}

// Vertex rows every 0.27 mm from 0 to `height` (and at it), as on a scanned part (the YCB wood
// block's rows are 0.25–0.32 mm apart).
inline std::vector<double> scan_like_levels(double height) {
  std::vector<double> z;
  for (double v = 0.0; v < height - 0.1; v += 0.27) z.push_back(v);
  z.push_back(height);
  return z;
}

}  // namespace fingerforge::test
