#pragma once
// The force-closure LP of SPEC §6 (paper §3.2.2, §4.1) behind one interface, two solvers:
//   maximise d over (λ ∈ R⁹, d) subject to Gλ = 0;
//   for every contact i: ±λ_t,i + d ≤ a·λ_n,i and ±λ_o,i + d ≤ a·λ_n,i, a = µ/√2;
//   Σ λ_n,i ≤ n_c = 3 (issue 17 §1: also n_c = 4, λ ∈ R¹², the same rows per contact).
// - LpBackend::in_house (the default): an exact dense active-set simplex on the reduced LP
//   λ = N·z (N the null-space basis of the SVD), variables (z, d), 13 inequalities.
// - LpBackend::clp: COIN-OR Clp on the full LP above, the reference.
// (λ, d) = (0, 0) is always feasible and d ≤ a holds on the whole feasible set, so the LP is
// never infeasible nor unbounded in exact arithmetic; those statuses mean numerical trouble
// upstream, and are reported rather than hidden. See docs/quality.md.
#include <memory>
#include <optional>
#include <string_view>

#include "fingerforge/core/types.hpp"
#include "fingerforge/grasp/grasp_matrix.hpp"

namespace fingerforge::grasp {

// Force closure needs d* > kForceClosureTolerance (SPEC §4).
inline constexpr double kForceClosureTolerance = 1e-9;

// [[nodiscard]]: every function returning an LpStatus must have it looked at.
enum class [[nodiscard]] LpStatus { optimal, infeasible, unbounded, numerical_trouble };
[[nodiscard]] std::string_view to_string(LpStatus status);

enum class LpBackend { in_house, clp };
[[nodiscard]] std::string_view to_string(LpBackend backend);  // "in-house", "clp"
[[nodiscard]] std::optional<LpBackend> parse_lp_backend(std::string_view name);

// The request: G, its decomposition and µ (> 0). A view: the referenced objects must outlive it.
template <int N>
struct ForceClosureLpOf {
  const GraspMatrixOf<N>& G;
  const GraspSvdOf<N>& svd;
  double mu;
};
using ForceClosureLp = ForceClosureLpOf<kNumContacts>;
using ForceClosureLp4 = ForceClosureLpOf<4>;

template <int N>
struct LpResultOf {
  LpStatus status = LpStatus::numerical_trouble;
  double d = 0.0;                 // d* (N), meaningful when status == optimal
  bool force_closure = false;     // optimal, rank(G) = 6 and d* > 1e-9 (SPEC §4 check 5)
  ContactForcesOf<N> lambda = ContactForcesOf<N>::Zero();  // an optimal λ (contact frames)
  int iterations = 0;             // simplex pivots
};
using LpResult = LpResultOf<kNumContacts>;
using LpResult4 = LpResultOf<4>;

// One solver per thread (it may keep scratch state, e.g. Clp's model); not thread-safe.
class LpSolver {
 public:
  virtual ~LpSolver() = default;
  // Fills `result` and returns result.status: three contacts, or four.
  [[nodiscard]] virtual LpStatus solve(const ForceClosureLp& lp, LpResult& result) = 0;
  [[nodiscard]] virtual LpStatus solve(const ForceClosureLp4& lp, LpResult4& result) = 0;
  [[nodiscard]] virtual LpBackend backend() const = 0;
};

[[nodiscard]] std::unique_ptr<LpSolver> make_lp_solver(LpBackend backend = LpBackend::in_house);

// How the Clp reference states the LP (docs/quality.md, "The reference solver"):
// - normalized (make_lp_solver(LpBackend::clp)): Σλ_n = 3 instead of ≤ 3, with d ≥ 0 and
//   λ_n ≥ 0, d* = 0 when that is infeasible. Equivalent to SPEC §6 (a point with d > 0 scales
//   onto Σλ_n = 3 without lowering d; d ≥ 0 implies λ_n ≥ 0), and it keeps Clp off the
//   degenerate origin, where the literal form stalls on near-critical instances (d* ≲ 2e-9).
// - literal: exactly the text of SPEC §6 (free variables, Σλ_n ≤ 3), for cross-checks and
//   benchmarks.
enum class ClpForm { normalized, literal };
[[nodiscard]] std::unique_ptr<LpSolver> make_clp_solver(ClpForm form = ClpForm::normalized);

}  // namespace fingerforge::grasp
