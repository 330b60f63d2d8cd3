// OrientedSection (a mesh's exact section) and OrientedBand (a point cloud's band) implement
// one contract (contact/section.hpp): the tip-line hits of one θ, the axes, and the open
// strip's supremum. One typed suite checks both against hand-derived values on a 60 × 40 mm
// box and against their direct (unsorted) queries, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fingerforge/contact/point_band.hpp"
#include "fingerforge/contact/section.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

// The box 60 (x) × 40 (y) × 20 (z) centred on the origin, the contact plane z_c = 0.1.
struct SectionModel {
  using Oriented = OrientedSection;
  static constexpr double kPosition = 1e-12;  // how exactly the walls are found, mm
  Section section = cross_section(test::box_mesh(60, 40, 20, Vec3(-30, -20, -10)), 0.1);
  [[nodiscard]] OrientedSection oriented(double theta) const { return {section, theta}; }
  [[nodiscard]] LineHits direct(double theta, double l) const { return section_hits(section, theta, l); }
  [[nodiscard]] std::optional<double> direct_strip(double theta, double lo, double hi) const {
    return SectionIndex(section).max_s_in_open_strip(theta, lo, hi);
  }
};

struct BandModel {
  using Oriented = OrientedBand;
  static constexpr double kPosition = 1e-9;  // the cloud has points on the walls themselves
  PointBand band = point_band(test::box_walls(60, 40, 20, 0.25), 0.1, 0.5);
  [[nodiscard]] OrientedBand oriented(double theta) const { return {band, theta}; }
  [[nodiscard]] LineHits direct(double theta, double l) const { return band_hits(band, theta, l); }
  [[nodiscard]] std::optional<double> direct_strip(double theta, double lo, double hi) const {
    return band_max_s_in_open_strip(band, theta, lo, hi);
  }
};

template <class Model>
class OrientedQuery : public ::testing::Test {
 protected:
  Model model;
};
using Models = ::testing::Types<SectionModel, BandModel>;
TYPED_TEST_SUITE(OrientedQuery, Models);

TYPED_TEST(OrientedQuery, AxesAreTheGrippersOfTheta) {
  for (double theta : {0.0, 0.3, 2.0, -1.1}) {
    const auto q = this->model.oriented(theta);
    EXPECT_EQ(q.x_g(), Vec3(std::cos(theta), std::sin(theta), 0.0));
    EXPECT_EQ(q.y_g(), Vec3(-std::sin(theta), std::cos(theta), 0.0));
  }
}

TYPED_TEST(OrientedQuery, BoxWallsAreTheFirstAndLastHits) {
  const double tol = TypeParam::kPosition;
  const auto q = this->model.oriented(0.0);
  const LineHits h = q.hits(5.0);
  ASSERT_TRUE(h.first.hit && h.last.hit);
  EXPECT_NEAR(h.first.s, -30.0, tol);
  EXPECT_NEAR(h.last.s, 30.0, tol);
  EXPECT_EQ(h.first.n_out_O, Vec3(-1, 0, 0));
  EXPECT_EQ(h.last.n_out_O, Vec3(1, 0, 0));
  // Turned by π/2 the line along +y at lateral offset l = −x: the ±y walls at ∓20.
  const auto q90 = this->model.oriented(M_PI / 2);
  const LineHits v = q90.hits(-7.0);
  ASSERT_TRUE(v.first.hit);
  EXPECT_NEAR(v.first.s, -20.0, 1e-9);
  EXPECT_NEAR(v.last.s, 20.0, 1e-9);
  EXPECT_NEAR(v.first.n_out_O.y(), -1.0, 1e-12);
  // Beyond the box (and beyond the band's radius) the line meets nothing.
  EXPECT_FALSE(q.hits(21.0).first.hit);
  EXPECT_FALSE(q.hits(-21.0).last.hit);
}

TYPED_TEST(OrientedQuery, TurningByPiSwapsFirstAndLast) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ut(0, M_PI), ul(-25, 25);
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const double theta = ut(rng), l = ul(rng);
    const LineHits a = this->model.oriented(theta).hits(l);
    const LineHits b = this->model.oriented(theta + M_PI).hits(-l);
    ASSERT_EQ(a.first.hit, b.first.hit) << theta << " " << l;
    if (!a.first.hit) continue;
    ++hits;
    EXPECT_NEAR(a.first.s, -b.last.s, 1e-9);
    EXPECT_NEAR(a.last.s, -b.first.s, 1e-9);
  }
  EXPECT_GT(hits, 100);
}

TYPED_TEST(OrientedQuery, SortedQueryIsTheDirectOneBitForBit) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI), ul(-40, 40);
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    const double theta = ut(rng), l = ul(rng);
    const LineHits a = this->model.oriented(theta).hits(l);
    const LineHits b = this->model.direct(theta, l);
    ASSERT_EQ(a.first.hit, b.first.hit);
    if (!a.first.hit) continue;
    ++hits;
    EXPECT_EQ(a.first.s, b.first.s);
    EXPECT_EQ(a.last.s, b.last.s);
    EXPECT_EQ(a.first.face, b.first.face);
    EXPECT_EQ(a.last.face, b.last.face);
  }
  EXPECT_GT(hits, 100);
}

// The single query at an arbitrary θ (Q_r's perturbed poses with SPEC §11.4's check 3) is the
// sorted one, bit for bit, so that a perturbed pose on the grid is judged as the grid judges it.
TYPED_TEST(OrientedQuery, OpenStripDirectQueryIsTheSortedOneBitForBit) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI), ul(-40, 40), uw(0, 30);
  int found = 0;
  for (int i = 0; i < 400; ++i) {
    const double theta = ut(rng), lo = ul(rng), hi = lo + (i % 50 == 0 ? 0.0 : uw(rng));
    const std::optional<double> a = this->model.oriented(theta).max_s_in_open_strip(lo, hi);
    const std::optional<double> b = this->model.direct_strip(theta, lo, hi);
    ASSERT_EQ(a.has_value(), b.has_value()) << theta << " " << lo << " " << hi;
    if (!a) continue;
    ++found;
    EXPECT_EQ(*a, *b);
  }
  EXPECT_GT(found, 100);
}

TYPED_TEST(OrientedQuery, OpenStripSupremumIsTheFarWall) {
  const auto q = this->model.oriented(0.0);
  EXPECT_NEAR(*q.max_s_in_open_strip(-5.0, 5.0), 30.0, TypeParam::kPosition);
  EXPECT_FALSE(q.max_s_in_open_strip(25.0, 30.0).has_value());
  EXPECT_FALSE(q.max_s_in_open_strip(-30.0, -25.0).has_value());
}

}  // namespace
}  // namespace fingerforge
