#pragma once
// The statistics of the measures-against-physics study (issue 15 §3 and §5, docs/validation.md
// "Which measure predicts physics"): Kendall's τ-b with ties and a seeded percentile bootstrap
// interval for it, Pearson's correlation, and quantiles (NumPy's default, linear between order
// statistics). Values are compared exactly: round them first (round9) when ties should be found
// through rounding noise.
#include <cstdint>
#include <optional>
#include <vector>

namespace fingerforge::sim {

// A SplitMix64 stream (core/random_stream.hpp's mixer) from a seed: the draws of the bootstrap
// and of validate --sample.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  // In [0, n), n ≥ 1, as the draw modulo n (its bias is below n / 2⁶⁴).
  std::uint64_t below(std::uint64_t n) { return next() % n; }

 private:
  std::uint64_t state_;
};

// Kendall's τ-b of the pairs (x_i, y_i): (C − D) / √((n₀ − n₁)(n₀ − n₂)) with n₀ = n(n − 1)/2,
// n₁ and n₂ the pairs tied in x and in y (a pair tied in both counts in both, and is neither
// concordant nor discordant). O(n log n) (Knight 1966). nullopt when n < 2 or either side is
// all ties (the denominator is 0). x and y must have the same size.
[[nodiscard]] std::optional<double> kendall_tau_b(const std::vector<double>& x, const std::vector<double>& y);

// The same by counting every pair: the reference of the tests.
[[nodiscard]] std::optional<double> kendall_tau_b_pairs(const std::vector<double>& x, const std::vector<double>& y);

// Pearson's product-moment correlation; nullopt when n < 2 or either side has no variance.
[[nodiscard]] std::optional<double> pearson(const std::vector<double>& x, const std::vector<double>& y);

// The p-quantile (0 ≤ p ≤ 1) of v, linear between the order statistics at (n − 1)·p (NumPy's
// default, Hyndman–Fan type 7). nullopt when v is empty.
[[nodiscard]] std::optional<double> quantile(std::vector<double> v, double p);

struct Interval {
  double lo = 0.0, hi = 0.0;
};

// The percentile bootstrap interval of τ-b at `level` (0.95: the 2.5 and 97.5 % quantiles of
// `resamples` τ-b of the pairs drawn with replacement). The draws are SplitMix64 from `seed`:
// the same inputs and seed give the same interval. Resamples whose τ-b is undefined are left
// out; nullopt when τ-b of the data is undefined or no resample has one.
[[nodiscard]] std::optional<Interval> kendall_bootstrap_interval(const std::vector<double>& x,
                                                                 const std::vector<double>& y, std::uint64_t seed,
                                                                 int resamples = 2000, double level = 0.95);

// The paired percentile bootstrap interval of τ-b(a, y) − τ-b(b, y): each resample draws one set
// of indices (SplitMix64 from `seed`, as above) and takes both τ-b on it, so that what the two
// measures share cancels. Whether `a` ranks y better than `b` does: an interval above 0. Resamples
// where either τ-b is undefined are left out; nullopt when either is undefined on the data or no
// resample has both. a, b and y must have the same size.
[[nodiscard]] std::optional<Interval> kendall_difference_interval(const std::vector<double>& a,
                                                                  const std::vector<double>& b,
                                                                  const std::vector<double>& y, std::uint64_t seed,
                                                                  int resamples = 2000, double level = 0.95);

}  // namespace fingerforge::sim
