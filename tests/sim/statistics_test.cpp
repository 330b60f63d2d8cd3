// The study's statistics (sim/statistics.hpp) against hand-computed values, SciPy 1.10's
// (Debian python3-scipy, derived once: scipy.stats.kendalltau / pearsonr, numpy.quantile;
// the commands are in the comments) and the O(n²) pair count on many seeded inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "fingerforge/core/random_stream.hpp"
#include "fingerforge/sim/statistics.hpp"

namespace fingerforge::sim {
namespace {

TEST(SimStatistics, KendallTauBWithoutTiesIsConcordantMinusDiscordantOverAllPairs) {
  // Adjacent pairs swapped: 4 of the 28 pairs discordant, (24 − 4)/28 = 5/7.
  const std::vector<double> x{1, 2, 3, 4, 5, 6, 7, 8}, y{2, 1, 4, 3, 6, 5, 8, 7};
  EXPECT_NEAR(*kendall_tau_b(x, y), 20.0 / 28.0, 1e-15);
  EXPECT_NEAR(*kendall_tau_b(x, x), 1.0, 1e-15);
  const std::vector<double> rev{8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_NEAR(*kendall_tau_b(x, rev), -1.0, 1e-15);
}

TEST(SimStatistics, KendallTauBWithTiesMatchesTheHandCountAndScipy) {
  // x ties: {0.2, 0.2} and {0.5 ×3}: n₁ = 1 + 3 = 4; y ties: {2, 2}, {5, 5}: n₂ = 2; n₀ = 28.
  // By hand: C = 15, D = 8 (pairs tied in either are neither), so (15 − 8)/√(24·26) = 0.280224…
  // scipy.stats.kendalltau([.1,.2,.2,.4,.5,.5,.5,.9], [1,3,2,2,5,5,4,0]) = 0.28022426915890253.
  const std::vector<double> x{0.1, 0.2, 0.2, 0.4, 0.5, 0.5, 0.5, 0.9}, y{1, 3, 2, 2, 5, 5, 4, 0};
  EXPECT_NEAR(*kendall_tau_b(x, y), 7.0 / std::sqrt(24.0 * 26.0), 1e-15);
  EXPECT_NEAR(*kendall_tau_b(x, y), 0.28022426915890253, 1e-15);
  EXPECT_NEAR(*kendall_tau_b_pairs(x, y), 0.28022426915890253, 1e-15);
}

TEST(SimStatistics, KendallTauBIsUndefinedWhenOneSideIsAllTies) {
  EXPECT_FALSE(kendall_tau_b({1, 2, 3}, {4, 4, 4}));
  EXPECT_FALSE(kendall_tau_b({1}, {2}));
  EXPECT_FALSE(kendall_tau_b_pairs({1, 2, 3}, {4, 4, 4}));
}

TEST(SimStatistics, KendallTauBEqualsThePairCountOnSeededInputs) {
  std::uint64_t s = 12345;
  auto draw = [&](int levels) {
    s += kGoldenGamma;
    return static_cast<double>(mix64(s) % static_cast<std::uint64_t>(levels));
  };
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 2 + trial % 60;
    const int levels = 2 + trial % 11;  // few levels: many ties
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      x[i] = draw(levels);
      y[i] = draw(trial % 3 == 0 ? 1000 : levels);
    }
    const auto fast = kendall_tau_b(x, y), slow = kendall_tau_b_pairs(x, y);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << "input " << trial;
    if (fast) {
      EXPECT_NEAR(*fast, *slow, 1e-12) << "input " << trial;
    }
  }
}

TEST(SimStatistics, PearsonAndQuantilesMatchHandValues) {
  // x̄ = 3, ȳ = 4: Σdxdy = 6, Σdx² = 10, Σdy² = 6: 6/√60 = √0.6 (scipy.stats.pearsonr: 0.7745966692414834).
  EXPECT_NEAR(*pearson({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}), std::sqrt(0.6), 1e-15);
  EXPECT_NEAR(*pearson({1, 2, 3}, {-2, -4, -6}), -1.0, 1e-15);
  EXPECT_FALSE(pearson({1, 1, 1}, {1, 2, 3}));
  // Sorted 1 1 2 3 4 5 6 9: p = 0.1 at h = 0.7 → 1; 0.9 at 6.3 → 6 + 0.3·3 = 6.9; median 3.5
  // (numpy.quantile and numpy.median: 1.0, 6.9, 3.5).
  const std::vector<double> v{3, 1, 4, 1, 5, 9, 2, 6};
  EXPECT_NEAR(*quantile(v, 0.1), 1.0, 1e-15);
  EXPECT_NEAR(*quantile(v, 0.9), 6.9, 1e-14);
  EXPECT_NEAR(*quantile(v, 0.5), 3.5, 1e-15);
  EXPECT_EQ(*quantile(v, 0.0), 1.0);
  EXPECT_EQ(*quantile(v, 1.0), 9.0);
  EXPECT_FALSE(quantile({}, 0.5));
}

TEST(SimStatistics, BootstrapIntervalIsSeededAndHoldsTheEstimate) {
  std::vector<double> x, y;
  std::uint64_t s = 7;
  for (int i = 0; i < 40; ++i) {
    s += kGoldenGamma;
    x.push_back(i);
    y.push_back(i + static_cast<double>(mix64(s) % 25));  // a noisy rising relation
  }
  const double tau = *kendall_tau_b(x, y);
  const auto a = kendall_bootstrap_interval(x, y, 1), b = kendall_bootstrap_interval(x, y, 1),
             c = kendall_bootstrap_interval(x, y, 2);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->lo, b->lo);
  EXPECT_EQ(a->hi, b->hi);
  EXPECT_NE(a->lo, c->lo);
  EXPECT_LT(a->lo, tau);
  EXPECT_GT(a->hi, tau);
  EXPECT_LE(a->hi, 1.0);
  // Perfect agreement: every resample with two distinct values has τ-b = 1.
  const std::vector<double> z{1, 2, 3, 4, 5, 6};
  const auto p = kendall_bootstrap_interval(z, z, 3);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->lo, 1.0);
  EXPECT_EQ(p->hi, 1.0);
  EXPECT_FALSE(kendall_bootstrap_interval({1, 2, 3}, {0, 0, 0}, 1));
}

