// Mass properties against closed forms (issue 2 item 11).
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/part/mass_properties.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

using test::box_mesh;
using test::prism_mesh;
using test::tetra_mesh;

void expect_rel(double actual, double expected, double rel, const char* what) {
  EXPECT_NEAR(actual, expected, rel * std::max(1.0, std::abs(expected))) << what;
}

TEST(MassProperties, BoxMatchesClosedForm) {
  const double a = 30, b = 20, c = 7;
  const Vec3 origin(-4, 11, 2.5);
  const MassProperties mp = mass_properties(box_mesh(a, b, c, origin));
  expect_rel(mp.volume, a * b * c, 1e-12, "volume");
  EXPECT_LT((mp.com - (origin + Vec3(a, b, c) / 2)).norm(), 1e-12);
  const double v = a * b * c;
  Mat3 expected = Mat3::Zero();
  expected(0, 0) = v / 12 * (b * b + c * c);
  expected(1, 1) = v / 12 * (a * a + c * c);
  expected(2, 2) = v / 12 * (a * a + b * b);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(mp.inertia_per_density(r, k), expected(r, k), 1e-9 * expected.norm()) << r << "," << k;
    }
  }
}

TEST(MassProperties, RegularPrismMatchesClosedForm) {
  const int n = 64;
  const double r = 12.5, h = 9, z0 = -3;
  const MassProperties mp = mass_properties(prism_mesh(n, r, h, z0));
  const double alpha = 2 * M_PI / n;
  const double area = 0.5 * n * r * r * std::sin(alpha);
  // Polar second moment of the n-gon about its centre: n r⁴ sin α (2 + cos α) / 12.
  const double polar = n * std::pow(r, 4) * std::sin(alpha) * (2 + std::cos(alpha)) / 12;
  expect_rel(mp.volume, area * h, 1e-12, "volume");
  EXPECT_LT((mp.com - Vec3(0, 0, z0 + h / 2)).norm(), 1e-12);
  expect_rel(mp.inertia_per_density(2, 2), h * polar, 1e-9, "Izz");
  const double ixx = h * polar / 2 + area * h * h * h / 12;
  expect_rel(mp.inertia_per_density(0, 0), ixx, 1e-9, "Ixx");
  expect_rel(mp.inertia_per_density(1, 1), ixx, 1e-9, "Iyy");
  EXPECT_NEAR(mp.inertia_per_density(0, 1), 0.0, 1e-9 * ixx);
}

TEST(MassProperties, TetrahedronMatchesClosedForm) {
  const Vec3 p[4] = {{1, 2, 3}, {14, 3, 2}, {4, 11, -1}, {5, 6, 17}};
  const MassProperties mp = mass_properties(tetra_mesh(p[0], p[1], p[2], p[3]));
  const double vol = std::abs((p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0]))) / 6;
  expect_rel(mp.volume, vol, 1e-12, "volume");
  const Vec3 centroid = (p[0] + p[1] + p[2] + p[3]) / 4;
  EXPECT_LT((mp.com - centroid).norm(), 1e-12);
  // Second moment of a tetrahedron about its centroid: V/20 (Σ dᵢdᵢᵀ), dᵢ = pᵢ − centroid
  // (the general V/20 (Σ xᵢxᵢᵀ + (Σxᵢ)(Σxᵢ)ᵀ) with Σdᵢ = 0).
  Mat3 cov = Mat3::Zero();
  for (const Vec3& x : p) cov += (x - centroid) * (x - centroid).transpose();
  cov *= vol / 20;
  const Mat3 inertia = cov.trace() * Mat3::Identity() - cov;
  EXPECT_LT((mp.inertia_per_density - inertia).norm(), 1e-9 * inertia.norm());
}

TEST(MassProperties, FarFromOriginKeepsPrecision) {
  const Vec3 far(1e6, -2e6, 5e5);
  const MassProperties mp = mass_properties(box_mesh(10, 20, 30, far));
  expect_rel(mp.volume, 6000, 1e-9, "volume");
  EXPECT_LT((mp.com - (far + Vec3(5, 10, 15))).norm(), 1e-6);
  expect_rel(mp.inertia_per_density(2, 2), 6000.0 / 12 * (100 + 400), 1e-6, "Izz");
}

TEST(MassProperties, InvertedMeshHasNegativeVolume) {
  const MassProperties mp = mass_properties(test::inverted(box_mesh(2, 3, 4)));
  EXPECT_NEAR(mp.volume, -24.0, 1e-12);
}

// A box and the same box inverted with one corner moved by a denormal (1e-310 mm): the two
// shells cancel but for round-off far below the sum's scale. The volume is 0, not a denormal
// that, divided into the moments, gave the COM inf and nan (the PLY fuzzer's find,
// tests/fuzz/regressions/ply/nonfinite-vertex-after-framing.ply).
TEST(MassProperties, FacesThatCancelToRoundOffEncloseNoVolume) {
  TriangleMesh m = box_mesh(2, 3, 4);
  TriangleMesh back = test::inverted(box_mesh(2, 3, 4));
  back.vertices[1].y() += 1e-310;
  const auto off = static_cast<std::uint32_t>(m.vertices.size());
  for (const Vec3& v : back.vertices) m.vertices.push_back(v);
  for (Triangle t : back.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  const MassProperties mp = mass_properties(m);
  EXPECT_EQ(mp.volume, 0.0);
  EXPECT_TRUE(mp.com.allFinite());
  EXPECT_NEAR((mp.com - Vec3(1, 1.5, 2)).norm(), 0.0, 1e-12);  // the box centre
  EXPECT_TRUE(mp.inertia_per_density.isZero());
  // One box alone is untouched.
  EXPECT_NEAR(mass_properties(box_mesh(2, 3, 4)).volume, 24.0, 1e-12);
}

}  // namespace
}  // namespace fingerforge
