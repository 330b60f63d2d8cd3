// Rank and linear correlation, quantiles and the bootstrap (sim/statistics.hpp).
#include "fingerforge/sim/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/random_stream.hpp"

namespace fingerforge::sim {

namespace {

using Pairs = std::vector<std::pair<double, double>>;

// Σ t(t − 1)/2 over the runs of equal values of a sorted sequence.
template <class It, class Eq>
double tied_pairs(It begin, It end, Eq eq) {
  double n = 0;
  for (It i = begin; i != end;) {
    It j = i;
    while (j != end && eq(*j, *i)) ++j;
    const double t = static_cast<double>(j - i);
    n += t * (t - 1) / 2;
    i = j;
  }
  return n;
}

// Sorts v by its second member, counting the swaps of a merge sort (the discordant pairs of
// a sequence sorted by its first member, ties in x not counted as x was sorted by (x, y)).
double merge_swaps(Pairs& v, Pairs& tmp, std::size_t lo, std::size_t hi) {
  if (hi - lo < 2) return 0;
  const std::size_t mid = lo + (hi - lo) / 2;
  double swaps = merge_swaps(v, tmp, lo, mid) + merge_swaps(v, tmp, mid, hi);
  std::size_t i = lo, j = mid, k = lo;
  while (i < mid && j < hi) {
    if (v[j].second < v[i].second) {
      swaps += static_cast<double>(mid - i);
      tmp[k++] = v[j++];
    } else {
      tmp[k++] = v[i++];
    }
  }
  while (i < mid) tmp[k++] = v[i++];
  while (j < hi) tmp[k++] = v[j++];
  std::copy(tmp.begin() + static_cast<std::ptrdiff_t>(lo), tmp.begin() + static_cast<std::ptrdiff_t>(hi),
            v.begin() + static_cast<std::ptrdiff_t>(lo));
  return swaps;
}

std::optional<double> tau_b_of(Pairs v) {
  const std::size_t n = v.size();
  if (n < 2) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double n0 = static_cast<double>(n) * static_cast<double>(n - 1) / 2;
  const double n1 = tied_pairs(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first == b.first; });
  const double n3 = tied_pairs(v.begin(), v.end(), [](const auto& a, const auto& b) { return a == b; });
  Pairs tmp(n);
  const double swaps = merge_swaps(v, tmp, 0, n);  // v is now sorted by y
  const double n2 = tied_pairs(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second == b.second; });
  const double den = (n0 - n1) * (n0 - n2);
  if (!(den > 0)) return std::nullopt;
  // C − D = n₀ − n₁ − n₂ + n₃ − 2·swaps.
  return (n0 - n1 - n2 + n3 - 2 * swaps) / std::sqrt(den);
}

Pairs zip(const std::vector<double>& x, const std::vector<double>& y) {
  FF_ASSERT(x.size() == y.size(), "the two samples have the same size");
  Pairs v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) v[i] = {x[i], y[i]};
  return v;
}

}  // namespace

std::uint64_t SplitMix64::next() {
  state_ += kGoldenGamma;
  return mix64(state_);
}

std::optional<double> kendall_tau_b(const std::vector<double>& x, const std::vector<double>& y) {
  return tau_b_of(zip(x, y));
}

std::optional<double> kendall_tau_b_pairs(const std::vector<double>& x, const std::vector<double>& y) {
  FF_ASSERT(x.size() == y.size(), "the two samples have the same size");
  double c = 0, d = 0, tx = 0, ty = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (dx == 0) ++tx;
      if (dy == 0) ++ty;
      if (dx != 0 && dy != 0) ((dx > 0) == (dy > 0) ? c : d) += 1;
    }
  }
  const double n0 = static_cast<double>(x.size()) * (static_cast<double>(x.size()) - 1) / 2;
  const double den = (n0 - tx) * (n0 - ty);
  if (x.size() < 2 || !(den > 0)) return std::nullopt;
  return (c - d) / std::sqrt(den);
}

std::optional<double> pearson(const std::vector<double>& x, const std::vector<double>& y) {
  FF_ASSERT(x.size() == y.size(), "the two samples have the same size");
  const std::size_t n = x.size();
  if (n < 2) return std::nullopt;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0 && syy > 0)) return std::nullopt;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

std::optional<double> quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nullopt;
  FF_ASSERT(p >= 0 && p <= 1, "a quantile's p lies in [0, 1]");
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * p;
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

namespace {

// The percentile bootstrap shared by both intervals: `resamples` draws of n indices with
// replacement (SplitMix64 from `seed`, one index per pair in order), `stat` of each draw
// (nullopt: left out), and the (1 ± level)/2 quantiles of what is left.
template <class Stat>
std::optional<Interval> percentile_bootstrap(std::uint64_t n, std::uint64_t seed, int resamples, double level,
                                             Stat stat) {
  FF_ASSERT(resamples > 0 && level > 0 && level < 1, "a bootstrap of ≥ 1 resample at a level in (0, 1)");
  SplitMix64 rng(seed);
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(resamples));
  std::vector<std::size_t> draw(n);
  for (int r = 0; r < resamples; ++r) {
    for (std::uint64_t i = 0; i < n; ++i) draw[i] = static_cast<std::size_t>(rng.below(n));
    if (const std::optional<double> v = stat(draw)) values.push_back(*v);
  }
  if (values.empty()) return std::nullopt;
  const double q = (1 - level) / 2;
  return Interval{*quantile(values, q), *quantile(values, 1 - q)};
}

Pairs pick(const Pairs& data, const std::vector<std::size_t>& draw) {
  Pairs v(draw.size());
  for (std::size_t i = 0; i < draw.size(); ++i) v[i] = data[draw[i]];
  return v;
}

}  // namespace

std::optional<Interval> kendall_bootstrap_interval(const std::vector<double>& x, const std::vector<double>& y,
                                                   std::uint64_t seed, int resamples, double level) {
  const Pairs data = zip(x, y);
  if (!tau_b_of(data)) return std::nullopt;
  return percentile_bootstrap(data.size(), seed, resamples, level,
                              [&](const std::vector<std::size_t>& d) { return tau_b_of(pick(data, d)); });
}

std::optional<Interval> kendall_difference_interval(const std::vector<double>& a, const std::vector<double>& b,
                                                    const std::vector<double>& y, std::uint64_t seed, int resamples,
                                                    double level) {
  FF_ASSERT(a.size() == b.size(), "the two measures have the same size");
  const Pairs da = zip(a, y), db = zip(b, y);
  if (!tau_b_of(da) || !tau_b_of(db)) return std::nullopt;
  return percentile_bootstrap(da.size(), seed, resamples, level,
                              [&](const std::vector<std::size_t>& d) -> std::optional<double> {
                                const auto ta = tau_b_of(pick(da, d)), tb = tau_b_of(pick(db, d));
                                if (!ta || !tb) return std::nullopt;
                                return *ta - *tb;
                              });
}

}  // namespace fingerforge::sim
