// The reference solver: COIN-OR Clp on the full LP of SPEC §6 — variables (λ ∈ R⁹, d), rows
// Gλ = 0 (6), the 12 friction rows, the normal-sum row. Nothing is reduced to the null space
// and the SVD is not used (only its rank, for the verdict), so it checks the in-house solver
// independently. See lp_backends.hpp for the two forms, and docs/quality.md for why:
//
// Clp is fragile on this small LP. Its automatic scaling takes the rounding noise in G
// (entries ~1e-17) at face value; with scaling off it can still "flag" a column and stop at a
// feasible but non-optimal point (d ≈ 1e-12 where d* ≈ 0.32 on Table 1 object 1 turned by
// 1e-9 rad); and on the literal form it stalls at the degenerate origin near the critical µ.
// So the normalized reference does not trust a single run: each Clp answer must come with a
// certificate checked here in double precision — the point (λ, d) violates no constraint by
// more than kCertificate, and the Lagrangian bound from Clp's row duals (a valid upper bound
// on d* for any duals, because the feasible set lies in a known box) is within kCertificate of
// d. Failing that, the next Clp configuration is tried.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include <ClpSimplex.hpp>
#include <CoinFinite.hpp>
#include <Eigen/Core>

#include "clp_run.hpp"
#include "lp_backends.hpp"

namespace fingerforge::grasp::detail {

namespace {

constexpr int kRowsG = 6;
// Clp's defaults (1e-7) let it stop on vertices that are optimal or feasible only to 1e-7; the
// cross-check compares d* to 1e-9, so the reference runs tighter.
constexpr double kClpTolerance = 1e-11;
constexpr double kCertificate = 1e-10;

using Algorithm = ClpAlgorithm;
using Config = ClpConfig;
// Tried in this order until one run is certified (normalized form).
constexpr std::array<Config, 4> kConfigs = {{
    {Algorithm::automatic, 3},
    {Algorithm::dual, 0},
    {Algorithm::primal, 0},
    {Algorithm::automatic, 0},
}};

// The LP of NC contacts (3, or 4 for issue 17's 2 + 2 finger): variables λ_0 … λ_{3NC−1} and d.
template <int NC>
class ClpLp {
 public:
  static constexpr int kForces = 3 * NC;
  static constexpr int kCols = kForces + 1;  // λ, d
  static constexpr int kD = kForces;         // d's column
  static constexpr int kRowsFriction = 4 * NC;
  static constexpr int kRows = kRowsG + kRowsFriction + 1;
  static constexpr int kSumRow = kRows - 1;
  static constexpr double kNc = NC;  // Σλ_n ≤ n_c
  using RowMatrix = Eigen::Matrix<double, kRows, kCols, Eigen::RowMajor>;
  using ColVector = Eigen::Matrix<double, kCols, 1>;
  using RowVector = Eigen::Matrix<double, kRows, 1>;

  explicit ClpLp(ClpForm form) : form_(form), model_(std::make_unique<ClpSimplex>()) {}

  [[nodiscard]] LpStatus solve(const ForceClosureLpOf<NC>& lp, LpResultOf<NC>& result) {
    result = LpResultOf<NC>{};
    build(lp);
    if (form_ == ClpForm::literal) {
      const int status = run({Algorithm::primal, 0});
      result.iterations = model_->numberIterations();
      result.status = map_status(status);
      if (status == 0) take_solution(result);
    } else {
      result.status = LpStatus::numerical_trouble;
      std::size_t zero_votes = 0;
      for (const Config& config : kConfigs) {
        const int status = run(config);
        result.iterations += model_->numberIterations();
        // A vote for d* = 0: infeasible, or "optimal" at d ≈ 0 (scaled runs can end at d ≈ −1e-10).
        if (status == 1 || (status == 0 && model_->primalColumnSolution()[kD] <= kCertificate)) ++zero_votes;
        if (status == 0 && certified()) {
          take_solution(result);
          result.status = LpStatus::optimal;
          break;
        }
      }
      // Σλ_n = 3 with d ≥ 0 infeasible (or only just feasible at d ≈ 0) by every configuration:
      // d* = 0, at λ = 0. Clp also claims infeasibility wrongly now and then (on instances with
      // d* ≈ 0.3), so one claim is not enough.
      if (result.status != LpStatus::optimal && zero_votes == kConfigs.size()) result.status = LpStatus::optimal;
    }
    if (result.status == LpStatus::optimal && !std::isfinite(result.d)) result.status = LpStatus::numerical_trouble;
    result.force_closure =
        result.status == LpStatus::optimal && lp.svd.rank == 6 && result.d > kForceClosureTolerance;
    return result.status;
  }

