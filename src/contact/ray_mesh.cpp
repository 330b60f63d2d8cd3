// Brute-force line–mesh intersection: the reference for the section queries.
#include "fingerforge/contact/ray_mesh.hpp"

#include <cmath>

#include "fingerforge/contact/extreme_hits.hpp"

namespace fingerforge {

Vec3 face_normal(const TriangleMesh& mesh, std::uint32_t face) {
  const Triangle& t = mesh.triangles[face];
  const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

std::vector<RayHit> line_mesh_hits(const TriangleMesh& mesh, const Vec3& o, const Vec3& dir, double eps) {
  std::vector<RayHit> hits;
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3& v0 = mesh.vertices[t[0]];
    const Vec3 e1 = mesh.vertices[t[1]] - v0;
    const Vec3 e2 = mesh.vertices[t[2]] - v0;
    const Vec3 p = dir.cross(e2);
    const double det = e1.dot(p);
    if (det == 0.0) continue;  // parallel to the line
    const double inv = 1.0 / det;
    const Vec3 tv = o - v0;
    const double u = tv.dot(p) * inv;
    if (u < -eps || u > 1.0 + eps) continue;
    const Vec3 q = tv.cross(e1);
    const double v = dir.dot(q) * inv;
    if (v < -eps || u + v > 1.0 + eps) continue;
    hits.push_back({e2.dot(q) * inv, f});
  }
  return hits;
}

LineHits extreme_hits_bruteforce(const TriangleMesh& mesh, const Vec3& o, const Vec3& dir, double eps) {
  const std::vector<RayHit> hits = line_mesh_hits(mesh, o, dir, eps);
  return select_extreme_hits<RayHit>(
      [&](const auto& emit) {
        for (const RayHit& h : hits) emit(h.s, face_normal(mesh, h.face).dot(dir), h);
      },
      [](const RayHit& h) { return h.face; }, [&](const RayHit& h) { return face_normal(mesh, h.face); });
}

}  // namespace fingerforge
