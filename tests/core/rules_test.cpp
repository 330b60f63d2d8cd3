// SPEC's small rules (core/rules.hpp) on hand-derived cases.
#include <gtest/gtest.h>

#include <cmath>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/rules.hpp"

namespace fingerforge {
namespace {

TEST(Rules, Round9IsTheNineDecimalKey) {
  EXPECT_EQ(round9(0.8428), 842'800'000);
  EXPECT_EQ(round9(-0.8428), -842'800'000);
  // Values that differ below the 9th decimal rank as equal; a difference at it does not.
  EXPECT_EQ(round9(0.1 + 0.2), round9(0.3));
  EXPECT_EQ(round9(0.5 + 4e-11), round9(0.5));
  EXPECT_NE(round9(0.5 + 1e-9), round9(0.5));
  EXPECT_EQ(round9(2.5e-9), 3);  // halves away from zero, as llround
}

TEST(Rules, Quantize6IsTheMicroKey) {
  EXPECT_EQ(quantize6(0.5), 500'000);
  EXPECT_EQ(quantize6(-3.0), -3'000'000);
  EXPECT_EQ(quantize6(1e-7), 0);
  EXPECT_EQ(quantize6(-2.5e-6), -3);
  // SPEC §6: qθ as two's complement.
  EXPECT_EQ(static_cast<std::uint64_t>(quantize6(-1e-6)), ~std::uint64_t{0});
}

TEST(Rules, Fnv1a64MatchesTheReferenceVectors) {
  // The FNV-1a 64 test vectors of the algorithm's authors, and SPEC §6's "housing".
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(fnv1a64("housing"), 0x56785ce109cf091cull);
  // Incremental: the bytes added in pieces hash as the whole.
  Fnv1a64 h;
  h.add("foo");
  h.add("bar", 3);
  EXPECT_EQ(h.h, fnv1a64("foobar"));
  static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
}

TEST(Rules, QnetIsThePapersWeightedSum) {
  const QualityWeights w;  // 0.25 each
  EXPECT_NEAR(q_net(w, 0.8, 0.4, 1.0, 0.2), 0.6, 1e-15);
  const QualityWeights w2{0.4, 0.3, 0.2, 0.1, std::nullopt};
  EXPECT_NEAR(q_net(w2, 1.0, 0.5, 0.0, 1.0), 0.4 + 0.15 + 0.1, 1e-15);
  // The order of operations the stored results use: ((w·fc + w·com) + w·r) + w·v.
  const QualityWeights w3{0.1, 0.2, 0.3, 0.4, std::nullopt};
  const double fc = 0.7, com = 0.3, r = 0.9, v = 0.11;
  const double expect = ((0.1 * fc + 0.2 * com) + 0.3 * r) + 0.4 * v;
  EXPECT_EQ(q_net(w3, fc, com, r, v), expect);
}

TEST(Rules, WeightsAreCheckedOnceNamingTheField) {
  auto message = [](const QualityWeights& w) -> std::string {
    try {
      w.validate("quality.weights");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(QualityWeights{}), "");
  EXPECT_EQ(message(QualityWeights{0.25 + 4e-10, 0.25, 0.25, 0.25, std::nullopt}), "");  // within 1e-9: kept as is
  EXPECT_NE(message(QualityWeights{0.25 + 2e-9, 0.25, 0.25, 0.25, std::nullopt}).find("sum to 1"), std::string::npos);
  EXPECT_NE(message(QualityWeights{0.5, -0.1, 0.3, 0.3, std::nullopt}).find("quality.weights.com"), std::string::npos);
  EXPECT_NE(message(QualityWeights{std::nan(""), 0.25, 0.25, 0.25, std::nullopt}), "");
}

}  // namespace
}  // namespace fingerforge
