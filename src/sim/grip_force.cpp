// The least holding force (sim/grip_force.hpp): a bracket grown from a first guess and halved.
#include "fingerforge/sim/grip_force.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "fingerforge/core/error.hpp"

namespace fingerforge::sim {

namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

void ThresholdSearch::validate(const std::string& f) const {
  if (!(std::isfinite(min) && min > 0)) throw InputError(f + ".min: expected a value > 0, found " + num(min));
  if (!(std::isfinite(max) && max >= min)) {
    throw InputError(f + ".max: expected a value ≥ min (" + num(min) + "), found " + num(max));
  }
  if (!(std::isfinite(tolerance) && tolerance > 0)) {
    throw InputError(f + ".tolerance: expected a value > 0, found " + num(tolerance));
  }
  if (start && !std::isfinite(*start)) throw InputError(f + ".start: expected a finite value, found " + num(*start));
  if (!(std::isfinite(first_step) && first_step > 0)) {
    throw InputError(f + ".first_step: expected a value > 0, found " + num(first_step));
  }
}

ThresholdResult least_true(const ThresholdSearch& s, const std::function<bool(double)>& pred,
                           const std::vector<ThresholdTry>& known) {
  s.validate("threshold_search");
  ThresholdResult out;
  std::map<double, bool> seen;
  for (const ThresholdTry& k : known) seen.emplace(k.x, k.value);
  // hi: the least x known true; lo: the largest known false below it (within [min, max]). A
  // false above hi (the predicate not monotone there) is left out, so that lo < hi always.
  std::optional<double> lo, hi;
  auto note = [&](double, bool) {
    lo.reset();
    hi.reset();
    for (const auto& [x, v] : seen) {
      if (x >= s.min && x <= s.max && v) {
        hi = x;
        break;  // seen is ordered by x
      }
    }
    for (const auto& [x, v] : seen) {
      if (x >= s.min && x <= s.max && !v && (!hi || x < *hi)) lo = x;
    }
  };
  note(0, false);
  auto eval = [&](double x) {
    const auto it = seen.find(x);
    if (it != seen.end()) return it->second;
    const bool v = pred(x);
    seen.emplace(x, v);
    out.tries.push_back({x, v});
    note(x, v);
    return v;
  };
  // The grid of x: min + i·tolerance, clamped to [min, max].
  auto grid = [&](double x) {
    const double g = s.min + std::round((x - s.min) / s.tolerance) * s.tolerance;
    return std::clamp(g, s.min, s.max);
  };
  auto finish = [&] {
    out.least = hi;
    out.below = lo;
    return out;
  };
  if (s.start && !(lo && hi)) {
    double x = grid(*s.start);
    if (!(lo && x <= *lo) && !(hi && x >= *hi)) eval(x);
    double step = std::max(s.tolerance, s.first_step * x);
    // Grow the bracket from the guess until the predicate changes (or an end is reached).
    while (!(lo && hi)) {
      if (hi) {
        if (*hi <= s.min) return finish();
        double y = grid(*hi - step);
        if (y >= *hi) y = std::max(s.min, *hi - s.tolerance);
        eval(y);
      } else {
        if (*lo >= s.max) return finish();
        double y = grid(*lo + step);
        if (y <= *lo) y = std::min(s.max, *lo + s.tolerance);
        eval(y);
      }
      step *= 2;
    }
  }
  if (!hi && !eval(s.max)) return finish();
  if (!lo && eval(s.min)) return finish();
  // Halve: lo false, hi true.
  while (*hi - *lo > s.tolerance * (1 + 1e-9)) {
    double m = grid(0.5 * (*lo + *hi));
    if (m <= *lo || m >= *hi) m = 0.5 * (*lo + *hi);
    eval(m);
  }
  return finish();
}

GripForceResult least_holding_force(const SimPart& part, const FingerShape& fingers, const PhysicsSettings& base,
                                    const GraspPose& pose, const Vec3& load_point_O, const TrialSettings& trial,
                                    const ThresholdSearch& search, const std::vector<ThresholdTry>& known,
                                    const std::vector<ThresholdTry>& known_rest) {
  GripForceResult out;
  const auto run = [&](double force) -> const TrialResult& {
    PhysicsSettings ph = base;
    ph.grip_force = force;
    const SimModel model(part, fingers, ph);
    out.tries.push_back({force, run_trial(model, pose, load_point_O, trial)});
    return out.tries.back().result;
  };
  const ThresholdResult r = least_true(search, [&](double force) { return run(force).success; }, known);
  out.least = r.least;
  out.below = r.below;
  std::vector<ThresholdTry> rest = known_rest;
  for (const GripForceTry& t : out.tries) rest.push_back({t.force, t.result.at_rest});
  const ThresholdResult q = least_true(search, [&](double force) { return run(force).at_rest; }, rest);
  out.rest_least = q.least;
  out.rest_below = q.below;
  return out;
}

}  // namespace fingerforge::sim
