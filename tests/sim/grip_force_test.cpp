// The least holding force's bracket (sim/grip_force.hpp) on injected predicates, without physics.
// least_holding_force itself against a closed form: SimClosedForm.BoxLifts… (closed_form_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/sim/grip_force.hpp"
#include "fingerforge/core/error.hpp"

namespace fingerforge::sim {
namespace {

// The least whole x ≥ t in [1, 140], by looking at every one.
std::optional<double> brute_least(double t) {
  for (int x = 1; x <= 140; ++x)
    if (x >= t) return x;
  return std::nullopt;
}

TEST(SimGripForce, BracketFindsTheLeastWholeForceForEveryThresholdAndGuess) {
  for (double t = 0.3; t < 150; t += 0.7) {
    const auto want = brute_least(t);
    for (const std::optional<double> guess : {std::optional<double>(), std::optional<double>(t),
                                              std::optional<double>(3 * t), std::optional<double>(t / 3 + 1)}) {
      ThresholdSearch s;
      s.start = guess;
      int calls = 0;
      const ThresholdResult r = least_true(s, [&](double x) {
        ++calls;
        EXPECT_EQ(x, std::round(x)) << "a whole number of newtons";
        return x >= t;
      });
      ASSERT_EQ(r.least.has_value(), want.has_value()) << t;
      if (want) {
        EXPECT_EQ(*r.least, *want) << "threshold " << t;
        if (*want > 1) {
          ASSERT_TRUE(r.below);
          EXPECT_EQ(*r.below, *want - 1) << t;
        } else {
          EXPECT_FALSE(r.below);
        }
      }
      EXPECT_EQ(static_cast<int>(r.tries.size()), calls);
      EXPECT_LE(calls, 12) << "threshold " << t;  // log2(140) + 2 without a guess
    }
  }
}

TEST(SimGripForce, AGoodGuessSavesTrialsAndKnownValuesAreNotTriedAgain) {
  const double t = 23.4;
  ThresholdSearch plain, guided;
  guided.start = 24.0;
  auto pred = [&](double x) { return x >= t; };
  const ThresholdResult a = least_true(plain, pred), b = least_true(guided, pred);
  EXPECT_EQ(*a.least, 24.0);
  EXPECT_EQ(*b.least, 24.0);
  // Without a guess: 140, 1, then halving the 139 N to 1 N on whole newtons: 2 + 7 trials. From 24 N: 24 (holds),
  // 18 (not), then 21, 23 (halving): 4.
  EXPECT_EQ(a.tries.size(), 9u);
  EXPECT_EQ(b.tries.size(), 4u);
  // A known hold at 70 N: 140 is not tried.
  const ThresholdResult c = least_true(plain, pred, {{70.0, true}});
  EXPECT_EQ(*c.least, 24.0);
  for (const ThresholdTry& k : c.tries) EXPECT_NE(k.x, 70.0);
  for (const ThresholdTry& k : c.tries) EXPECT_NE(k.x, 140.0);
  // Known points that are not monotone (held at 70 and 140 N, not at 85 and 104: a skew plate's
  // resting verdicts over five cycles): the bracket is below the least known hold, never one with
  // its false end above its true end (which returned 70 unsearched).
  ThresholdSearch from_guess;
  from_guess.start = 19.0;
  const ThresholdResult d =
      least_true(from_guess, pred, {{70.0, true}, {85.0, false}, {104.0, false}, {140.0, true}});
  ASSERT_TRUE(d.least);
  EXPECT_EQ(*d.least, 24.0);
  EXPECT_EQ(*d.below, 23.0);
  for (const ThresholdTry& k : d.tries) EXPECT_LT(k.x, 70.0);
  // Never holds; always holds.
  EXPECT_FALSE(least_true(plain, [](double) { return false; }).least);
  const ThresholdResult all = least_true(guided, [](double) { return true; });
  EXPECT_EQ(*all.least, 1.0);
  EXPECT_FALSE(all.below);
  ThresholdSearch bad;
  bad.max = 0.5;
  EXPECT_THROW((void)least_true(bad, pred), InputError);
}

}  // namespace
}  // namespace fingerforge::sim
