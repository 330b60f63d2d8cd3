// The finger-collision region's extent (SPEC §11.2) against closed forms and a dense
// sampling of the clipped triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "fingerforge/contact/finger_sweep.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

// A box [0,60]×[0,40]×[0,20] seen along θ = 0: s = x, l = y.
TEST(FingerSweep, BoxExtentIsTheBoxInsideTheBand) {
  const TriangleMesh box = test::box_mesh(60, 40, 20);
  const SweepIndex idx(box, 13.0, 20.0);
  const OrientedSweep o(idx, 0.0);
  SweepExtent e = o.extent(10, 30);
  ASSERT_TRUE(e.any);
  EXPECT_DOUBLE_EQ(e.min_s, 0.0);
  EXPECT_DOUBLE_EQ(e.max_s, 60.0);
  // A band beside the box holds nothing; one touching its face y = 40 holds the face.
  EXPECT_FALSE(o.extent(41, 50).any);
  e = o.extent(40, 50);
  ASSERT_TRUE(e.any);
  EXPECT_DOUBLE_EQ(e.max_s, 60.0);
  // Above the box's top nothing is in the height band.
  EXPECT_TRUE(SweepIndex(box, 21.0, 30.0).empty());
}

// A wedge whose x extent grows with z: at height z its right face is at x = 10 + z. The
// region's sup over z ∈ [z_lo, z_hi] is at z_hi: the plate sees the widest part of the wall,
// not the contact plane's section (SPEC §10's third limit).
TEST(FingerSweep, SlopedWallTakesTheWidestPointOfTheHeightBand) {
  TriangleMesh m;
  // Vertices of a prism with a trapezoid cross-section in the x–z plane, y ∈ [−5, 5].
  const double ys[2] = {-5, 5};
  for (double y : ys) {
    m.vertices.push_back({0, y, 0});    // 0 / 4
    m.vertices.push_back({10, y, 0});   // 1 / 5
    m.vertices.push_back({30, y, 20});  // 2 / 6
    m.vertices.push_back({0, y, 20});   // 3 / 7
  }
  auto quad = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
  };
  quad(0, 3, 2, 1);  // y = −5
  quad(4, 5, 6, 7);  // y = +5
  quad(0, 1, 5, 4);  // bottom
  quad(3, 7, 6, 2);  // top
  quad(1, 2, 6, 5);  // sloped wall
  quad(0, 4, 7, 3);  // x = 0
  const SweepIndex idx(m, 8.0, 16.0);
  const SweepExtent e = OrientedSweep(idx, 0.0).extent(-1, 1);
  ASSERT_TRUE(e.any);
  EXPECT_NEAR(e.max_s, 26.0, 1e-12);  // 10 + 16
  EXPECT_NEAR(e.min_s, 0.0, 1e-12);
  // Turned by π the same wall is towards −x_g.
  const SweepExtent f = OrientedSweep(idx, M_PI).extent(-1, 1);
  EXPECT_NEAR(f.min_s, -26.0, 1e-9);
}

// Random tetrahedra, random θ and bands: the exact extent bounds every sampled point of the
// part in the region, and dense samples come within the sampling step of it; the oriented
// query with its bound agrees bitwise with the reference that clips every polygon.
TEST(FingerSweep, ExactExtentBoundsAndMeetsDenseSamplesOnRandomMeshes) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-20, 20);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const TriangleMesh m = test::tetra_mesh({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)},
                                            {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
    const double z_lo = u(rng) / 2, z_hi = z_lo + 8;
    const SweepIndex idx(m, z_lo, z_hi);
    const double theta = (u(rng) + 20) / 40 * 2 * M_PI;
    const double lo = u(rng) / 2, hi = lo + 6;
    const OrientedSweep o(idx, theta);
    const SweepExtent e = o.extent(lo, hi);
    const SweepExtent r = sweep_extent_reference(idx, theta, lo, hi);
    // The single query at an arbitrary θ (Q_r's perturbed poses, SPEC §11.4) too.
    const SweepExtent d = sweep_extent(idx, theta, lo, hi);
    ASSERT_EQ(e.any, r.any);
    ASSERT_EQ(e.any, d.any);
    if (e.any) {
      EXPECT_EQ(e.min_s, r.min_s);
      EXPECT_EQ(e.max_s, r.max_s);
      EXPECT_EQ(e.min_s, d.min_s);
      EXPECT_EQ(e.max_s, d.max_s);
    }
    // Dense barycentric samples of every face: those in the region, and those in the region
    // grown by δ. Every point of a face is within (|b − a| + |c − a|)/n < δ of a sample, so
    // the grown region holds a sample within δ of the exact extreme.
    const Vec3 x_g(std::cos(theta), std::sin(theta), 0), y_g(-std::sin(theta), std::cos(theta), 0);
    const double delta = 0.5;
    bool any = false, any_grown = false;
    double smin = 1e300, smax = -1e300, gmin = 1e300, gmax = -1e300;
    const int n = 300;
    for (const Triangle& t : m.triangles) {
      const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          const Vec3 p = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
          const double l = p.dot(y_g), s = p.dot(x_g);
          if (p.z() >= z_lo - delta && p.z() <= z_hi + delta && l >= lo - delta && l <= hi + delta) {
            any_grown = true;
            gmin = std::min(gmin, s);
            gmax = std::max(gmax, s);
          }
          if (p.z() < z_lo || p.z() > z_hi || l < lo || l > hi) continue;
          any = true;
          smin = std::min(smin, s);
          smax = std::max(smax, s);
        }
      }
    }
    if (e.any) {
      ASSERT_TRUE(any_grown) << trial;
      EXPECT_LE(gmin, e.min_s + delta) << trial;
      EXPECT_GE(gmax, e.max_s - delta) << trial;
    }
    if (!any) continue;
    ASSERT_TRUE(e.any) << trial;
    ++compared;
    EXPECT_LE(e.min_s, smin + 1e-9) << trial;
    EXPECT_GE(e.max_s, smax - 1e-9) << trial;
  }
  EXPECT_GT(compared, 20);
}

