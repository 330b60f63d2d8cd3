// The dense two-phase simplex of dense_simplex.hpp.
#include "dense_simplex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fingerforge/core/error.hpp"

namespace fingerforge::grasp::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDegenerateRun = 50;  // consecutive degenerate pivots before Bland's rule takes over
constexpr int kMaxRefreshes = 4;    // re-solves from the original data per phase
}  // namespace

void DenseSimplex::pivot(int row, int col) {
  const double p = at(row, col);
  double* pr = &tableau_[static_cast<std::size_t>(row * width_)];
  const double inv = 1.0 / p;
  for (int j = 0; j < width_; ++j) pr[j] *= inv;
  pr[col] = 1.0;
  for (int k = 0; k <= rows_; ++k) {
    if (k == row) continue;
    double* rk = &tableau_[static_cast<std::size_t>(k * width_)];
    const double f = rk[col];
    if (f == 0.0) continue;
    for (int j = 0; j < width_; ++j) rk[j] -= f * pr[j];
    rk[col] = 0.0;
  }
  basis_[static_cast<std::size_t>(row)] = col;
}

double DenseSimplex::price_tolerance() const {
  // The artificials' reduced costs are −y (phase 2) or 1 − y (phase 1): the duals' size.
  double y = 1.0;
  for (int r = 0; r < rows_; ++r) y = std::max(y, std::abs(at(rows_, cols_ + r)));
  return kCost * y;
}

LpStatus DenseSimplex::iterate(int allowed) {
  const int rhs = width_ - 1;
  const int max_iterations = 50 * (rows_ + cols_) + 100;
  const double harris = kFeasible * scale_;
  int degenerate = 0;
  std::fill(rejected_.begin(), rejected_.end(), char{0});
  for (;;) {
    if (iterations_ >= max_iterations) return LpStatus::numerical_trouble;
    const bool bland = degenerate >= kDegenerateRun;
    // Entering column: Dantzig (most negative reduced cost) or Bland (the first negative one).
    const double cost_tolerance = price_tolerance();
    int enter = -1;
    double best = -cost_tolerance;
    for (int j = 0; j < allowed; ++j) {
      if (rejected_[static_cast<std::size_t>(j)]) continue;
      const double d = at(rows_, j);
      if (!(d < best)) continue;
      enter = j;
      if (bland) break;
      best = d;
    }
    if (enter < 0) return LpStatus::optimal;
    // Ratio test. Dantzig: Harris's two passes (the bound t_max lets each row go infeasible by
    // kFeasible·scale; among the rows within it, the largest pivot leaves), for stability.
    // Bland: the textbook minimum ratio, ties to the lowest basic index.
    double t_min = kInf;
    double t_max = kInf;
    for (int r = 0; r < rows_; ++r) {
      if (redundant_[static_cast<std::size_t>(r)]) continue;
      const double a = at(r, enter);
      if (!(a > kPivot)) continue;
      const double v = std::max(0.0, at(r, rhs));
      t_min = std::min(t_min, v / a);
      t_max = std::min(t_max, (v + harris) / a);
    }
    if (!std::isfinite(t_min)) {
      // No pivot: a direction of unbounded descent, unless the reduced cost is at noise level.
      if (at(rows_, enter) < -1e3 * cost_tolerance) return LpStatus::unbounded;
      rejected_[static_cast<std::size_t>(enter)] = 1;
      continue;
    }
    const double tie = bland ? t_min + kTie * (1.0 + t_min) : t_max;
    int leave = -1;
    for (int r = 0; r < rows_; ++r) {
      if (redundant_[static_cast<std::size_t>(r)]) continue;
      const double a = at(r, enter);
      if (!(a > kPivot) || std::max(0.0, at(r, rhs)) / a > tie) continue;
      if (leave < 0 || (bland ? basis_[static_cast<std::size_t>(r)] < basis_[static_cast<std::size_t>(leave)]
                              : a > at(leave, enter))) {
        leave = r;
      }
    }
    FF_ASSERT(leave >= 0, "the ratio test found a minimum, so some row attains it");
    const double step = std::max(0.0, at(leave, rhs)) / at(leave, enter);
    degenerate = step <= kTie ? degenerate + 1 : 0;
    pivot(leave, enter);
    ++iterations_;
    std::fill(rejected_.begin(), rejected_.end(), char{0});
  }
}

