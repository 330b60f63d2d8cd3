// Tip lines on a spike 1e-4 mm wide with a 2e-5 mm flat tip (wall triangles of aspect ratio
// 1e6), at and near θ = 0 where the lines run almost along the spike's sides (issue 7 item 5,
// docs/reliability.md "Numerical robustness"): the sorted, scanned and indexed queries agree
// bitwise, match the hand-derived hits and brute-force Möller–Trumbore, and the open-strip
// supremum matches the spike's shape with strips ending inside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fingerforge/contact/ray_mesh.hpp"
#include "fingerforge/contact/section.hpp"

namespace fingerforge {
namespace {

// The 60 × 40 × 20 box centred on the origin with, on its +x face, a spike from the base
// y ∈ [b0, b0 + 1e-4] to a flat tip at x = 35, y ∈ [b0 + 4e-5, b0 + 6e-5]. The section at z = 0
// is built by hand as the mesh's walls would give it: one segment per wall triangle pair is
// enough for the queries, and the brute-force reference gets the real triangles.
constexpr double kB0 = 0.5;
const Vec2 kPoly[] = {{-30, -20}, {30, -20}, {30, kB0}, {35, kB0 + 4e-5}, {35, kB0 + 6e-5},
                      {30, kB0 + 1e-4}, {30, 20}, {-30, 20}};
constexpr int kN = 8;

TriangleMesh walls() {
  TriangleMesh m;
  for (double z : {-10.0, 10.0}) {
    for (const Vec2& p : kPoly) m.vertices.emplace_back(p.x(), p.y(), z);
  }
  for (std::uint32_t i = 0; i < kN; ++i) {
    const std::uint32_t j = (i + 1) % kN;
    m.triangles.push_back({i, j, kN + j});
    m.triangles.push_back({i, kN + j, kN + i});
  }
  return m;  // open at top and bottom: no tip line in z = 0 can meet a cap
}

// x of the spike at lateral y (θ = 0), by hand: the lower side, the flat, the upper side.
double spike_x(double y) {
  const double a = kB0, b = kB0 + 4e-5, c = kB0 + 6e-5, d = kB0 + 1e-4;
  if (y < a || y > d) return 30.0;
  if (y <= b) return 30 + 5 * ((y - a) / (b - a));
  if (y <= c) return 35.0;
  return 35 - 5 * ((y - c) / (d - c));
}

TEST(Sliver, LinesAlongASpikeOneTenThousandthOfAMillimetreWide) {
  const TriangleMesh mesh = walls();
  const Section sec = cross_section(mesh, 0.0);
  ASSERT_EQ(sec.segments.size(), 2u * kN);
  const SectionIndex index(sec);
  int lines = 0, on_spike = 0;
  double worst = 0;
  for (double theta : {0.0, 1e-7, -1e-6, 1e-5, 4e-5}) {
    const OrientedSection os(sec, theta);
    for (int j = -20; j <= 1020; ++j) {
      // Laterals across the base at 1e-7 mm steps (and through its four vertices at θ = 0).
      const double l = kB0 + j * 1e-7;
      const LineHits fast = os.hits(l), direct = section_hits(sec, theta, l), indexed = index.hits(theta, l);
      ASSERT_TRUE(fast.last.hit);
      EXPECT_EQ(fast.last.s, direct.last.s);
      EXPECT_EQ(fast.last.face, direct.last.face);
      EXPECT_EQ(indexed.last.s, direct.last.s);
      EXPECT_EQ(indexed.last.face, direct.last.face);
      EXPECT_EQ(fast.first.s, direct.first.s);
      ++lines;
      if (theta == 0.0) {
        // s along the side is 5 mm per 4e-5 mm of lateral: a lateral rounded by 1e-16 mm
        // moves s by 1.25e-11 mm, so 1e-10 is tight.
        EXPECT_NEAR(fast.last.s, spike_x(l), 1e-10) << "lateral " << l;
        EXPECT_EQ(fast.first.s, -30.0);
        // On the flat and off the spike the contact face is normal to x; on a side its normal
        // is ±y within 1e-5 rad.
        const double nx = fast.last.n_out_O.x();
        if (spike_x(l) == 35.0 || spike_x(l) == 30.0) {
          EXPECT_EQ(nx, 1.0) << "lateral " << l;
        } else {
          EXPECT_LT(std::abs(nx), 1e-5) << "lateral " << l;
        }
      }
      on_spike += fast.last.s > 30 + 1e-9;
      const Vec3 x_g(std::cos(theta), std::sin(theta), 0), y_g(-std::sin(theta), std::cos(theta), 0);
      const LineHits slow = extreme_hits_bruteforce(mesh, l * y_g, x_g, 1e-12);
      ASSERT_TRUE(slow.last.hit) << theta << " " << l;
      // Brute force solves for s through the triangle's plane, whose normal is 1e-5 rad off the
      // line: its rounding is amplified by the slope, 1.25e5 — 1e-8 mm is ~1e5 ulp(35).
      worst = std::max(worst, std::abs(fast.last.s - slow.last.s));
      EXPECT_NEAR(fast.last.s, slow.last.s, 1e-8) << theta << " " << l;
    }
  }
  std::printf("[robustness] spike: %d lines, %d on the spike, max |s − brute force| %.3g mm\n", lines, on_spike,
              worst);
  EXPECT_GT(on_spike, 4000);
}

TEST(Sliver, OpenStripEndingInsideASpike) {
  const Section sec = cross_section(walls(), 0.0);
  const OrientedSection os(sec, 0.0);
  // Ends inside the lower side, the flat and the upper side, from either direction, and the
  // base vertices themselves (the strip is open: ending at b0 from below sees only the face).
  for (double end : {kB0, kB0 + 1e-5, kB0 + 4e-5, kB0 + 5e-5, kB0 + 8e-5, kB0 + 1e-4}) {
    const auto below = os.max_s_in_open_strip(end - 3, end);
    const auto above = os.max_s_in_open_strip(end, end + 3);
    ASSERT_TRUE(below && above);
    // Below: the spike up to `end`; its x is monotone up to the flat, so the sup is x(end)
    // before the flat and 35 after it.
    const double want_below = end <= kB0 ? 30.0 : (end < kB0 + 4e-5 ? spike_x(end) : 35.0);
    const double want_above = end < kB0 + 6e-5 ? 35.0 : spike_x(end);
    EXPECT_NEAR(*below, want_below, 1e-10) << end;
    EXPECT_NEAR(*above, want_above, 1e-10) << end;
  }
  EXPECT_EQ(*os.max_s_in_open_strip(kB0 - 5, kB0), 30.0);
  EXPECT_EQ(*os.max_s_in_open_strip(kB0 + 1e-4, kB0 + 5), 30.0);
  EXPECT_EQ(*os.max_s_in_open_strip(kB0 + 4.1e-5, kB0 + 5.9e-5), 35.0);
}

}  // namespace
}  // namespace fingerforge
