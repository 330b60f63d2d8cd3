// Contact sets at every plausible part size (issue 7 item 5, docs/reliability.md "Numerical
// robustness"): SPEC's Q_fc and Q_com are scale-free and v scales as length³, but rank(G)
// counts σ_i > 1e-9·σ_1 with σ's of mixed units (N and N·mm), so it holds only over a range
// of sizes, which this test measures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

constexpr double kMu = 0.6;

test::Measures at_scale(const ContactSet& c, double s, LpBackend b = LpBackend::in_house) {
  ContactSet q = c;
  for (auto& k : q) k.p_O *= s;
  return test::measure(q, kMu, b);
}

std::vector<ContactSet> sets() {
  std::vector<ContactSet> v = {test::table1_object1(), test::table1_object2()};
  std::mt19937_64 rng(4242);
  while (v.size() < 12) {
    ContactSet c = test::random_inward(rng, 12.0, 0.5, 4.0);
    if (test::measure(c, kMu).lp.force_closure) v.push_back(c);
  }
  return v;
}

TEST(Scale, MeasuresAreTheSameFromAMicrometreToAThousandKilometres) {
  // Sets of about 12 mm scaled by 1e-4 … 1e7: 1 µm to 100 km across. The in-house LP works on
  // an orthonormal null-space basis of G, so d* is unaffected. Q_com's G⁺ loses digits as
  // σ_6/σ_1 falls (∝ 1/s): 1e-10 on it up to 1e6, 1e-8 at 1e7 (measured 1.2e-9). Clp (the
  // reference backend, --lp clp), on the full LP with G's rows in N and N·mm, agrees to 1e-9
  // up to 1e5 (1 km); from 1e6 it reports numerical trouble (so: no force closure) on most of
  // these sets, far outside any plausible part size (the part model warns above 5 m), so
  // that is not asserted here.
  const std::vector<ContactSet> all = sets();
  int compared = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const test::Measures base = at_scale(all[i], 1.0);
    ASSERT_EQ(base.svd.rank, 6);
    ASSERT_TRUE(base.lp.force_closure);
    for (int e = -4; e <= 7; ++e) {
      const double s = std::pow(10.0, e);
      for (LpBackend b : {LpBackend::in_house, LpBackend::clp}) {
        if (b == LpBackend::clp && e > 5) continue;
        const test::Measures m = at_scale(all[i], s, b);
        const std::string what = "set " + std::to_string(i) + " scale 1e" + std::to_string(e) + " " +
                                 std::string(to_string(b));
        EXPECT_EQ(m.svd.rank, 6) << what;
        EXPECT_TRUE(m.lp.force_closure) << what;
        EXPECT_NEAR(m.lp.d, base.lp.d, 1e-9) << what;
        EXPECT_NEAR(m.q_fc, base.q_fc, 1e-9) << what;
        EXPECT_NEAR(m.q_com, base.q_com, e <= 6 ? 1e-10 : 1e-8) << what;
        EXPECT_NEAR(m.v / (base.v * s * s * s), 1.0, 1e-9) << what;  // v = sqrt det(GGᵀ) ∝ s³
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 12 * (12 + 10));
  // Table 1 at 1 µm and 100 km: still the paper's values.
  for (double s : {1e-4, 1e7}) {
    EXPECT_NEAR(at_scale(test::table1_object1(), s).q_fc, 0.75, 1e-9);
    EXPECT_NEAR(at_scale(test::table1_object1(), s).q_com, 2.0 / 3.0, 1e-8);
    EXPECT_NEAR(at_scale(test::table1_object2(), s).q_fc, 1.0, 1e-9);
    EXPECT_NEAR(at_scale(test::table1_object2(), s).q_com, 1.0, 1e-8);
  }
}

TEST(Scale, TheRankToleranceBoundsTheSizesThatWork) {
  // For a large part σ_1 grows with the size (torque rows, N·mm) while σ_6 stays about 1
  // (force rows, N); for a tiny one the other way round. rank 6 needs σ_6 > 1e-9·σ_1, so
  // beyond some size either way G reads as rank-deficient and nothing is in force closure.
  // Measured on Table 1 object 2 (radius 10 mm) at quarter decades: the limits are ~1e9 times
  // outside the plausible 1 mm … 5 m.
  const ContactSet c = test::table1_object2();
  double lo = INFINITY, hi = 0;
  for (int q = -60; q <= 48; ++q) {
    const double s = std::pow(10.0, q / 4.0);
    const test::Measures m = at_scale(c, s);
    EXPECT_TRUE(std::isfinite(m.q_com) && std::isfinite(m.lp.d) && std::isfinite(m.v)) << s;
    if (m.svd.rank == 6) {
      EXPECT_TRUE(m.lp.force_closure) << s;
      lo = std::min(lo, s), hi = std::max(hi, s);
    } else {
      EXPECT_FALSE(m.lp.force_closure) << s;
    }
  }
  std::printf("[robustness] Table 1 object 2 keeps rank 6 from %.3g to %.3g times its size\n", lo, hi);
  EXPECT_LE(lo, 1e-8);
  EXPECT_GE(hi, 1e7);
  EXPECT_GT(lo, 1e-15);  // the limits exist: the test would notice a change to the rank rule
  EXPECT_LT(hi, 1e12);
}

}  // namespace
}  // namespace fingerforge::grasp