 private:
  // Fills the dense copy A_, the bounds and the box that contains the feasible set.
  void build(const ForceClosureLpOf<NC>& lp) {
    const bool normalized = form_ == ClpForm::normalized;
    a_ = pyramid_slope(lp.mu);
    A_.setZero();
    A_.template topLeftCorner<kRowsG, kForces>() = lp.G;
    for (int i = 0; i < NC; ++i) {
      const int f = kRowsG + 4 * i;  // the contact's four friction rows: ±λ_t + d ≤ aλ_n, ±λ_o + d ≤ aλ_n
      for (int q = 0; q < 4; ++q) {
        A_(f + q, 3 * i) = -a_;
        A_(f + q, 3 * i + 1 + q / 2) = (q % 2 == 0) ? 1.0 : -1.0;
        A_(f + q, kD) = 1.0;
      }
      A_(kSumRow, 3 * i) = 1.0;
    }
    col_lo_.fill(-COIN_DBL_MAX);
    col_up_.fill(COIN_DBL_MAX);
    if (normalized) {
      col_lo_[kD] = 0.0;                                          // d ≥ 0
      for (int i = 0; i < NC; ++i) col_lo_[static_cast<std::size_t>(3 * i)] = 0.0;  // λ_n ≥ 0 (implied by d ≥ 0)
    }
    for (int r = 0; r < kRows; ++r) {
      const auto ur = static_cast<std::size_t>(r);
      row_lo_[ur] = r < kRowsG ? 0.0 : -COIN_DBL_MAX;
      row_up_[ur] = 0.0;
    }
    row_lo_[kSumRow] = normalized ? kNc : -COIN_DBL_MAX;
    row_up_[kSumRow] = kNc;
    obj_.fill(0.0);
    obj_[kD] = 1.0;
  }

  // Loads the problem afresh (no warm start: each configuration is an independent run).
  int run(const Config& config) {
    std::array<CoinBigIndex, kCols + 1> start{};
    std::array<int, kRows * kCols> index{};
    std::array<double, kRows * kCols> value{};
    int nz = 0;
    for (int c = 0; c < kCols; ++c) {
      start[static_cast<std::size_t>(c)] = nz;
      for (int r = 0; r < kRows; ++r) {
        if (A_(r, c) == 0.0) continue;
        index[static_cast<std::size_t>(nz)] = r;
        value[static_cast<std::size_t>(nz)] = A_(r, c);
        ++nz;
      }
    }
    start[kCols] = nz;
    ClpSimplex& m = *model_;
    m.loadProblem(kCols, kRows, start.data(), index.data(), value.data(), col_lo_.data(), col_up_.data(), obj_.data(),
                  row_lo_.data(), row_up_.data());
    m.setOptimizationDirection(-1.0);  // maximise d
    return run_clp(m, config, kClpTolerance);
  }

