// Measuring a finger on its exported mesh (issue 6 item 4): the base face, the tips
// standing proud of it, their lateral centres, depth and height. Only the mesh is used,
// so the measurement checks what a slicer receives, not what the builder intended.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <vector>

#include "fingerforge/cad/finger.hpp"
#include "fingerforge/core/error.hpp"

namespace fingerforge {

namespace {

// A face counts as facing +x when its unit normal is within this of +x.
constexpr double kFacingTolerance = 1e-9;
// Vertices of one plane agree to this (mm); the STEP round trip keeps coordinates exact
// to well below it.
constexpr double kPlaneTolerance = 1e-6;

struct Dsu {
  std::vector<std::uint32_t> parent;
  explicit Dsu(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

FingerMeasurement measure_finger_mesh(const TriangleMesh& mesh) {
  // The base face: of the planes whose faces all face +x, the one with the largest area.
  std::map<long long, double> area_by_plane;  // key: x in units of kPlaneTolerance
  for (const Triangle& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double area2 = n.norm();
    if (area2 <= 0.0 || n.x() / area2 < 1.0 - kFacingTolerance) continue;
    const double x = (a.x() + b.x() + c.x()) / 3.0;
    area_by_plane[std::llround(x / kPlaneTolerance)] += area2 / 2.0;
  }
  if (area_by_plane.empty()) throw InputError("finger mesh: no face faces +x (the closing direction); is it a finger?");
  const auto base = std::max_element(area_by_plane.begin(), area_by_plane.end(),
                                     [](const auto& p, const auto& q) { return p.second < q.second; });
  const double x_base = static_cast<double>(base->first) * kPlaneTolerance;

  // The tips: vertices proud of the base face, grouped by the mesh edges among them.
  const std::size_t nv = mesh.vertices.size();
  std::vector<char> proud(nv, 0);
  for (std::size_t i = 0; i < nv; ++i) proud[i] = mesh.vertices[i].x() > x_base + 10 * kPlaneTolerance;
  Dsu dsu(nv);
  // A mesh straight from an STL file repeats each vertex per face: coincident vertices are one.
  std::vector<std::uint32_t> by_position(nv);
  std::iota(by_position.begin(), by_position.end(), 0u);
  const auto less = [&](std::uint32_t a, std::uint32_t b) {
    const Vec3& p = mesh.vertices[a];
    const Vec3& q = mesh.vertices[b];
    return p.x() < q.x() ||
           (p.x() == q.x() && (p.y() < q.y() || (p.y() == q.y() && (p.z() < q.z() || (p.z() == q.z() && a < b)))));
  };
  std::sort(by_position.begin(), by_position.end(), less);
  for (std::size_t i = 1; i < nv; ++i) {
    if (mesh.vertices[by_position[i]] == mesh.vertices[by_position[i - 1]])
      dsu.join(by_position[i], by_position[i - 1]);
  }
  for (const Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (proud[a] && proud[b]) dsu.join(a, b);
    }
  }
  struct Extent {
    double y_min = INFINITY, y_max = -INFINITY, z_min = INFINITY, z_max = -INFINITY, x_max = -INFINITY;
  };
  std::map<std::uint32_t, Extent> tips;
  for (std::size_t i = 0; i < nv; ++i) {
    if (!proud[i]) continue;
    const Vec3& p = mesh.vertices[i];
    Extent& e = tips[dsu.find(static_cast<std::uint32_t>(i))];
    e.y_min = std::min(e.y_min, p.y());
    e.y_max = std::max(e.y_max, p.y());
    e.z_min = std::min(e.z_min, p.z());
    e.z_max = std::max(e.z_max, p.z());
    e.x_max = std::max(e.x_max, p.x());
  }
  if (tips.empty()) throw InputError("finger mesh: nothing stands proud of the base face; the finger has no tips");

  FingerMeasurement m;
  double z_min = INFINITY, z_max = -INFINITY, x_max = -INFINITY;
  for (const auto& [root, e] : tips) {
    m.tip_offsets_mm.push_back((e.y_min + e.y_max) / 2.0);
    z_min = std::min(z_min, e.z_min);
    z_max = std::max(z_max, e.z_max);
    x_max = std::max(x_max, e.x_max);
  }
  std::sort(m.tip_offsets_mm.begin(), m.tip_offsets_mm.end());
  m.tip_distance_mm = m.tip_offsets_mm.back() - m.tip_offsets_mm.front();
  m.apex_x_mm = x_max;
  m.tip_depth_mm = x_max - x_base;
  m.contact_plane_z_mm = (z_min + z_max) / 2.0;
  m.tip_height_mm = z_max - z_min;
  return m;
}

}  // namespace fingerforge