// The single query's tree (branch and bound over the polygons, issue 17 §2's solved poses and
// Q_r's perturbed ones) against the reference that clips every polygon, bitwise, on meshes of
// thousands of polygons: star-shaped prisms with jagged walls and sheared boxes, random θ,
// bands of every width (empty, inside, across and beside the part), and point clouds.
TEST(FingerSweep, TheSingleQueryTreeIsBitwiseTheReferenceOnLargeMeshes) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0, empty = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 60 + trial * 40;
    std::vector<Vec2> poly;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n, r = 20 + 15 * u(rng);
      poly.emplace_back(r * std::cos(a) + 3, r * std::sin(a) - 2);
    }
    TriangleMesh m = test::extrude_polygon(poly, -10, 12);
    // Shear the walls so that the height band's clip matters.
    for (Vec3& v : m.vertices) v.x() += 0.2 * v.z();
    const SweepIndex idx(m, -4.0, 15.0);
    ASSERT_GT(idx.polygons(), static_cast<std::size_t>(n));
    for (int q = 0; q < 60; ++q) {
      const double theta = 2 * M_PI * u(rng);
      const double width = q % 6 == 0 ? 0.0 : 60 * u(rng) * u(rng);
      const double lo = -45 + 90 * u(rng);
      const SweepExtent r = sweep_extent_reference(idx, theta, lo, lo + width);
      const SweepExtent d = sweep_extent(idx, theta, lo, lo + width);
      ASSERT_EQ(d.any, r.any) << trial << " " << q;
      if (!r.any) {
        ++empty;
        continue;
      }
      ASSERT_EQ(d.min_s, r.min_s) << trial << " " << q;
      ASSERT_EQ(d.max_s, r.max_s) << trial << " " << q;
      ++compared;
    }
  }
  // A point cloud's points are polygons of one vertex.
  PointCloud cloud;
  for (int i = 0; i < 5000; ++i) cloud.points.emplace_back(80 * u(rng) - 40, 60 * u(rng) - 30, 20 * u(rng));
  const SweepIndex pts(cloud, 5.0, 15.0);
  for (int q = 0; q < 200; ++q) {
    const double theta = 2 * M_PI * u(rng), lo = -50 + 100 * u(rng), hi = lo + 20 * u(rng);
    const SweepExtent r = sweep_extent_reference(pts, theta, lo, hi), d = sweep_extent(pts, theta, lo, hi);
    ASSERT_EQ(d.any, r.any) << q;
    if (r.any) {
      ASSERT_EQ(d.min_s, r.min_s) << q;
      ASSERT_EQ(d.max_s, r.max_s) << q;
      ++compared;
    }
  }
  std::printf("[sweep tree] %d extents equal to the reference bitwise, %d empty bands\n", compared, empty);
  EXPECT_GT(compared, 1000);
  EXPECT_GT(empty, 50);
}

TEST(FingerSweep, PointCloudUsesItsPointsInTheHeightBand) {
  PointCloud c;
  c.points = {{0, 0, 5}, {10, 0, 5}, {30, 0, 1}, {-7, 2, 9}};
  c.normals.assign(4, Vec3(0, 0, 1));
  const SweepIndex idx(c, 4, 10);
  EXPECT_EQ(idx.polygons(), 3u);
  const SweepExtent e = OrientedSweep(idx, 0.0).extent(-1, 1);
  ASSERT_TRUE(e.any);
  EXPECT_DOUBLE_EQ(e.min_s, 0.0);  // (−7, 2) is outside the band, (30, 0) below the heights
  EXPECT_DOUBLE_EQ(e.max_s, 10.0);
}

}  // namespace
}  // namespace fingerforge
