// The in-house exact solver for the force-closure LP of SPEC §6 (docs/quality.md, "The LP").
//
// With N an orthonormal basis of null(G) (9×k, k = 9 − rank(G), 3 when rank 6), Gλ = 0 ⇔ λ = N·z
// and the LP is: maximise d over (z, d) subject to 12 homogeneous friction rows
// g_j(z) ≥ d (g_j(z) = a·λ_n,i ∓ λ_t,i or a·λ_n,i ∓ λ_o,i) and s·z ≤ 3, s = Σ_i N_n,i.
//
// Two facts make it small and well-posed (proofs in docs/quality.md):
// 1. d* = max(0, d_H), d_H = max{ d : g_j(z) ≥ d ∀j, s·z = 3 }: a point with d > 0 has all
//    λ_n,i > 0, so s·z = Σλ_n,i > 0 and scaling it onto s·z = 3 does not lower d. On the
//    hyperplane H the LP has k variables (k − 1 for z, one for d) and 12 inequalities; it is
//    bounded (3d ≤ a·Σλ_n,i = 3a) and its start point is not degenerate, unlike the origin
//    where all 12 rows are tight.
// 2. If ‖s‖·√(1 + 2a²) < 1, no z has d > 0 (‖z‖ = ‖λ‖ ≤ √(1+2a²)·Σλ_n,i when d > 0, so
//    Σλ_n,i = s·z < Σλ_n,i): d* = 0 exactly. This covers equal normals, where s = 0.
//
// H-LP: primal active-set simplex on the inequality form (max c·y, C y ≤ e, c = e_last), rows
// scaled to unit length. It starts at u = 0, d = min_j e_j (one tight row), completes the
// active set by steps along the projected objective (each adds one row), then pivots between
// vertices with Bland's rule (lowest row index leaves and enters), which cannot cycle on the
// degenerate vertices this LP has (e.g. all 12 rows tight when Q_fc = 1). Each vertex is
// solved afresh from its basis (no accumulated updates). Fixed-size Eigen for k = 3; a
// bounded-capacity dynamic size otherwise: no heap allocation.
//
// Four contacts (issue 17 §1) are the same LP read with n_c = 4: N is 12×k (k = 6 at rank 6),
// 16 friction rows, s·z ≤ 4; both facts hold as written with 3 replaced by n_c (fact 2 does not
// depend on n_c at all).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "fingerforge/core/error.hpp"
#include "lp_backends.hpp"

namespace fingerforge::grasp::detail {

namespace {

constexpr int kMaxIterations = 200;
constexpr double kIndependence = 1e-14;  // residual of a unit row against the active span
constexpr double kDirection = 1e-12;     // C_j·p (unit p) above which row j can block a step
constexpr double kTie = 1e-13;           // step lengths this close tie (Bland: lowest row wins)
constexpr double kMultiplier = 1e-13;    // a multiplier below −this means dropping the row helps
constexpr double kFeasibility = 1e-10;   // final primal check on the unit rows

// kRows friction rows (4 per contact), M variables (Eigen::Dynamic: up to kMaxVars).
template <int kRows, int kMaxVars, int M>
struct HyperplaneLp {
  static constexpr int kCap = M == Eigen::Dynamic ? kMaxVars : M;
  using Vec = Eigen::Matrix<double, M, 1, Eigen::ColMajor, kCap, 1>;
  using Mat = Eigen::Matrix<double, M, M, Eigen::ColMajor, kCap, kCap>;
  using Rows = Eigen::Matrix<double, kRows, M, Eigen::RowMajor, kRows, kCap>;
  using Rhs = Eigen::Matrix<double, kRows, 1>;

  Rows C;
  Rhs e;

