// The section queries against brute-force line–triangle intersection on many seeded random
// lines (CONVENTIONS 10), plus hand-derived cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fingerforge/contact/ray_mesh.hpp"
#include "fingerforge/contact/section.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

// A star-shaped frustum: n random radii in [r_lo, r_hi], the top scaled by `taper` so the
// walls lean, caps fanned from the axis. Concave wherever the radii dip.
TriangleMesh star_frustum(std::mt19937_64& rng, int n, double r_lo, double r_hi, double h, double taper) {
  std::uniform_real_distribution<double> ur(r_lo, r_hi);
  TriangleMesh m;
  std::vector<double> r(n);
  for (double& x : r) x = ur(rng);
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;
      const double rr = r[i] * (k ? taper : 1.0);
      m.vertices.emplace_back(rr * std::cos(t), rr * std::sin(t), k ? h / 2 : -h / 2);
    }
  }
  const auto un = static_cast<std::uint32_t>(n);
  const auto cb = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -h / 2);
  m.vertices.emplace_back(0, 0, h / 2);
  for (std::uint32_t i = 0; i < un; ++i) {
    const std::uint32_t j = (i + 1) % un;
    m.triangles.push_back({cb, j, i});
    m.triangles.push_back({cb + 1, un + i, un + j});
    m.triangles.push_back({i, j, un + j});
    m.triangles.push_back({i, un + j, un + i});
  }
  return m;
}

void rotate(TriangleMesh& m, const Mat3& r) {
  for (Vec3& v : m.vertices) v = r * v;
}

struct Stats {
  int lines = 0, hits = 0, vertex_lines = 0;
};

void expect_same_hits(const LineHits& a, const LineHits& b) {
  ASSERT_EQ(a.first.hit, b.first.hit);
  if (!a.first.hit) return;
  EXPECT_EQ(a.first.s, b.first.s);
  EXPECT_EQ(a.last.s, b.last.s);
  EXPECT_EQ(a.first.face, b.first.face);
  EXPECT_EQ(a.last.face, b.last.face);
}

void cross_check(const TriangleMesh& mesh, std::mt19937_64& rng, int n_lines, Stats& st) {
  const Box3 box = bounding_box(mesh.vertices);
  std::uniform_real_distribution<double> uz(box.min.z() + 1e-3, box.max.z() - 1e-3);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI);
  const double reach = box.extents().head<2>().norm();
  std::uniform_real_distribution<double> ul(-reach, reach);
  std::uniform_int_distribution<int> coin(0, 3);
  for (int planes = 0; planes < 8; ++planes) {
    const double z_c = uz(rng);
    const Section sec = cross_section(mesh, z_c);
    for (int i = 0; i < n_lines / 8; ++i) {
      const double theta = ut(rng);
      const OrientedSection os(sec, theta);
      double lateral = ul(rng);
      bool through_vertex = false;
      // A quarter of the lines pass exactly through a section vertex: the edge rule.
      if (coin(rng) == 0 && !sec.segments.empty()) {
        std::uniform_int_distribution<std::size_t> pick(0, sec.segments.size() - 1);
        const Vec2 a = sec.segments[pick(rng)].a;
        lateral = os.y_g().head<2>().dot(a);
        ++st.vertex_lines;
        through_vertex = true;
      }
      const Vec3 origin = lateral * os.y_g() + Vec3(0, 0, z_c);
      const LineHits fast = os.hits(lateral);
      const LineHits direct = section_hits(sec, theta, lateral);
      const LineHits indexed = SectionIndex(sec).hits(theta, lateral);
      // Bitwise the same as the sorted query: Q_r's perturbed poses and the grid agree.
      expect_same_hits(indexed, direct);
      expect_same_hits(direct, fast);
      ASSERT_EQ(direct.first.hit, fast.first.hit);
      // Through a vertex of the section the line meets an edge of the mesh: the reference
      // widens its barycentric bounds so that rounding cannot make it miss both faces.
      const LineHits slow = extreme_hits_bruteforce(mesh, origin, os.x_g(), through_vertex ? 1e-10 : 0.0);
      ++st.lines;
      ASSERT_EQ(fast.first.hit, slow.first.hit) << "theta " << theta << " lateral " << lateral << " z " << z_c;
      if (!fast.first.hit) continue;
      ++st.hits;
      EXPECT_NEAR(fast.first.s, slow.first.s, 1e-9);
      EXPECT_NEAR(fast.last.s, slow.last.s, 1e-9);
      // The same face, or on an edge one that faces the finger exactly as much.
      EXPECT_NEAR(fast.first.n_out_O.dot(os.x_g()), slow.first.n_out_O.dot(os.x_g()), 1e-12);
      EXPECT_NEAR(fast.last.n_out_O.dot(os.x_g()), slow.last.n_out_O.dot(os.x_g()), 1e-12);
    }
  }
}

TEST(Section, AgreesWithBruteForceOnRandomLines) {
  std::mt19937_64 rng(20241213);
  Stats st;
  for (int shape = 0; shape < 12; ++shape) {
    TriangleMesh m = star_frustum(rng, 12 + 7 * shape, 15, 50, 30, 0.7 + 0.05 * shape);
    if (shape % 3 == 1) {
      // Tilted: faces with z components, triangles that cross the plane in every way.
      rotate(m, (Eigen::AngleAxisd(0.3, Vec3(1, 2, 0).normalized())).toRotationMatrix());
    }
    cross_check(m, rng, 800, st);
  }
  TriangleMesh box = test::box_mesh(60, 40, 20, Vec3(-30, -20, -10));
  cross_check(box, rng, 800, st);
  EXPECT_GE(st.lines, 10000);
  EXPECT_GT(st.hits, st.lines / 3);
  EXPECT_GT(st.vertex_lines, 1000);
}