bool DenseSimplex::refresh(bool phase_one, std::span<const double> c) {
  // The wanted basis, then the tableau afresh from the (sign-normalised) original rows with
  // its original columns pivoted in (partial pivoting over the rows not yet taken).
  const int rhs = width_ - 1;
  wanted_.assign(basis_.begin(), basis_.end());
  std::fill(tableau_.begin(), tableau_.end(), 0.0);
  for (int r = 0; r < rows_; ++r) {
    for (int j = 0; j < cols_; ++j) at(r, j) = a0_[static_cast<std::size_t>(r * cols_ + j)];
    at(r, cols_ + r) = 1.0;
    at(r, rhs) = b0_[static_cast<std::size_t>(r)];
    basis_[static_cast<std::size_t>(r)] = cols_ + r;
    taken_[static_cast<std::size_t>(r)] = 0;
  }
  for (int j = 0; j < width_ - 1; ++j) {
    at(rows_, j) = phase_one ? (j < cols_ ? 0.0 : 1.0) : (j < cols_ ? c[static_cast<std::size_t>(j)] : 0.0);
  }
  at(rows_, rhs) = 0.0;
  if (phase_one) {
    for (int r = 0; r < rows_; ++r) {
      for (int j = 0; j < width_; ++j) at(rows_, j) -= at(r, j);
    }
  }
  // A wanted artificial keeps its own row (B is nonsingular iff the original columns are on the
  // other rows), so those rows are taken from the start.
  for (const int col : wanted_) {
    if (col >= cols_) taken_[static_cast<std::size_t>(col - cols_)] = 1;
  }
  for (const int col : wanted_) {
    if (col >= cols_) continue;
    int row = -1;
    double best = 1e-15;  // only an exactly singular basis fails here; the final residual check judges the rest
    for (int r = 0; r < rows_; ++r) {
      if (taken_[static_cast<std::size_t>(r)] || !(std::abs(at(r, col)) > best)) continue;
      best = std::abs(at(r, col));
      row = r;
    }
    if (row < 0) return false;  // the basis went singular
    pivot(row, col);
    taken_[static_cast<std::size_t>(row)] = 1;
  }
  std::fill(redundant_.begin(), redundant_.end(), char{0});
  return true;
}

void DenseSimplex::drive_out_artificials() {
  const int rhs = width_ - 1;
  for (int r = 0; r < rows_; ++r) {
    if (basis_[static_cast<std::size_t>(r)] < cols_) continue;
    int col = -1;
    double best = kPivot;
    for (int j = 0; j < cols_; ++j) {
      if (std::abs(at(r, j)) > best) {
        best = std::abs(at(r, j));
        col = j;
      }
    }
    at(r, rhs) = 0.0;
    if (col >= 0) {
      pivot(r, col);
    } else {
      // A combination of the other rows: dropped (its artificial stays basic at 0).
      redundant_[static_cast<std::size_t>(r)] = 1;
      const int art = basis_[static_cast<std::size_t>(r)];
      for (int j = 0; j < width_; ++j) at(r, j) = 0.0;
      at(r, art) = 1.0;
    }
  }
}

