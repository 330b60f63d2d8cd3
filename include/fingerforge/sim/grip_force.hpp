#pragma once
// The least grip force at which a simulated grasp holds (issue 15 §3, docs/validation.md
// "Least holding force"): a bracket on PhysicsSettings::grip_force over whole trials, to set
// against the hold LP's F_req (SPEC §11.3). Each force compiles its own model (the grip force is
// in the actuators and the finger damping); the part's collision pieces (SimPart) are computed
// once by the caller.
//
// The bracket logic is separate from the physics (least_true), so that it is tested on its own
// and shared by the closed-form tests' thresholds.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/grasp_pose.hpp"
#include "fingerforge/sim/model.hpp"
#include "fingerforge/sim/trial.hpp"

namespace fingerforge::sim {

// Where to look for the least x at which a monotone predicate becomes true.
struct ThresholdSearch {
  double min = 1.0;        // the least x tried
  double max = 140.0;      // the most (N: the Franka Hand's peak, twice its continuous force)
  // The bracket's width at the end. The x tried are min + i·tolerance (i whole), clamped to max,
  // so that with whole-newton bounds and 1 N every force tried is a whole number of newtons.
  double tolerance = 1.0;
  // A first guess (e.g. the hold LP's F_req): tried first, then the bracket grows from it by
  // steps that double (starting at `first_step` × start, at least `tolerance`) until the
  // predicate changes, then it is halved. Unset: max, then min, then halving.
  std::optional<double> start;
  double first_step = 0.25;
  void validate(const std::string& field) const;
};

struct ThresholdTry {
  double x = 0.0;
  bool value = false;  // the predicate at x
};

struct ThresholdResult {
  // The least x tried at which the predicate held, within `tolerance` of one where it did not
  // (or min, when it held at min). nullopt when it did not hold at max.
  std::optional<double> least;
  // The largest x tried where it did not hold (nullopt when it held at min).
  std::optional<double> below;
  std::vector<ThresholdTry> tries;  // in the order tried (a value known beforehand is not a try)
};

// Takes the predicate to be monotone (false below a threshold, true from it). `known` are
// values already measured (x, value) that the bracket may use without calling `pred` again.
// Deterministic: the x tried depend only on the search and the answers.
[[nodiscard]] ThresholdResult least_true(const ThresholdSearch& search, const std::function<bool(double)>& pred,
                                         const std::vector<ThresholdTry>& known = {});

// One trial of the grip-force search.
struct GripForceTry {
  double force = 0.0;  // N per finger
  TrialResult result;
};

struct GripForceResult {
  std::optional<double> least;   // N: the least force that held (nullopt: not even at max)
  std::optional<double> below;   // N: the largest force that did not hold (nullopt: min held)
  // The same for the part coming to rest under the load (TrialResult::at_rest), past the
  // trial's slip and rotation limits or not: the simulated counterpart of F_req's static
  // equilibrium. Searched after `least`, from the same start, reusing every try.
  std::optional<double> rest_least;
  std::optional<double> rest_below;
  std::vector<GripForceTry> tries;  // in the order tried
};

// The least grip force per finger at which the grasp holds through the whole of `trial` (its
// cycles and its load at `load_point_O`); `base` gives every other physics setting (its
// grip_force is replaced; a finger_damping set there stays fixed, else the damping follows
// each force at base.closing_speed). Holding is taken to be monotone in the force. `known`:
// trials already run on this grasp with these settings at other forces (force, held), e.g. the
// validation's nominal trial, and `known_rest` the same for at_rest. Deterministic.
[[nodiscard]] GripForceResult least_holding_force(const SimPart& part, const FingerShape& fingers,
                                                  const PhysicsSettings& base, const GraspPose& pose,
                                                  const Vec3& load_point_O, const TrialSettings& trial,
                                                  const ThresholdSearch& search = {},
                                                  const std::vector<ThresholdTry>& known = {},
                                                  const std::vector<ThresholdTry>& known_rest = {});

}  // namespace fingerforge::sim