// The paired difference against the slow reference: the same SplitMix64 draws (one index per
// pair, both measures on it), each τ-b by counting pairs, NumPy's quantile of the differences.
// Swapping the measures negates it; a measure against itself differs by 0 in every resample.
TEST(SimStatistics, PairedDifferenceIntervalMatchesThePairCountReferenceOnSeededInputs) {
  for (std::uint64_t trial = 1; trial <= 25; ++trial) {
    std::vector<double> a, b, y;
    std::uint64_t s = trial * 1000;
    const int n = 8 + static_cast<int>(trial % 17);
    for (int i = 0; i < n; ++i) {
      s += kGoldenGamma;
      const double noise = static_cast<double>(mix64(s) % 9);
      y.push_back(static_cast<double>(mix64(s ^ 0x55) % 6));  // ties in the outcome
      a.push_back(y.back() + 0.5 * noise);
      b.push_back(static_cast<double>(mix64(s ^ 0xaa) % 5));  // ties, unrelated
    }
    const int resamples = 300;
    const auto got = kendall_difference_interval(a, b, y, trial, resamples);
    SplitMix64 rng(trial);
    std::vector<double> diffs;
    for (int r = 0; r < resamples; ++r) {
      std::vector<double> ra, rb, ry;
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(n)));
        ra.push_back(a[k]);
        rb.push_back(b[k]);
        ry.push_back(y[k]);
      }
      const auto ta = kendall_tau_b_pairs(ra, ry), tb = kendall_tau_b_pairs(rb, ry);
      if (ta && tb) diffs.push_back(*ta - *tb);
    }
    ASSERT_TRUE(got) << trial;
    EXPECT_NEAR(got->lo, *quantile(diffs, 0.025), 1e-12) << trial;
    EXPECT_NEAR(got->hi, *quantile(diffs, 0.975), 1e-12) << trial;
    const auto swapped = kendall_difference_interval(b, a, y, trial, resamples);
    ASSERT_TRUE(swapped);
    EXPECT_NEAR(swapped->lo, -got->hi, 1e-12);
    EXPECT_NEAR(swapped->hi, -got->lo, 1e-12);
    const auto self = kendall_difference_interval(a, a, y, trial, resamples);
    ASSERT_TRUE(self);
    EXPECT_EQ(self->lo, 0.0);
    EXPECT_EQ(self->hi, 0.0);
  }
  EXPECT_FALSE(kendall_difference_interval({1, 2, 3}, {1, 1, 1}, {1, 2, 3}, 1));
}

}  // namespace
}  // namespace fingerforge::sim
