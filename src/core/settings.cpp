#include "fingerforge/core/settings.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>

#include "fingerforge/core/error.hpp"

namespace fingerforge {

namespace {

std::string num(double v) {
  std::ostringstream ss;
  ss.precision(12);
  ss << v;
  return ss.str();
}

void require_finite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw InputError(field + ": expected a finite number, found " + num(v));
}

void require_positive(double v, const std::string& field, const char* what) {
  require_finite(v, field);
  if (!(v > 0)) throw InputError(field + ": expected " + what + " > 0, found " + num(v));
}

void require_non_negative(double v, const std::string& field, const char* what) {
  require_finite(v, field);
  if (v < 0) throw InputError(field + ": expected " + what + " ≥ 0, found " + num(v));
}

}  // namespace

const char* method_name(Method m) { return m == Method::paper ? "paper" : "physical"; }

std::optional<Method> parse_method(std::string_view name) {
  if (name == "paper") return Method::paper;
  if (name == "physical") return Method::physical;
  return std::nullopt;
}

void RangeSpec::validate(const std::string& field) const {
  require_finite(from, field + ".from");
  require_finite(to, field + ".to");
  require_finite(step, field + ".step");
  if (!(step > 0)) throw InputError(field + ".step: expected a positive step, found " + num(step));
  if (from > to) {
    throw InputError(field + ": 'from' (" + num(from) + ") is greater than 'to' (" + num(to) +
                     "); the range would be empty");
  }
  if ((to - from) / step > 1e7) {
    throw InputError(field + ": " + num((to - from) / step) + " values from " + num(from) + " to " + num(to) +
                     " in steps of " + num(step) + " is more than the 10,000,000 allowed");
  }
}

std::vector<double> RangeSpec::values() const {
  const auto n = static_cast<long long>(std::floor((to - from) / step + 1e-9));
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(n + 1));
  for (long long i = 0; i <= n; ++i) v.push_back(from + static_cast<double>(i) * step);
  return v;
}

void GraspSpaceSettings::validate(const std::string& field) const {
  require_positive(depth, field + ".depth", "a depth in mm");
  theta.validate(field + ".theta");
  y_o.validate(field + ".y_o");
}

std::vector<double> FingerSettings::default_d_f() {
  std::vector<double> v;
  for (int d = 5; d <= 33; d += 2) v.push_back(d);
  return v;
}

double FingerSettings::effective_d_f_max() const {
  if (d_f_max) return *d_f_max;
  return d_f.empty() ? 0.0 : *std::max_element(d_f.begin(), d_f.end());
}

bool FingerSettings::beyond_d_f() const {
  return !(tip_depth.single() && offset.single() && tips_1.single() && offset.front() == 0.0 &&
           tips_1.front() == 1.0 && d_1.values.empty());
}

