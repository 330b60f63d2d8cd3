// The reference HoldSolver: the hold LP of hold_lp.hpp (the same rows as the in-house solver)
// through COIN-OR Clp. As for force closure (lp_clp.cpp), a single Clp run is not trusted: an
// "optimal" answer is accepted only with a certificate checked here in double precision —
// Clp's point is feasible (x ≥ −1e-9, ‖Ax − b‖∞ ≤ 1e-9·max(1, ‖b‖∞)) and Clp's row duals y
// prove it optimal (reduced costs c − Aᵀy ≥ −1e-9, duality gap |cᵀx − bᵀy| ≤ 1e-9·max(1, cᵀx)).
// Otherwise the next configuration runs. "Infeasible" is accepted when every configuration
// says so.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include <ClpSimplex.hpp>
#include <CoinFinite.hpp>

#include "fingerforge/grasp/hold.hpp"
#include "clp_run.hpp"
#include "hold_lp.hpp"

namespace fingerforge::grasp::detail {

namespace {

constexpr double kClpTolerance = 1e-10;
constexpr double kCertificate = 1e-9;

using Algorithm = ClpAlgorithm;
using Config = ClpConfig;
constexpr std::array<Config, 4> kConfigs = {{
    {Algorithm::dual, 3},
    {Algorithm::primal, 3},
    {Algorithm::dual, 0},
    {Algorithm::automatic, 0},
}};

class ClpHoldSolver final : public HoldSolver {
 public:
  ClpHoldSolver() : model_(std::make_unique<ClpSimplex>()) {}

  [[nodiscard]] LpStatus solve(const HoldRequest& request, HoldResult& result) override {
    if (!begin_hold_solve(request, lp_, result)) return result.status;
    std::size_t infeasible_votes = 0;
    for (const Config& config : kConfigs) {
      const int status = run(config);
      result.iterations += model_->numberIterations();
      if (status == 1) ++infeasible_votes;
      if (status == 0 && certified()) {
        x_.assign(model_->primalColumnSolution(), model_->primalColumnSolution() + lp_.cols);
        for (double& v : x_) v = std::max(0.0, v);
        lp_.extract(x_, request.contacts.size(), result);
        result.status = LpStatus::optimal;
        return result.status;
      }
    }
    result.status = infeasible_votes == kConfigs.size() ? LpStatus::infeasible : LpStatus::numerical_trouble;
    return result.status;
  }
  [[nodiscard]] LpBackend backend() const override { return LpBackend::clp; }

 private:
  int run(const Config& config) {
    const auto cols = static_cast<std::size_t>(lp_.cols);
    const auto rows = static_cast<std::size_t>(lp_.rows);
    start_.clear();
    index_.clear();
    value_.clear();
    for (std::size_t c = 0; c < cols; ++c) {
      start_.push_back(static_cast<CoinBigIndex>(index_.size()));
      for (std::size_t r = 0; r < rows; ++r) {
        const double a = lp_.A[r * cols + c];
        if (a == 0.0) continue;
        index_.push_back(static_cast<int>(r));
        value_.push_back(a);
      }
    }
    start_.push_back(static_cast<CoinBigIndex>(index_.size()));
    col_lo_.assign(cols, 0.0);
    col_up_.assign(cols, COIN_DBL_MAX);
    ClpSimplex& m = *model_;
    m.loadProblem(lp_.cols, lp_.rows, start_.data(), index_.data(), value_.data(), col_lo_.data(), col_up_.data(),
                  lp_.c.data(), lp_.b.data(), lp_.b.data());
    m.setOptimizationDirection(1.0);
    return run_clp(m, config, kClpTolerance);
  }

  [[nodiscard]] bool certified() const {
    const auto cols = static_cast<std::size_t>(lp_.cols);
    const auto rows = static_cast<std::size_t>(lp_.rows);
    const double* x = model_->primalColumnSolution();
    const double* y = model_->dualRowSolution();
    double b_norm = 0.0;
    for (double v : lp_.b) b_norm = std::max(b_norm, std::abs(v));
    const double scale = std::max(1.0, b_norm);
    double objective = 0.0;
    for (std::size_t c = 0; c < cols; ++c) {
      if (!std::isfinite(x[c]) || x[c] < -kCertificate) return false;
      objective += lp_.c[c] * x[c];
    }
    for (std::size_t r = 0; r < rows; ++r) {
      double s = -lp_.b[r];
      for (std::size_t c = 0; c < cols; ++c) s += lp_.A[r * cols + c] * x[c];
      if (!(std::abs(s) <= kCertificate * scale)) return false;
    }
    for (double sign : {1.0, -1.0}) {  // whichever sign convention Clp reports in
      double dual_objective = 0.0;
      for (std::size_t r = 0; r < rows; ++r) dual_objective += sign * y[r] * lp_.b[r];
      bool ok = std::isfinite(dual_objective) &&
                std::abs(objective - dual_objective) <= kCertificate * std::max(1.0, std::abs(objective));
      for (std::size_t c = 0; ok && c < cols; ++c) {
        double reduced = lp_.c[c];
        for (std::size_t r = 0; r < rows; ++r) reduced -= sign * y[r] * lp_.A[r * cols + c];
        ok = reduced >= -kCertificate;
      }
      if (ok) return true;
    }
    return false;
  }

  std::unique_ptr<ClpSimplex> model_;
  HoldLp lp_;
  std::vector<CoinBigIndex> start_;
  std::vector<int> index_;
  std::vector<double> value_;
  std::vector<double> col_lo_;
  std::vector<double> col_up_;
  std::vector<double> x_;
};

}  // namespace

std::unique_ptr<HoldSolver> make_clp_hold_solver() { return std::make_unique<ClpHoldSolver>(); }

}  // namespace fingerforge::grasp::detail
