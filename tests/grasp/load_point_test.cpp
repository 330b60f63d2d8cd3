// The load point of SPEC §11.3 (grasp/hold.hpp): LoadPointIndex::farthest gives farthest_point's
// answer bit for bit (same index, same distance, same point) on seeded inputs, including
// duplicated and collinear hull points, every point inside the triangle, flat triangles and
// far-away triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/hold.hpp"

namespace fingerforge::grasp {
namespace {

using Triangle = std::array<Vec3, 3>;

// 0 on mismatch details via gtest; returns whether they match exactly.
bool same(const std::vector<Vec3>& points, const LoadPointIndex& index, const Triangle& tri) {
  const LoadPoint a = farthest_point(points, tri);
  const LoadPoint b = index.farthest(tri);
  const bool ok = a.index == b.index && a.distance == b.distance && a.p_O == b.p_O;
  EXPECT_TRUE(ok) << "brute force index " << a.index << " d = " << a.distance << ", index " << b.index
                  << " d = " << b.distance;
  return ok;
}

TEST(LoadPointIndex, KnownAnswers) {
  // A square's corners and centre; a small triangle about the origin: the farthest corner, ties to
  // the lower index.
  const std::vector<Vec3> square = {Vec3(0, 0, 0), Vec3(10, 10, 1), Vec3(-10, 10, 2), Vec3(-10, -10, 3),
                                    Vec3(10, -10, 4)};
  const Triangle tri = {Vec3(-1, 0, 5), Vec3(1, 1, 5), Vec3(1, -1, 5)};
  const LoadPoint lp = farthest_point(square, tri);
  EXPECT_EQ(lp.index, 2u);  // (−10, ±10) are 9 + … farther than (10, ±10); the lower index of the two
  EXPECT_NEAR(lp.distance, std::hypot(9.0, 10.0), 1e-12);
  EXPECT_EQ(lp.p_O, square[2]);
  const LoadPointIndex index(square);
  EXPECT_EQ(index.candidates(), 5u);  // the centre is point 0, always kept
  EXPECT_TRUE(same(square, index, tri));
  // Every point inside the triangle: distance 0, index 0.
  const Triangle big = {Vec3(-100, -100, 0), Vec3(100, -100, 0), Vec3(0, 100, 0)};
  EXPECT_EQ(farthest_point(square, big).index, 0u);
  EXPECT_EQ(farthest_point(square, big).distance, 0.0);
  EXPECT_TRUE(same(square, index, big));
  // No points: distance 0 at the origin.
  EXPECT_EQ(farthest_point({}, tri).distance, 0.0);
  EXPECT_EQ(LoadPointIndex(std::span<const Vec3>{}).farthest(tri).index, 0u);
  const std::vector<Vec3> bad = {Vec3(0, std::nan(""), 0)};
  EXPECT_THROW(LoadPointIndex{bad}, InputError);
}

TEST(LoadPointIndex, EqualsTheBruteForceBitForBitOnSeededInputs) {
  std::mt19937_64 rng(411);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int queries = 0;
  int mismatches = 0;
  std::size_t candidates = 0, points_total = 0;
  for (int set = 0; set < 400; ++set) {
    const int family = set % 5;
    const double size = 5.0 + 100.0 * std::abs(u(rng));
    std::vector<Vec3> points;
    const int n = 20 + static_cast<int>(500 * std::abs(u(rng)));
    for (int i = 0; i < n; ++i) {
      Vec3 p(size * u(rng), size * u(rng), size * u(rng));
      if (family == 1) p.x() = std::round(p.x() / size * 3) * size / 3;  // points on a few lines
      if (family == 2) {  // a box's outline with collinear points on each side, and the inside
        const int side = i % 5;
        const double t = size * u(rng);
        if (side == 0) p.head<2>() << size, t;
        if (side == 1) p.head<2>() << -size, t;
        if (side == 2) p.head<2>() << t, size;
        if (side == 3) p.head<2>() << t, -size;
      }
      if (family == 3) p.head<2>() << size * u(rng) * 0.01, size * u(rng) * 0.01;  // a tight cluster
      points.push_back(p);
    }
    // Duplicates (also of hull points), anywhere in the order.
    for (int k = 0; k < n / 5; ++k) {
      const auto i = static_cast<std::size_t>(std::abs(u(rng)) * (points.size() - 1));
      const auto at = static_cast<std::ptrdiff_t>(std::abs(u(rng)) * (points.size() - 1));
      points.insert(points.begin() + at, points[i]);
    }
    if (family == 4) points.resize(std::min<std::size_t>(points.size(), 2));  // one or two points: flat
    const LoadPointIndex index(points);
    candidates += index.candidates();
    points_total += points.size();
    for (int q = 0; q < 25; ++q) {
      Triangle tri;
      const int kind = q % 6;
      for (auto& v : tri) v = Vec3(size * u(rng), size * u(rng), 0.0);
      if (kind == 1) tri = {Vec3(-3 * size, -3 * size, 0), Vec3(3 * size, -3 * size, 0), Vec3(0, 3 * size, 0)};  // covers all
      if (kind == 2) tri[2] = tri[0] + 0.37 * (tri[1] - tri[0]);  // collinear: a flat triangle
      if (kind == 3) tri[1] = tri[2] = tri[0];                  // a point
      if (kind == 4) tri[1] = points[static_cast<std::size_t>(std::abs(u(rng)) * (points.size() - 1))];  // on a point
      if (kind == 5 && q == 5) {
        for (auto& v : tri) v = Vec3(1e6 * size, 0, 0) + v;  // far away: the fallback
      }
      ++queries;
      if (!same(points, index, tri)) ++mismatches;
    }
  }
  std::printf("[ cross-check ] load point index vs brute force: %d queries on 400 point sets, %d mismatches, "
              "%.1f %% of the points are candidates\n",
              queries, mismatches, 100.0 * static_cast<double>(candidates) / static_cast<double>(points_total));
  EXPECT_EQ(mismatches, 0);
}

// Four contacts (a 2 + 2 finger, issue 17 §1): the distance is to the hull of their horizontal
// projections. By hand, then the index against the brute force on seeded inputs as above.
TEST(LoadPointIndex, FourContactsMeasureFromTheirHull) {
  using Four = std::array<Vec3, 4>;
  // A 20 × 10 rectangle of contacts (listed out of order): a point inside is at 0, one beside a
  // side at its distance to that side, one beyond a corner at its distance to the corner.
  const Four rect = {Vec3(10, 5, 0), Vec3(-10, -5, 0), Vec3(10, -5, 0), Vec3(-10, 5, 0)};
  const std::vector<Vec3> pts = {Vec3(1, 1, 0), Vec3(0, 12, 3), Vec3(13, 9, -2)};
  EXPECT_EQ(farthest_point_of_four(std::span<const Vec3>(pts.data(), 1), rect).distance, 0.0);
  EXPECT_NEAR(farthest_point_of_four(std::span<const Vec3>(pts.data() + 1, 1), rect).distance, 7.0, 1e-12);
  const LoadPoint far = farthest_point_of_four(pts, rect);
  EXPECT_EQ(far.index, 1u);  // 7 beats the corner's hypot(3, 4) = 5
  EXPECT_NEAR(farthest_point_of_four(std::span<const Vec3>(pts.data() + 2, 1), rect).distance, 5.0, 1e-12);
  // A contact inside the triangle of the other three: the triangle's answer, bit for bit.
  const Four inner = {Vec3(-10, 0, 0), Vec3(10, 8, 0), Vec3(10, -8, 0), Vec3(5, 0, 0)};
  const std::array<Vec3, 3> tri = {inner[0], inner[1], inner[2]};
  for (const Vec3& p : {Vec3(30, 0, 0), Vec3(-20, 15, 1), Vec3(0, 1, 0)}) {
    const std::vector<Vec3> one = {p};
    EXPECT_NEAR(farthest_point_of_four(one, inner).distance, farthest_point(one, tri).distance, 1e-12);
  }
  // The index against the brute force: 300 seeded point sets × 20 queries, with contacts in
  // convex position, with one inside, collinear, coincident, covering every point, far away.
  std::mt19937_64 rng(1704);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int queries = 0, mismatches = 0;
  for (int set = 0; set < 300; ++set) {
    const double size = 5.0 + 100.0 * std::abs(u(rng));
    std::vector<Vec3> points;
    const int n = 10 + static_cast<int>(400 * std::abs(u(rng)));
    for (int i = 0; i < n; ++i) points.emplace_back(size * u(rng), size * u(rng), size * u(rng));
    for (int k = 0; k < n / 5; ++k) points.push_back(points[static_cast<std::size_t>(std::abs(u(rng)) * (n - 1))]);
    const LoadPointIndex index(points);
    for (int q = 0; q < 20; ++q) {
      Four c;
      for (auto& v : c) v = Vec3(size * u(rng), size * u(rng), 0.0);
      const int kind = q % 6;
      if (kind == 1) c[3] = 0.3 * c[0] + 0.3 * c[1] + 0.4 * c[2];              // one inside
      if (kind == 2) c[2] = c[0] + 0.4 * (c[1] - c[0]), c[3] = c[0] + 1.7 * (c[1] - c[0]);  // collinear
      if (kind == 3) c[1] = c[2] = c[3] = c[0];                               // one point
      if (kind == 4) c = {Vec3(-3 * size, -3 * size, 0), Vec3(3 * size, -3 * size, 0), Vec3(3 * size, 3 * size, 0),
                          Vec3(-3 * size, 3 * size, 0)};                      // covers all
      if (kind == 5 && q == 5) {
        for (auto& v : c) v += Vec3(1e6 * size, 0, 0);  // far away: the fallback
      }
      const LoadPoint a = farthest_point_of_four(points, c), b = index.farthest_of_four(c);
      ++queries;
      if (!(a.index == b.index && a.distance == b.distance && a.p_O == b.p_O)) {
        if (++mismatches <= 5) ADD_FAILURE() << "set " << set << " query " << q << ": " << a.index << " vs " << b.index;
      }
    }
  }
  std::printf("[ cross-check ] four-contact load point, index vs brute force: %d queries, %d mismatches\n", queries,
              mismatches);
  EXPECT_EQ(mismatches, 0);
}

TEST(LoadPointIndex, AMeshSizedCloudKeepsFewCandidates) {
  // 100,000 points in a disc: the hull's few hundred, and the same answers.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points;
  while (points.size() < 100000) {
    const Vec3 p(50 * u(rng), 50 * u(rng), 20 * u(rng));
    if (p.head<2>().norm() <= 50) points.push_back(p);
  }
  const LoadPointIndex index(points);
  EXPECT_LT(index.candidates(), 2000u);
  for (int q = 0; q < 50; ++q) {
    const Triangle tri = {Vec3(40 * u(rng), 40 * u(rng), 0), Vec3(40 * u(rng), 40 * u(rng), 0),
                          Vec3(40 * u(rng), 40 * u(rng), 0)};
    EXPECT_TRUE(same(points, index, tri));
  }
}

}  // namespace
}  // namespace fingerforge::grasp