void FingerSettings::validate(const std::string& field) const {
  if (d_f.empty()) throw InputError(field + ".d_f: expected at least one contact spacing, found none");
  for (std::size_t i = 0; i < d_f.size(); ++i) {
    // The field name only for an error: a range may give 10^7 spacings (building every name
    // made parse_job take 24 s under ASan in the fuzz target, with the largest range allowed).
    if (std::isfinite(d_f[i]) && d_f[i] > 0) continue;
    require_positive(d_f[i], field + ".d_f[" + std::to_string(i) + "]", "a spacing in mm");
  }
  std::vector<double> sorted = d_f;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    throw InputError(field + ".d_f: the same spacing is listed twice");
  }
  if (d_f_max) require_positive(*d_f_max, field + ".d_f_max", "a spacing in mm");
  // Every design must be a finger that can be built (issue 13): refused here, when the job is
  // read, rather than chosen and then not written.
  require_positive(shape.tip_radius, field + ".tip_radius", "a radius in mm");
  require_positive(shape.tip_height, field + ".tip_height", "a height in mm");
  require_positive(shape.base_length, field + ".base_length", "a length in mm");
  const double lo = shape.min_d_f(), hi = shape.max_d_f();
  if (!(hi >= lo)) {
    throw InputError(field + ".tip_radius: " + num(shape.tip_radius) + " mm tips do not fit two to a finger of " +
                     field + ".base_length " + num(shape.base_length) + " mm");
  }
  for (std::size_t i = 0; i < d_f.size(); ++i) {
    if (d_f[i] > hi + 1e-9) {
      throw InputError(field + ".d_f: " + num(d_f[i]) + " mm is wider than the finger can carry: two tips of " +
                       field + ".tip_radius " + num(shape.tip_radius) + " mm with " + num(kTipEdgeMargin) +
                       " mm of base beyond each fit on " + field + ".base_length " + num(shape.base_length) +
                       " mm only up to d_f = " + num(hi) + " mm; raise " + field + ".base_length to at least " +
                       num(d_f[i] + 2.0 * shape.tip_radius + 2.0 * kTipEdgeMargin) + " mm or leave out the wider spacings");
    }
    if (d_f[i] < lo - 1e-9) {
      throw InputError(field + ".d_f: " + num(d_f[i]) + " mm is too narrow for the finger: two tips of " + field +
                       ".tip_radius " + num(shape.tip_radius) + " mm need d_f of at least " + num(lo) +
                       " mm to leave a " + num(kTipGapMin) + " mm gap; lower " + field +
                       ".tip_radius or leave out the narrower spacings");
    }
  }
  // The further design parameters (issue 17 §1): each a value, a list or a range; every
  // combination must be a finger that can be built, as d_f's.
  auto each = [&](const ParamSpace& p, const char* key, bool may_be_empty) {
    if (p.values.empty() && !may_be_empty) throw InputError(field + "." + key + ": expected at least one value, found none");
    std::vector<double> v = p.values;
    std::sort(v.begin(), v.end());
    if (std::adjacent_find(v.begin(), v.end()) != v.end()) {
      throw InputError(field + "." + key + ": the same value is listed twice");
    }
  };
  each(tip_depth, "tip_depth", false);
  each(offset, "offset", false);
  each(tips_1, "tips_1", false);
  each(d_1, "d_1", true);
  for (const double h : tip_depth.values) {
    // Every h_t must be printable, as every d_f must (issue 13): tips that stand proud of the base
    // face, and on the Franka mount in front of its block.
    require_positive(h, field + ".tip_depth", "a depth in mm");
    if (shape.mount == "franka" && !(h < kFrankaTipDepthLimit)) {
      throw InputError(field + ".tip_depth: " + num(h) + " mm is too deep for the Franka mount: the base face must "
                       "stay in front of the mount block, so h_t must be less than " + num(kFrankaTipDepthLimit) +
                       " mm (or finger.mount: flat)");
    }
  }
  bool two = false;
  for (const double t : tips_1.values) {
    if (t != 1.0 && t != 2.0) {
      throw InputError(field + ".tips_1: expected 1 or 2 tips on finger 1, found " + num(t));
    }
    two = two || t == 2.0;
  }
  const double half = shape.base_length / 2.0, flank = shape.tip_radius + kTipEdgeMargin;
  for (const double o : offset.values) {
    if (!std::isfinite(o)) throw InputError(field + ".offset: expected an offset in mm, found " + num(o));
    if (std::abs(o) + flank > half + 1e-9) {
      throw InputError(field + ".offset: " + num(o) + " mm puts finger 1's tip off its base: a tip of " + field +
                       ".tip_radius " + num(shape.tip_radius) + " mm with " + num(kTipEdgeMargin) +
                       " mm of base beyond it fits on " + field + ".base_length " + num(shape.base_length) +
                       " mm only within ±" + num(half - flank) + " mm");
    }
  }
  if (two) {
    // Finger 1's pair: d_1 (or each d_f when null) from its narrowest to its widest, at every offset.
    const std::vector<double>& spacings = d_1.values.empty() ? d_f : d_1.values;
    // The widest pair at the farthest offset (the extremes only: the ranges may be long).
    double widest = 0.0, farthest = 0.0, at = 0.0;
    for (const double s : spacings) {
      if (!(std::isfinite(s) && s > 0)) throw InputError(field + ".d_1: expected a spacing in mm > 0, found " + num(s));
      if (s < lo - 1e-9) {
        throw InputError(field + ".d_1: " + num(s) + " mm is too narrow for finger 1's two tips: they need at least " +
                         num(lo) + " mm to leave a " + num(kTipGapMin) + " mm gap");
      }
      widest = std::max(widest, s);
    }
    for (const double o : offset.values) {
      if (std::abs(o) >= farthest) {
        farthest = std::abs(o);
        at = o;
      }
    }
    if (farthest + widest / 2.0 + flank > half + 1e-9) {
      throw InputError(field + (d_1.values.empty() ? ".d_f" : ".d_1") + ": finger 1's two tips " + num(widest) +
                       " mm apart at offset " + num(at) + " mm do not fit on " + field + ".base_length " +
                       num(shape.base_length) + " mm: |offset| + spacing/2 must be at most " + num(half - flank) +
                       " mm");
    }
  } else if (!d_1.values.empty()) {
    throw InputError(field + ".d_1: finger 1's tip spacing needs finger 1 with two tips (" + field +
                     ".tips_1: 2 or [1, 2]); leave d_1 out or null");
  }
  require_non_negative(contact_tolerance, field + ".contact_tolerance", "a tolerance in mm");
  require_positive(point_cloud_radius, field + ".point_cloud_radius", "a radius in mm");
}

