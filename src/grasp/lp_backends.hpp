#pragma once
// The in-house LpSolver's factory and the pyramid slope (private to the grasp module; use
// make_lp_solver or make_clp_solver).
#include <memory>

#include "fingerforge/grasp/lp.hpp"

namespace fingerforge::grasp::detail {

[[nodiscard]] std::unique_ptr<LpSolver> make_in_house_solver();
// The Clp reference is public (grasp::make_clp_solver in lp.hpp, with its two forms).

// a = µ/√2, the half-width of the linearised friction pyramid (SPEC §6).
[[nodiscard]] inline double pyramid_slope(double mu) { return mu * 0.70710678118654752440; }

}  // namespace fingerforge::grasp::detail
