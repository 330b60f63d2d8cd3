#pragma once
// Triangle meshes and oriented point clouds: the geometry of a part.
#include <array>
#include <cstdint>
#include <vector>

#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/types.hpp"

namespace fingerforge {

using Triangle = std::array<std::uint32_t, 3>;

// Vertices and counter-clockwise (outward, seen from outside) triangles. The frame is
// whatever the producer says: a reader returns file coordinates, a Part holds frame O.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;

  [[nodiscard]] bool empty() const { return triangles.empty(); }
};

// Adds the mesh to a hash (cache keys): the vertex count, every vertex's three doubles as bytes,
// the triangle count and the triangles' indices as bytes.
inline void hash_mesh(Fnv1a64& h, const TriangleMesh& m) {
  const std::uint64_t nv = m.vertices.size(), nt = m.triangles.size();
  h.add(&nv, sizeof nv);
  for (const Vec3& v : m.vertices) h.add(v.data(), 3 * sizeof(double));
  h.add(&nt, sizeof nt);
  if (nt) h.add(m.triangles.data(), nt * sizeof(Triangle));
}

// Oriented point cloud (scanned parts): points and their outward normals as stored.
struct PointCloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;

  [[nodiscard]] bool empty() const { return points.empty(); }
};

struct Box3 {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  [[nodiscard]] Vec3 extents() const { return max - min; }
};

// Axis-aligned box of a set of points; {0,0} for an empty set.
[[nodiscard]] Box3 bounding_box(const std::vector<Vec3>& points);

}  // namespace fingerforge
