#pragma once
// A small dense LP solver in standard form (private to the grasp module):
//   minimise cᵀx subject to A x = b, x ≥ 0,  A dense (rows × cols, row-major).
// Two-phase tableau simplex: phase 1 minimises the sum of one artificial per row (rows with
// b_r < 0 are negated first), artificials left basic at zero are pivoted out or their row is
// dropped as redundant, phase 2 minimises cᵀx over the original columns only.
// Pricing: Dantzig's rule (most negative reduced cost) with Harris's two-pass ratio test (rows
// may go infeasible by kFeasible·max(1, ‖b‖∞); among the rows within that bound the largest
// pivot leaves), so that small pivots are avoided. After 50 consecutive degenerate pivots,
// Bland's rule (lowest-index entering column; the exact minimum ratio, ties to the lowest basic
// index) takes over for the rest of the pass: Bland from some pivot on cannot cycle, so every
// pass terminates.
// Accuracy: a tableau accumulates rounding, so at the end of each phase it is rebuilt from the
// original rows for the final basis (Gauss–Jordan with partial pivoting) and priced again; if a
// reduced cost is negative on the fresh data, the phase goes on (at most 4 rebuilds).
// Tolerances (the caller scales the rows to O(1), as hold.cpp does):
//   a pivot element must exceed kPivot = 1e-10;
//   a reduced cost below −kCost·max(1, ‖y‖∞) prices a column in, kCost = 1e-11 and y the duals
//   (a column with no pivot and a reduced cost above 1e3 times that is noise and skipped;
//   below, the LP is unbounded);
//   ratios within kTie = 1e-12 (relative) tie, and a step ≤ kTie is degenerate;
//   phase 1 is feasible when Σ artificials ≤ kFeasible·max(1, ‖b‖∞), kFeasible = 1e-9;
//   the final point must satisfy each row to kResidual = 1e-7 of its largest term (else
//   numerical_trouble; 1e-9 failed once in 10,000 random grasps, on a basis of condition ~1e7).
// The scratch (the tableau, the basis, a copy of the rows) lives in the object and only grows:
// after the first solve of a given size, solve() does not allocate. Not thread-safe; one per
// thread.
#include <span>
#include <vector>

#include "fingerforge/grasp/lp.hpp"

namespace fingerforge::grasp::detail {

class DenseSimplex {
 public:
  static constexpr double kPivot = 1e-10;
  static constexpr double kCost = 1e-11;
  static constexpr double kTie = 1e-12;
  static constexpr double kFeasible = 1e-9;
  static constexpr double kResidual = 1e-7;

  // A: rows·cols entries, row-major; b: rows; c: cols. Returns optimal, infeasible, unbounded,
  // or numerical_trouble (iteration limit, or a final residual above tolerance).
  [[nodiscard]] LpStatus solve(int rows, int cols, std::span<const double> A, std::span<const double> b,
                               std::span<const double> c);

  // After an optimal solve: the optimal point (cols entries) and its objective cᵀx.
  [[nodiscard]] std::span<const double> x() const { return {x_.data(), static_cast<std::size_t>(cols_)}; }
  [[nodiscard]] double objective() const { return objective_; }
  [[nodiscard]] int iterations() const { return iterations_; }  // pivots, both phases

 private:
  // Runs simplex pivots on the tableau until optimal; `allowed` is the number of leading columns
  // that may enter (the original ones in phase 2, all in phase 1).
  LpStatus iterate(int allowed);
  void pivot(int row, int col);
  // Rebuilds the tableau for the current basis from a0_, b0_ (phase 1: the artificials' costs,
  // phase 2: c). False when the basis is singular on the fresh data.
  bool refresh(bool phase_one, std::span<const double> c);
  void drive_out_artificials();
  // kCost·max(1, ‖y‖∞), y the current duals: reduced costs carry rounding of y's size.
  [[nodiscard]] double price_tolerance() const;
  [[nodiscard]] double& at(int r, int c) { return tableau_[static_cast<std::size_t>(r * width_ + c)]; }
  [[nodiscard]] double at(int r, int c) const { return tableau_[static_cast<std::size_t>(r * width_ + c)]; }

  int rows_ = 0;
  int cols_ = 0;
  int width_ = 0;  // cols + rows (artificials) + 1 (right-hand side)
  std::vector<double> tableau_;  // (rows + 1) × width; the last row holds the reduced costs
  std::vector<int> basis_;       // the basic column of each row
  std::vector<char> redundant_;  // rows dropped after phase 1
  std::vector<char> rejected_;   // columns without a pivot at noise-level reduced cost
  std::vector<char> taken_;      // refresh: rows already pivoted
  std::vector<int> wanted_;      // refresh: the basis to rebuild
  std::vector<double> backup_;   // the tableau before the last rebuild, and its basis
  std::vector<int> backup_basis_;
  std::vector<double> a0_;       // the rows, negated where b < 0
  std::vector<double> b0_;
  double scale_ = 1.0;           // max(1, ‖b‖∞)
  std::vector<double> x_;
  double objective_ = 0.0;
  int iterations_ = 0;
};

}  // namespace fingerforge::grasp::detail
