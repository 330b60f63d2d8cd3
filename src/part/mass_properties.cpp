// Volume, centre and inertia of a closed triangle mesh by the divergence theorem: the
// solid is the signed sum of the tetrahedra (o, a, b, c) over its faces, o = box centre.
#include "fingerforge/part/mass_properties.hpp"

#include <cmath>

namespace fingerforge {

MassProperties mass_properties(const TriangleMesh& mesh) {
  MassProperties mp;
  if (mesh.triangles.empty()) return mp;
  const Box3 box = bounding_box(mesh.vertices);
  const Vec3 o = 0.5 * (box.min + box.max);

  double six_v = 0.0;           // 6 × volume
  double six_v_abs = 0.0;       // Σ |6 × tetra volume|: the scale of the sum's round-off
  Vec3 first = Vec3::Zero();    // 24 × ∫ x dV  (relative to o)
  Mat3 second = Mat3::Zero();   // 120 × ∫ x xᵀ dV
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o;
    const Vec3 b = mesh.vertices[t[1]] - o;
    const Vec3 c = mesh.vertices[t[2]] - o;
    const double d = a.dot(b.cross(c));  // 6 × signed tetra volume
    six_v += d;
    six_v_abs += std::abs(d);
    const Vec3 s = a + b + c;
    first += d * s;
    // Covariance of the tetrahedron (0, a, b, c): V/20 (aaᵀ + bbᵀ + ccᵀ + ssᵀ).
    second += d * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  // A volume within round-off of zero (the faces' tetrahedra cancel; a fuzzed box with
  // denormal coordinates summed to 5e-312 mm³) is zero: divided into the moments it gave a COM
  // of inf and nan (tests/fuzz/regressions/ply/nonfinite-vertex-after-framing.ply).
  const double volume = std::abs(six_v) <= 1e-12 * six_v_abs ? 0.0 : six_v / 6.0;
  mp.volume = volume;
  if (volume == 0.0) {
    mp.com = o;
    return mp;
  }
  const Vec3 com_rel = first / (24.0 * volume);
  Mat3 cov = second / 120.0;                        // ∫ x xᵀ dV about o
  cov -= volume * com_rel * com_rel.transpose();    // about the centre of volume
  mp.com = o + com_rel;
  mp.inertia_per_density = cov.trace() * Mat3::Identity() - cov;
  return mp;
}

}  // namespace fingerforge