TEST(Section, IndexedOpenStripIsTheSortedOneBitForBit) {
  // SectionIndex's strip query (Q_r's perturbed poses, SPEC §11.4) on concave and tilted
  // sections: the same supremum as OrientedSection's, bit for bit, and the same "none".
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI), ul(-55, 55), uw(0, 40), uz(-12, 12);
  int found = 0, none = 0;
  for (int shape = 0; shape < 8; ++shape) {
    TriangleMesh m = star_frustum(rng, 12 + 9 * shape, 15, 50, 30, 0.7 + 0.05 * shape);
    if (shape % 2 == 1) rotate(m, (Eigen::AngleAxisd(0.3, Vec3(1, 2, 0).normalized())).toRotationMatrix());
    const Section sec = cross_section(m, uz(rng));
    const SectionIndex index(sec);
    for (int i = 0; i < 300; ++i) {
      const double theta = ut(rng), lo = ul(rng), hi = lo + uw(rng);
      const std::optional<double> a = OrientedSection(sec, theta).max_s_in_open_strip(lo, hi);
      const std::optional<double> b = index.max_s_in_open_strip(theta, lo, hi);
      ASSERT_EQ(a.has_value(), b.has_value()) << shape << " " << theta << " " << lo << " " << hi;
      if (!a) {
        ++none;
        continue;
      }
      ++found;
      EXPECT_EQ(*a, *b);
    }
  }
  EXPECT_GT(found, 1500);
  EXPECT_GT(none, 50);
}

TEST(Section, BoxHitsAndEdgeRule) {
  const TriangleMesh box = test::box_mesh(60, 40, 20, Vec3(-30, -20, -10));
  const Section sec = cross_section(box, 0.0);
  EXPECT_EQ(sec.segments.size(), 8u);  // two triangles per side wall
  const OrientedSection os(sec, 0.0);
  const LineHits h = os.hits(5.0);
  ASSERT_TRUE(h.first.hit);
  EXPECT_DOUBLE_EQ(h.first.s, -30.0);
  EXPECT_DOUBLE_EQ(h.last.s, 30.0);
  EXPECT_EQ(h.first.n_out_O, Vec3(-1, 0, 0));
  EXPECT_EQ(h.last.n_out_O, Vec3(1, 0, 0));
  EXPECT_FALSE(os.hits(20.5).first.hit);
  // Along the wall y = 20 the line is parallel to the ±y faces, but it still meets the
  // ±x walls at their edges.
  const LineHits edge = os.hits(20.0);
  ASSERT_TRUE(edge.first.hit);
  EXPECT_DOUBLE_EQ(edge.first.s, -30.0);
  // At 45° through the corner (30, 20): both walls are hit there; finger 2 takes the face
  // facing it most (greatest n·x_g): at θ = atan(20/30) + a bit, the +x wall.
  const double theta = std::atan2(20.0, 30.0);
  const OrientedSection diag(sec, theta);
  const LineHits c = diag.hits(0.0);
  ASSERT_TRUE(c.last.hit);
  EXPECT_NEAR(c.last.s, std::hypot(30.0, 20.0), 1e-12);
  EXPECT_EQ(c.last.n_out_O, Vec3(1, 0, 0));  // cos θ = 0.83 > sin θ = 0.55
}

TEST(Section, OpenStripSupremum) {
  // An L-shaped plan: 40 × 10 bar plus a 10 × 30 leg; at θ = 0 the strip y ∈ (−5, 25)
  // sees the bar's end at x = 40 for y < 10 and the leg at x = 10 above.
  const TriangleMesh bar = test::merged(test::box_mesh(40, 10, 10, Vec3(0, 0, -5)), test::box_mesh(10, 20, 10, Vec3(0, 10, -5)));
  const Section sec = cross_section(bar, 0.0);
  const OrientedSection os(sec, 0.0);
  EXPECT_DOUBLE_EQ(*os.max_s_in_open_strip(-5, 25), 40.0);
  EXPECT_DOUBLE_EQ(*os.max_s_in_open_strip(12, 25), 10.0);
  // Open: a strip ending exactly where the bar begins does not see it.
  EXPECT_DOUBLE_EQ(*os.max_s_in_open_strip(10, 40), 10.0);
  EXPECT_FALSE(os.max_s_in_open_strip(30, 40).has_value());
  EXPECT_FALSE(os.max_s_in_open_strip(-20, 0).has_value());
  // Matches dense sampling of lines.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI), ul(-40, 40), uw(0.5, 30);
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const OrientedSection o(sec, ut(rng));
    const double lo = ul(rng), hi = lo + uw(rng);
    // s is piecewise linear in the lateral offset: its sup over the strip is at a section
    // vertex inside it or at an end, so sample exactly there (ends just inside).
    std::vector<double> ls = {lo + 1e-9, hi - 1e-9};
    for (const SectionSegment& g : sec.segments) {
      for (const Vec2& p : {g.a, g.b}) {
        const double l = o.y_g().head<2>().dot(p);
        if (l > lo && l < hi) ls.push_back(l);
      }
    }
    double sampled = -INFINITY;
    for (double l : ls) {
      const LineHits h = o.hits(l);
      if (h.last.hit) sampled = std::max(sampled, h.last.s);
    }
    const auto exact = o.max_s_in_open_strip(lo, hi);
    if (sampled == -INFINITY) {
      EXPECT_FALSE(exact.has_value());
      continue;
    }
    ASSERT_TRUE(exact.has_value());
    EXPECT_NEAR(*exact, sampled, 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace fingerforge
