#pragma once
// Brute-force line–triangle intersection over a whole mesh, in double precision: the slow,
// obviously correct reference the section queries are checked against (CONVENTIONS 10).
#include <vector>

#include "fingerforge/contact/section.hpp"

namespace fingerforge {

struct RayHit {
  double s;
  std::uint32_t face;
};

// Every face the infinite line origin + s·dir crosses (Möller–Trumbore, barycentric bounds
// inclusive and widened by `edge_eps`, faces parallel to the line skipped), in face order.
// A line exactly through an edge may, by rounding, miss both faces with edge_eps = 0; a
// small positive edge_eps makes it meet both, as the exact line does.
[[nodiscard]] std::vector<RayHit> line_mesh_hits(const TriangleMesh& mesh, const Vec3& origin, const Vec3& dir,
                                                 double edge_eps = 0.0);

// First and last hits with SPEC §3's edge rule, from the brute-force hits.
[[nodiscard]] LineHits extreme_hits_bruteforce(const TriangleMesh& mesh, const Vec3& origin, const Vec3& dir,
                                               double edge_eps = 0.0);

// Outward unit normal of a face from its winding.
[[nodiscard]] Vec3 face_normal(const TriangleMesh& mesh, std::uint32_t face);

}  // namespace fingerforge
