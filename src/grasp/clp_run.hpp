#pragma once
// How both Clp references (the force-closure LP, lp_clp.cpp; the hold LP, hold_clp.cpp) run
// Clp on a loaded model: quiet, the configuration's scaling, tight tolerances, then the
// configuration's algorithm. Private to the grasp module.
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>

namespace fingerforge::grasp::detail {

enum class ClpAlgorithm { automatic, dual, primal };
struct ClpConfig {
  ClpAlgorithm algorithm;
  int scaling;  // Clp: 0 off, 3 automatic
};

// Returns Clp's status (0 optimal, 1 primal infeasible, 2 dual infeasible, …).
inline int run_clp(ClpSimplex& m, const ClpConfig& config, double tolerance) {
  m.setLogLevel(0);
  m.scaling(config.scaling);
  m.setPrimalTolerance(tolerance);
  m.setDualTolerance(tolerance);
  switch (config.algorithm) {
    case ClpAlgorithm::dual: m.dual(); break;
    case ClpAlgorithm::primal: m.primal(); break;
    case ClpAlgorithm::automatic: {
      ClpSolve options;
      options.setPresolveType(ClpSolve::presolveOff);
      m.initialSolve(options);
      break;
    }
  }
  return m.status();
}

}  // namespace fingerforge::grasp::detail