  // (λ, d) feasible to kCertificate, and the Lagrangian bound within kCertificate of d.
  [[nodiscard]] bool certified() const {
    const ClpSimplex& m = *model_;
    const ColVector x = Eigen::Map<const ColVector>(m.primalColumnSolution());
    if (!x.allFinite()) return false;
    const RowVector ax = A_ * x;
    double violation = 0.0;
    for (int r = 0; r < kRows; ++r) {
      const auto ur = static_cast<std::size_t>(r);
      violation = std::max(violation, ax(r) - row_up_[ur]);
      if (row_lo_[ur] > -COIN_DBL_MAX) violation = std::max(violation, row_lo_[ur] - ax(r));
    }
    for (int c = 0; c < kCols; ++c) {
      const auto uc = static_cast<std::size_t>(c);
      if (col_lo_[uc] > -COIN_DBL_MAX) violation = std::max(violation, col_lo_[uc] - x(c));
    }
    if (violation > kCertificate) return false;
    // Box of the feasible set: λ_n ∈ [0, n_c] (d ≥ 0, Σλ_n = n_c), |λ_t|, |λ_o| ≤ aλ_n − d ≤ n_c·a,
    // d ≤ a·min λ_n ≤ a. For row multipliers y with y ≥ 0 on the ≤ rows, any feasible x has
    // d = c·x ≤ c·x − yᵀ(Ax − b) ≤ yᵀb + Σ_c max over the box of (c − Aᵀy)_c·x_c.
    ColVector lo;
    ColVector hi;
    for (int i = 0; i < NC; ++i) {
      lo.template segment<3>(3 * i) << 0.0, -kNc * a_, -kNc * a_;
      hi.template segment<3>(3 * i) << kNc, kNc * a_, kNc * a_;
    }
    lo(kD) = 0.0;
    hi(kD) = a_;
    const RowVector duals = Eigen::Map<const RowVector>(m.dualRowSolution());
    double bound = COIN_DBL_MAX;
    for (double sign : {1.0, -1.0}) {  // whichever sign convention Clp reports in
      RowVector y = sign * duals;
      for (int r = kRowsG; r < kSumRow; ++r) y(r) = std::max(0.0, y(r));
      if (!y.allFinite()) continue;
      ColVector g = -(A_.transpose() * y);
      g(kD) += 1.0;
      double b = kNc * y(kSumRow);
      for (int c = 0; c < kCols; ++c) b += std::max(g(c) * lo(c), g(c) * hi(c));
      bound = std::min(bound, b);
    }
    return bound - x(kD) <= kCertificate;
  }

  void take_solution(LpResultOf<NC>& result) const {
    const double* x = model_->primalColumnSolution();
    for (int c = 0; c < kForces; ++c) result.lambda(c) = x[c];
    result.d = x[kD];
  }

  [[nodiscard]] static LpStatus map_status(int status) {
    switch (status) {
      case 0: return LpStatus::optimal;
      case 1: return LpStatus::infeasible;
      case 2: return LpStatus::unbounded;
      default: return LpStatus::numerical_trouble;
    }
  }

  ClpForm form_;
  std::unique_ptr<ClpSimplex> model_;
  double a_ = 0.0;
  RowMatrix A_;
  std::array<double, kCols> col_lo_{};
  std::array<double, kCols> col_up_{};
  std::array<double, kCols> obj_{};
  std::array<double, kRows> row_lo_{};
  std::array<double, kRows> row_up_{};
};

class ClpLpSolver final : public LpSolver {
 public:
  explicit ClpLpSolver(ClpForm form) : three_(form), four_(form) {}
  [[nodiscard]] LpStatus solve(const ForceClosureLp& lp, LpResult& result) override { return three_.solve(lp, result); }
  [[nodiscard]] LpStatus solve(const ForceClosureLp4& lp, LpResult4& result) override { return four_.solve(lp, result); }
  [[nodiscard]] LpBackend backend() const override { return LpBackend::clp; }

 private:
  ClpLp<3> three_;
  ClpLp<4> four_;
};

}  // namespace

}  // namespace fingerforge::grasp::detail

namespace fingerforge::grasp {

std::unique_ptr<LpSolver> make_clp_solver(ClpForm form) { return std::make_unique<detail::ClpLpSolver>(form); }

}  // namespace fingerforge::grasp
