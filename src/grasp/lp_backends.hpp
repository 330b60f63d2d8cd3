#pragma once
// The two LpSolver implementations (private to the grasp module; use make_lp_solver).
#include <memory>

#include "fingerforge/grasp/lp.hpp"

namespace fingerforge::grasp::detail {

[[nodiscard]] std::unique_ptr<LpSolver> make_in_house_solver();
// How the Clp reference states the LP (docs/quality.md, "The reference solver"):
// - normalized (the default): Σλ_n = 3 instead of ≤ 3, with d ≥ 0 and λ_n ≥ 0, d* = 0 when that
//   is infeasible. Equivalent to SPEC §6 (a point with d > 0 scales onto Σλ_n = 3 without
//   lowering d; d ≥ 0 implies λ_n ≥ 0), and it keeps Clp off the degenerate origin, where the
//   literal form stalls on near-critical instances (d* ≲ 2e-9).
// - literal: exactly the text of SPEC §6 (free variables, Σλ_n ≤ 3).
enum class ClpForm { normalized, literal };
[[nodiscard]] std::unique_ptr<LpSolver> make_clp_solver(ClpForm form = ClpForm::normalized);

// a = µ/√2, the half-width of the linearised friction pyramid (SPEC §6).
[[nodiscard]] inline double pyramid_slope(double mu) { return mu * 0.70710678118654752440; }

}  // namespace fingerforge::grasp::detail