  // Maximises the last coordinate of y subject to C y ≤ e, from the feasible start y (which
  // has row j0 tight).
  LpStatus maximise(Vec& y, int j0, int& iterations) const {
    const int m = static_cast<int>(C.cols());
    std::array<int, kCap> W{};  // active rows
    std::array<bool, kRows> active{};
    int w = 0;
    Mat Q(m, m);  // orthonormal basis of the active rows' span (while w < m)
    Vec c = Vec::Zero(m);
    c(m - 1) = 1.0;

    auto orthogonalise = [&](Vec& v) {
      for (int pass = 0; pass < 2; ++pass) {
        for (int k = 0; k < w; ++k) v -= Q.col(k).dot(v) * Q.col(k);
      }
    };
    auto activate = [&](int j) -> bool {
      Vec r = C.row(j).transpose();
      orthogonalise(r);
      const double nr = r.norm();
      if (!(nr > kIndependence)) return false;
      Q.col(w) = r / nr;
      W[static_cast<std::size_t>(w++)] = j;
      active[static_cast<std::size_t>(j)] = true;
      return true;
    };
    // Bland's ratio test along the unit direction p: the lowest-index row among those that
    // block first. Returns −1 when nothing blocks.
    auto ratio_test = [&](const Vec& p, double& step) -> int {
      std::array<double, kRows> t{};
      double t_min = std::numeric_limits<double>::infinity();
      for (int j = 0; j < kRows; ++j) {
        t[static_cast<std::size_t>(j)] = std::numeric_limits<double>::infinity();
        if (active[static_cast<std::size_t>(j)]) continue;
        const double alpha = C.row(j).dot(p);
        if (!(alpha > kDirection)) continue;
        const double slack = std::max(0.0, e(j) - C.row(j).dot(y));
        t[static_cast<std::size_t>(j)] = slack / alpha;
        t_min = std::min(t_min, t[static_cast<std::size_t>(j)]);
      }
      if (!std::isfinite(t_min)) return -1;
      for (int j = 0; j < kRows; ++j) {
        if (t[static_cast<std::size_t>(j)] <= t_min + kTie) {
          step = t_min;
          return j;
        }
      }
      return -1;
    };

    if (!activate(j0)) return LpStatus::numerical_trouble;
    for (iterations = 0; iterations < kMaxIterations; ++iterations) {
      if (w < m) {
        // Not yet a vertex: move along the objective projected onto the active rows' null
        // space (or, when the objective lies in their span, along any null direction) until
        // a new row becomes tight.
        Vec p = c;
        orthogonalise(p);
        if (!(p.norm() > kDirection)) {
          double best = 0.0;
          for (int k = 0; k < m; ++k) {
            Vec q = Vec::Unit(m, k);
            orthogonalise(q);
            if (q.norm() > best) {
              best = q.norm();
              p = q;
            }
          }
        }
        p.normalize();
        double step = 0.0;
        int j = ratio_test(p, step);
        if (j < 0) {
          if (c.dot(p) > kDirection) return LpStatus::unbounded;
          p = -p;
          j = ratio_test(p, step);
          if (j < 0) return LpStatus::numerical_trouble;
        }
        y += step * p;
        if (!activate(j)) return LpStatus::numerical_trouble;
        continue;
      }
      // A vertex: solve it from its basis, then price.
      Mat B(m, m);
      Vec b(m);
      for (int r = 0; r < m; ++r) {
        B.row(r) = C.row(W[static_cast<std::size_t>(r)]);
        b(r) = e(W[static_cast<std::size_t>(r)]);
      }
      const Eigen::PartialPivLU<Mat> lu(B);
      const Mat Binv = lu.inverse();
      y = Binv * b;
      if (!y.allFinite()) return LpStatus::numerical_trouble;
      // Multipliers: Bᵀ μ = c = e_last, so μ is the last row of B⁻¹.
      int leave = -1;
      for (int r = 0; r < m; ++r) {
        if (Binv(m - 1, r) < -kMultiplier &&
            (leave < 0 || W[static_cast<std::size_t>(r)] < W[static_cast<std::size_t>(leave)])) {
          leave = r;
        }
      }
      if (leave < 0) {
        const double violation = ((C * y) - e).maxCoeff();
        return violation <= kFeasibility ? LpStatus::optimal : LpStatus::numerical_trouble;
      }
      Vec p = -Binv.col(leave);  // B p = −e_leave: leaves row `leave`, keeps the others tight
      const double np = p.norm();
      if (!(np > 0.0) || !std::isfinite(np)) return LpStatus::numerical_trouble;
      p /= np;
      double step = 0.0;
      const int enter = ratio_test(p, step);
      if (enter < 0) return LpStatus::unbounded;
      active[static_cast<std::size_t>(W[static_cast<std::size_t>(leave)])] = false;
      W[static_cast<std::size_t>(leave)] = enter;
      active[static_cast<std::size_t>(enter)] = true;
    }
    return LpStatus::numerical_trouble;
  }
};

// NC contacts; K = k (the null-space dimension), or Eigen::Dynamic.
template <int NC, int K>
LpStatus solve_reduced(const ForceClosureLpOf<NC>& lp, LpResultOf<NC>& result) {
  constexpr int kForces = 3 * NC;
  constexpr int kRows = 4 * NC;
  constexpr int kMaxVars = kForces;
  constexpr int kCapK = K == Eigen::Dynamic ? kMaxVars : K;
  using NMat = Eigen::Matrix<double, kForces, K, Eigen::ColMajor, kForces, kCapK>;
  using ZVec = Eigen::Matrix<double, K, 1, Eigen::ColMajor, kCapK, 1>;
  using Lp = HyperplaneLp<kRows, kMaxVars, K>;  // variables (u ∈ R^{k−1}, d): k of them

  const NMat N = lp.svd.null_space();
  const int k = static_cast<int>(N.cols());
  FF_ASSERT(k >= 1 && k <= kMaxVars, "null-space dimension out of range (σ_1 > 0 gives rank ≥ 1)");
  const double a = pyramid_slope(lp.mu);

  ZVec s = ZVec::Zero(k);
  double ns2 = 0.0;  // element-wise: GCC 12 misreads Eigen's vectorised norm of a bounded-size vector
  for (int c = 0; c < k; ++c) {
    s(c) = N(0, c) + N(3, c) + N(6, c);  // Σ_i N_n,i, in the order of three contacts' sum
    for (int i = 3; i < NC; ++i) s(c) += N(3 * i, c);
    ns2 += s(c) * s(c);
  }
  const double ns = std::sqrt(ns2);
  if (!(ns * std::sqrt(1.0 + 2.0 * a * a) >= 1.0)) {  // fact 2: d* = 0 at λ = 0
    result.status = LpStatus::optimal;
    return result.status;
  }
  // z = z0 + P·u with z0 = n_c·s/‖s‖² on H and P (k×(k−1)) an orthonormal basis of s⊥: the
  // trailing columns of the Householder reflection that maps s to a multiple of e_1.
  const ZVec z0 = (static_cast<double>(NC) / (ns * ns)) * s;
  ZVec h = s / ns;
  h(0) += h(0) >= 0.0 ? 1.0 : -1.0;
  const double hn2 = h.squaredNorm();
  Eigen::Matrix<double, K, K, Eigen::ColMajor, kCapK, kCapK> H =
      Eigen::Matrix<double, K, K, Eigen::ColMajor, kCapK, kCapK>::Identity(k, k) - (2.0 / hn2) * h * h.transpose();
  const auto P = H.rightCols(k - 1);

  Lp hl;
  hl.C.resize(kRows, k);
  int j0 = 0;
  double d0 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < NC; ++i) {
    const auto nrm = N.row(3 * i);
    const auto tan = N.row(3 * i + 1);
    const auto ort = N.row(3 * i + 2);
    // Row j: (−a·N_n ± N_t or ± N_o)·z + d ≤ 0, i.e. d ≤ g_j(z).
    for (int q = 0; q < 4; ++q) {
      const int j = 4 * i + q;
      const double sign = (q % 2 == 0) ? 1.0 : -1.0;
      ZVec g = (sign * (q < 2 ? tan : ort) - a * nrm).transpose();
      hl.C.row(j).head(k - 1) = g.transpose() * P;
      hl.C(j, k - 1) = 1.0;
      hl.e(j) = -g.dot(z0);
      if (hl.e(j) < d0) {
        d0 = hl.e(j);
        j0 = j;
      }
    }
  }
  for (int j = 0; j < kRows; ++j) {
    const double len = hl.C.row(j).norm();  // ≥ 1: the d coefficient is 1
    hl.C.row(j) /= len;
    hl.e(j) /= len;
  }
  typename Lp::Vec y = Lp::Vec::Zero(k);
  y(k - 1) = d0;
  result.status = hl.maximise(y, j0, result.iterations);
  if (result.status != LpStatus::optimal) return result.status;
  const double d_h = y(k - 1);
  if (d_h > 0.0) {  // fact 1; otherwise d* = 0 at λ = 0
    const ZVec z = z0 + P * y.head(k - 1);
    result.d = d_h;
    result.lambda = N * z;
  }
  return result.status;
}

class InHouseLpSolver final : public LpSolver {
 public:
  [[nodiscard]] LpStatus solve(const ForceClosureLp& lp, LpResult& result) override {
    result = LpResult{};
    const LpStatus status =
        lp.svd.nullity() == 3 ? solve_reduced<3, 3>(lp, result) : solve_reduced<3, Eigen::Dynamic>(lp, result);
    result.force_closure = status == LpStatus::optimal && lp.svd.rank == 6 && result.d > kForceClosureTolerance;
    return status;
  }
  [[nodiscard]] LpStatus solve(const ForceClosureLp4& lp, LpResult4& result) override {
    result = LpResult4{};
    const LpStatus status =
        lp.svd.nullity() == 6 ? solve_reduced<4, 6>(lp, result) : solve_reduced<4, Eigen::Dynamic>(lp, result);
    result.force_closure = status == LpStatus::optimal && lp.svd.rank == 6 && result.d > kForceClosureTolerance;
    return status;
  }
  [[nodiscard]] LpBackend backend() const override { return LpBackend::in_house; }
};

}  // namespace

std::unique_ptr<LpSolver> make_in_house_solver() { return std::make_unique<InHouseLpSolver>(); }

}  // namespace fingerforge::grasp::detail