LpStatus DenseSimplex::solve(int rows, int cols, std::span<const double> A, std::span<const double> b,
                             std::span<const double> c) {
  FF_ASSERT(rows >= 1 && cols >= 1, "an LP needs rows and columns");
  FF_ASSERT(A.size() == static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) &&
                b.size() == static_cast<std::size_t>(rows) && c.size() == static_cast<std::size_t>(cols),
            "A, b and c must match rows × cols");
  rows_ = rows;
  cols_ = cols;
  width_ = cols + rows + 1;
  const int rhs = width_ - 1;
  const auto urows = static_cast<std::size_t>(rows);
  iterations_ = 0;
  objective_ = 0.0;
  tableau_.resize(static_cast<std::size_t>((rows + 1) * width_));
  basis_.resize(urows);
  taken_.resize(urows);
  redundant_.resize(urows);
  rejected_.resize(static_cast<std::size_t>(cols));
  x_.resize(static_cast<std::size_t>(cols));
  std::fill(x_.begin(), x_.end(), 0.0);
  a0_.resize(A.size());
  b0_.resize(urows);

  // Rows with b ≥ 0 (negated where b < 0).
  double b_norm = 0.0;
  for (int r = 0; r < rows; ++r) {
    const double br = b[static_cast<std::size_t>(r)];
    b_norm = std::max(b_norm, std::abs(br));
    const double sign = br < 0.0 ? -1.0 : 1.0;
    for (int j = 0; j < cols; ++j) {
      a0_[static_cast<std::size_t>(r * cols + j)] = sign * A[static_cast<std::size_t>(r * cols + j)];
    }
    b0_[static_cast<std::size_t>(r)] = sign * br;
  }
  if (!std::isfinite(b_norm)) return LpStatus::numerical_trouble;
  scale_ = std::max(1.0, b_norm);

  // Phase 1: an artificial per row, minimise their sum; a few times afresh from the original
  // data at the phase's end, until its optimality survives the re-solve.
  basis_.assign(urows, 0);
  for (int r = 0; r < rows; ++r) basis_[static_cast<std::size_t>(r)] = cols + r;
  (void)refresh(true, c);
  LpStatus status = LpStatus::numerical_trouble;
  for (int k = 0; k < kMaxRefreshes; ++k) {
    status = iterate(cols);
    if (status != LpStatus::optimal) return LpStatus::numerical_trouble;  // phase 1 is bounded below by 0
    if (!refresh(true, c)) return LpStatus::numerical_trouble;
    bool priced = true;
    const double tolerance = price_tolerance();
    for (int j = 0; j < cols && priced; ++j) priced = !(at(rows, j) < -tolerance);
    if (priced) break;
    status = LpStatus::numerical_trouble;
  }
  if (status != LpStatus::optimal) return status;
  double infeasibility = 0.0;
  for (int r = 0; r < rows; ++r) {
    if (basis_[static_cast<std::size_t>(r)] >= cols) infeasibility += std::abs(at(r, rhs));
  }
  if (infeasibility > kFeasible * scale_) return LpStatus::infeasible;
  drive_out_artificials();

  // Phase 2: minimise cᵀx over the original columns (artificials never enter again), with the
  // same re-solve at the end: the point must be feasible and priced out on fresh data.
  if (!refresh(false, c)) return LpStatus::numerical_trouble;
  drive_out_artificials();
  for (int k = 0;; ++k) {
    status = iterate(cols);
    if (status != LpStatus::optimal) return status;
    // A basis that is singular on the fresh data (seen once in 10,000 random grasps, at an
    // F_req of 7e6 N on the edge of feasibility): keep the tableau's point; the residual check
    // below decides whether it stands.
    backup_.assign(tableau_.begin(), tableau_.end());
    backup_basis_.assign(basis_.begin(), basis_.end());
    if (!refresh(false, c)) {
      tableau_.assign(backup_.begin(), backup_.end());
      basis_.assign(backup_basis_.begin(), backup_basis_.end());
      break;
    }
    drive_out_artificials();
    bool priced = true;
    const double tolerance = price_tolerance();
    for (int j = 0; j < cols && priced; ++j) priced = !(at(rows, j) < -tolerance);
    if (priced) break;
    if (k + 1 >= kMaxRefreshes) return LpStatus::numerical_trouble;
  }

  for (int r = 0; r < rows; ++r) {
    const int bc = basis_[static_cast<std::size_t>(r)];
    if (bc < cols) {
      // Harris's test lets a basic value go below 0 by kFeasible·scale; clamped, the residual
      // check below decides whether the point stands.
      x_[static_cast<std::size_t>(bc)] = std::max(0.0, at(r, rhs));
    }
  }
  // The point must solve the original system, to the size of its terms.
  for (int r = 0; r < rows; ++r) {
    double s = -b[static_cast<std::size_t>(r)];
    double size = std::abs(b[static_cast<std::size_t>(r)]);
    for (int j = 0; j < cols; ++j) {
      const double term = A[static_cast<std::size_t>(r * cols + j)] * x_[static_cast<std::size_t>(j)];
      s += term;
      size = std::max(size, std::abs(term));
    }
    if (!(std::abs(s) <= kResidual * std::max(1.0, size))) return LpStatus::numerical_trouble;
  }
  for (int j = 0; j < cols; ++j) objective_ += c[static_cast<std::size_t>(j)] * x_[static_cast<std::size_t>(j)];
  return LpStatus::optimal;
}

}  // namespace fingerforge::grasp::detail