void GripperSettings::validate(const std::string& field) const {
  require_positive(force, field + ".force", "a grip force in N");
  if (force > 1e4) {
    throw InputError(field + ".force: " + num(force) + " N per finger is beyond any parallel-jaw gripper; expected "
                     "at most 10000 N (the Franka Hand holds 70 N)");
  }
  if (opening_min) require_non_negative(*opening_min, field + ".opening.min", "an opening in mm");
  if (opening_max) require_positive(*opening_max, field + ".opening.max", "an opening in mm");
  if (opening_min && opening_max && *opening_min > *opening_max) {
    throw InputError(field + ".opening: min (" + num(*opening_min) + ") is greater than max (" + num(*opening_max) +
                     ")");
  }
  hand.validate(field + ".hand");
}

void GripperSettings::Hand::validate(const std::string& field) const {
  require_positive(mass, field + ".mass", "a mass in g");
  require_positive(length, field + ".length", "a length in mm");
  require_positive(width, field + ".width", "a width in mm");
  require_positive(height, field + ".height", "a height in mm");
  require_positive(finger_speed, field + ".finger_speed", "a speed in mm/s");
  require_positive(finger_density, field + ".finger_density", "a density in g/cm3");
  if (finger_density > 25) {
    throw InputError(field + ".finger_density: " + num(finger_density) +
                     " g/cm3 is denser than any material (osmium: 22.6); expected g/cm3, at most 25");
  }
}

void QualityWeights::validate(const std::string& field) const {
  const double h = hold.value_or(0.0);
  const double w[5] = {fc, com, r, v, h};
  const char* names[5] = {"fc", "com", "r", "v", "hold"};
  for (int i = 0; i < 5; ++i) require_non_negative(w[i], field + "." + names[i], "a weight");
  const double sum = fc + com + r + v + h;
  if (std::abs(sum - 1.0) > 1e-9) {
    throw InputError(field + ": the weights fc " + num(fc) + ", com " + num(com) + ", r " + num(r) + ", v " + num(v) +
                     (hold ? ", hold " + num(h) : std::string()) + " sum to " + num(sum) +
                     (hold ? "; they must sum to 1 (they are not rescaled)"
                           : "; they must sum to 1 (they are not rescaled; with hold unset, method physical gives Q_hold " +
                                 num(kPhysicalHoldWeight) + " and these four the rest in their proportions)"));
  }
}

void HoldSettings::validate(const std::string& field) const {
  require_non_negative(load, field + ".load", "a load in N");
  if (load > 1e5) {
    throw InputError(field + ".load: " + num(load) + " N is beyond any test load of a parallel-jaw grasp; expected at "
                     "most 100000 N (the paper hangs 5 N)");
  }
}

void RobustnessSettings::validate(const std::string& field) const {
  if (samples < 1 || samples > 100000) {
    throw InputError(field + ".samples: expected a whole number from 1 to 100000, found " + std::to_string(samples));
  }
  require_non_negative(sigma_theta, field + ".sigma_theta", "a standard deviation in rad");
  require_non_negative(sigma_y, field + ".sigma_y", "a standard deviation in mm");
  require_finite(alpha, field + ".alpha");
  if (alpha < 0 || alpha > 1) throw InputError(field + ".alpha: expected a threshold in [0, 1], found " + num(alpha));
  // contact_check: true, false or unset are all valid under either method (the readers refuse
  // anything else by its kind).
}

void QualitySettings::validate(const std::string& field) const {
  weights.validate(field + ".weights");
  robustness.validate(field + ".robustness");
  require_positive(gravity, field + ".gravity", "an acceleration in m/s²");
}

void BaselineSettings::validate(const std::string& field) const {
  if (cone_edges < 3 || cone_edges > 64) {
    throw InputError(field + ".cone_edges: expected a whole number from 3 to 64, found " + std::to_string(cone_edges));
  }
  if (torque_scale) require_positive(*torque_scale, field + ".torque_scale", "a length in mm");
}

namespace {
void require_choice(const std::string& v, std::span<const char* const> choices, const std::string& field) {
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return;
  throw InputError(field + ": expected " + expected_choices(choices) + ", found '" + v + "'");
}
}  // namespace

double smallest_step(std::vector<double> v) {
  if (v.size() < 2) return 0.0;
  std::sort(v.begin(), v.end());
  double step = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double d = v[i] - v[i - 1];
    if (d > 0 && (step == 0.0 || d < step)) step = d;
  }
  return step > 0 ? step : (v.back() - v.front()) / 10.0;
}

void OptimiserSettings::validate(const std::string& field) const {
  require_choice(method, kOptimiserMethods, field + ".method");
  require_choice(algorithm, kOptimiserAlgorithms, field + ".algorithm");
  require_choice(polish, kOptimiserPolishes, field + ".polish");
  if (max_evaluations < 1 || max_evaluations > 1000000) {
    throw InputError(field + ".max_evaluations: expected a whole number from 1 to 1000000, found " +
                     std::to_string(max_evaluations));
  }
}

}  // namespace fingerforge
