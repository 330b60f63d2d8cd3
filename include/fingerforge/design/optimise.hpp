#pragma once
// The design optimiser (issue 17 §3, docs/design.md "The optimiser"): NLopt's derivative-free
// global algorithms over the design parameters a job gives more than one value, then a local
// polish, with finger 1's tip counts enumerated outside. The search of one design is the
// caller's (run_design evaluates it through the results store), so the optimiser is a pure
// function of the job's settings and the objective.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/outcome.hpp"
#include "fingerforge/core/settings.hpp"

namespace fingerforge {

// The resolution of a design the optimiser proposes off the ranges' steps (optimiser.on_steps
// false, mm): each continuous parameter is rounded to it, so that designs are keys the store can
// reuse and a tolerance a printer can hold.
inline constexpr double kDesignResolution = 0.01;

// What the search said of one design: feasible for the whole set (FS then) and how many parts
// have a feasible grasp.
struct DesignScore {
  bool feasible_for_set = false;
  double score = 0.0;  // FS when feasible for the set
  std::size_t feasible_parts = 0, parts = 0;
  // Over the parts without a feasible grasp, how far their poses got through the method's checks:
  // each part's mean over its poses of (the rejecting check's place in the order) / (the checks),
  // in [0, 1) (checks_progress).
  double progress = 0.0;
};
// The optimiser maximises FS for a design feasible for the set, and below every such design
// (in [−1, 0)) (feasible_parts + progress)/parts − 1, so that it climbs towards designs that grasp
// more parts and, among those, whose other parts' poses pass more of the checks.
[[nodiscard]] double objective_of(const DesignScore& s);

// A part's progress (DesignScore::progress) from its rejection counts and the method's checks in order.
[[nodiscard]] double checks_progress(const RejectionCounts& rejected, Method method, std::size_t poses);

// A parameter the optimiser searches continuously: its bounds and initial polish step (mm), and
// the job's values (sorted), to which optimiser.on_steps moves each proposal.
struct ContinuousParameter {
  std::string name;   // "d_f", "offset", "tip_depth", "d_1"
  double lo = 0, hi = 0, step = 0;
  std::vector<double> values;
};
// The parameters of `finger` with more than one value, in the design vector's order (d_f,
// offset, tip_depth, then d_1 for finger 1 with two tips).
[[nodiscard]] std::vector<ContinuousParameter> continuous_parameters(const FingerSettings& finger, int tips_1);

struct OptimiserEvaluation {
  Design design;
  double objective = 0.0;  // objective_of its score
  DesignScore score;
  std::string stage;       // "global" or "polish"
};

struct OptimiserTrace {
  std::vector<OptimiserEvaluation> evaluations;  // each design once, in the order first evaluated
  std::size_t requests = 0;                      // the objective values NLopt asked for (repeats too)
  std::vector<std::string> notes;                // e.g. an algorithm that stopped early, and why
};

// Searches finger's design space with the settings' algorithm, at most max_evaluations distinct
// designs over all of finger 1's tip counts (shared out equally, in the job's order; per count
// three quarters to the global algorithm, the rest to the polish from its best). Deterministic
// for given settings and objective: DIRECT-L uses no random numbers; CRS2 and ESCH draw from
// NLopt's generator seeded with `seed` before each count's search.
[[nodiscard]] OptimiserTrace optimise_designs(const FingerSettings& finger, const OptimiserSettings& settings,
                                              const std::function<DesignScore(const Design&)>& evaluate);

// The best of a trace (highest objective; ties: design_precedes), or null when empty.
[[nodiscard]] const OptimiserEvaluation* best_evaluation(const OptimiserTrace& trace);

}  // namespace fingerforge
