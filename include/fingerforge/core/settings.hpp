#pragma once
// The settings of a design job (SPEC §1–§8 defaults), as plain structs with defaults, one
// field list each (fields(), core/fields.hpp: the job file's keys and the run's settings JSON)
// and a validate() that names the field (CONVENTIONS habit 6). A user's value is never
// clamped or rescaled silently.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fingerforge/core/fields.hpp"

namespace fingerforge {

// SPEC §11: `paper` is §§1–9 exactly; `physical` (the job file's default) adds the gripper's
// stroke and force (§11.1) and the finger collision over the whole plate (§11.2, replacing
// check 3).
enum class Method : std::uint8_t { paper = 0, physical = 1 };
[[nodiscard]] const char* method_name(Method m);                       // "paper" | "physical"
[[nodiscard]] std::optional<Method> parse_method(std::string_view name);  // nullopt otherwise

// What a printable finger needs around its tips (docs/fingers.md): base beyond the outer tips'
// flanks, and the least gap between two tips (about one extrusion width).
inline constexpr double kTipEdgeMargin = 1.0;  // mm
inline constexpr double kTipGapMin = 0.4;      // mm
// On the Franka mount the base face must stay in front of the mount block, 11 mm behind the
// contact plane: h_t below this (cad/finger_shape.hpp's kFrankaBlockFront).
inline constexpr double kFrankaTipDepthLimit = 11.0;  // mm

// The finger mounts a job may name (finger.mount).
inline constexpr const char* kFingerMounts[] = {"franka", "flat"};

// {from a, to b, step h}: the values a + i·h, i = 0 … ⌊(b − a)/h + 1e-9⌋ (SPEC §2),
// computed, never accumulated.
struct RangeSpec {
  double from = 0.0;
  double to = 0.0;
  double step = 1.0;
  template <class V>
  static void fields(V& v) {
    v("from", &RangeSpec::from, {});
    v("to", &RangeSpec::to, {});
    v("step", &RangeSpec::step, {});
  }
  void validate(const std::string& field) const;
  [[nodiscard]] std::vector<double> values() const;
};

// A design parameter's values (issue 17 §1, docs/design.md "The design space"): one value, a
// list, or a range {from, to, step} in the job file; one number or a list in the settings JSON.
// Empty only where the field says what empty means (finger.d_1: null, the pair as wide as d_f).
struct ParamSpace {
  std::vector<double> values;
  ParamSpace() = default;
  ParamSpace(double v) : values{v} {}  // NOLINT(google-explicit-constructor): a fixed value
  ParamSpace(std::initializer_list<double> v) : values(v) {}
  [[nodiscard]] bool single() const { return values.size() == 1; }
  [[nodiscard]] double front() const { return values.front(); }
  bool operator==(const ParamSpace&) const = default;
};

// The smallest positive gap between values (a range's step), else a tenth of their span (0 for
// one value): a design parameter's resolution for the optimiser's polish and the report's cells.
[[nodiscard]] double smallest_step(std::vector<double> values);

struct GraspSpaceSettings {
  double depth = 5.0;                      // δ, mm below z_top (SPEC §1)
  RangeSpec theta{0.0, 6.2, 0.1};          // rad (Table 3)
  RangeSpec y_o{-10.0, 10.0, 1.0};         // mm
  // Issue 17 §2 (docs/design.md, "Grasps solved in θ"): a pose whose contacts exist but fail
  // contact feasibility is evaluated instead at the nearest θ within half a θ step where finger
  // 2's tips touch equally. Unset: true under physical, false under paper.
  std::optional<bool> theta_solve;
  template <class V>
  static void fields(V& v) {
    using S = GraspSpaceSettings;
    v("depth", &S::depth, {.unit = "mm", .doc = "mm below the part's top: the contact plane"});
    v("theta", &S::theta, {.unit = "rad", .doc = "rad, 'to' included"});
    v("y_o", &S::y_o, {.unit = "mm", .doc = "mm, lateral offset of the gripping axis"});
    v("theta_solve", &S::theta_solve,
      {.doc = "a pose whose finger-2 tips do not both touch is moved, within half a theta step, to where they "
              "do; null: true under physical, false under paper"});
  }
  [[nodiscard]] bool effective_theta_solve(Method m) const { return theta_solve.value_or(m == Method::physical); }
  void validate(const std::string& field) const;
};

// The printable finger's shape (issue 6, docs/fingers.md): the job keys finger.tip_radius …
// finger.mount and finger.flat.*. With d_f it becomes a FingerShape (finger_shape() in
// core/finger_shape.hpp), the one shape the search, the CAD, the sim and the report use.
struct FingerShapeSettings {
  double tip_radius = 1.0;       // mm, the half-cylinder tips' radius
  double tip_height = 4.0;       // mm, along z, centred on the contact plane
  double base_length = 44.0;     // mm, lateral, along the tip row
  double base_width = 6.0;       // mm, plate thickness behind the base face
  double base_height = 47.0;     // mm, from the tips' bottom up to the mount datum
  std::string mount = "franka";  // franka | flat
  struct Flat {
    double plate_thickness = 6.0, plate_depth = 12.0;
    int bolts_lateral = 2, bolts_depth = 1;
    double bolt_pitch_lateral = 20.0, bolt_pitch_depth = 6.0;
    double bolt_hole_diameter = 3.4, counterbore_diameter = 6.5, counterbore_depth = 3.5;
    template <class V>
    static void fields(V& v) {
      using S = Flat;
      v("plate_thickness", &S::plate_thickness, {.unit = "mm", .doc = "mm, the mounting plate"});
      v("plate_depth", &S::plate_depth, {.unit = "mm", .doc = "mm, the plate along the approach"});
      v("bolts_lateral", &S::bolts_lateral, {.doc = "bolts along the tip row"});
      v("bolts_depth", &S::bolts_depth, {.doc = "bolts along the approach"});
      v("bolt_pitch_lateral", &S::bolt_pitch_lateral, {.unit = "mm", .doc = "mm between bolts along the tip row"});
      v("bolt_pitch_depth", &S::bolt_pitch_depth, {.unit = "mm", .doc = "mm between bolts along the approach"});
      v("bolt_hole_diameter", &S::bolt_hole_diameter, {.unit = "mm", .doc = "mm"});
      v("counterbore_diameter", &S::counterbore_diameter, {.unit = "mm", .doc = "mm"});
      v("counterbore_depth", &S::counterbore_depth, {.unit = "mm", .doc = "mm"});
    }
  } flat;
  template <class V>
  static void fields(V& v) {
    using S = FingerShapeSettings;
    v("tip_radius", &S::tip_radius, {.unit = "mm", .doc = "mm, printable finger: half-cylinder tips"});
    v("tip_height", &S::tip_height, {.unit = "mm", .doc = "mm, centred on the contact plane"});
    v("base_length", &S::base_length, {.unit = "mm", .doc = "mm, along the tip row"});
    v("base_width", &S::base_width, {.unit = "mm", .doc = "mm, plate behind the base face"});
    v("base_height", &S::base_height, {.unit = "mm", .doc = "mm, tips' bottom to the mount datum"});
    v("mount", &S::mount, {.doc = "franka | flat", .choices = kFingerMounts});
    v("flat", &S::flat, {.doc = "the flat mount's plate and bolts"});
  }
  // The tip spacings this shape can carry (issue 13): two tips of tip_radius with
  // kTipEdgeMargin of base beyond each fit on base_length, and leave kTipGapMin between them.
  [[nodiscard]] double max_d_f() const { return base_length - 2.0 * tip_radius - 2.0 * kTipEdgeMargin; }
  [[nodiscard]] double min_d_f() const { return 2.0 * tip_radius + kTipGapMin; }
};

struct FingerSettings {
  std::vector<double> d_f = default_d_f();  // mm, the design space
  std::optional<double> d_f_max;           // mm; default: the largest d_f (SPEC §6)
  ParamSpace tip_depth{3.0};               // h_t, mm (§5.2); more than one value: a design parameter
  // Issue 17 §1's further design parameters (docs/design.md "The design space"); the defaults
  // are the paper's finger, so a job without them searches d_f alone, as before.
  ParamSpace offset{0.0};                  // mm, finger 1's tip row along y_g from finger 2's centre
  ParamSpace tips_1{1.0};                  // finger 1's tips: 1 (SPEC §2) or 2 (four contacts)
  ParamSpace d_1;                          // mm, finger 1's tip spacing when it has 2; empty: d_f
  double contact_tolerance = 0.1;          // τ, mm (§5.1)
  double point_cloud_radius = 0.5;         // r_pc, mm (SPEC §3)
  FingerShapeSettings shape;               // the printable finger (issue 6)
  template <class V>
  static void fields(V& v) {
    using S = FingerSettings;
    v("d_f", &S::d_f, {.unit = "mm", .doc = "mm, tip spacing of finger 2; a range or a list", .item = "spacing"});
    v("d_f_max", &S::d_f_max, {.unit = "mm", .doc = "mm, the standard grasp's spacing; null: the largest d_f"});
    v("tip_depth", &S::tip_depth, {.unit = "mm", .doc = "h_t, mm; a value, a range or a list", .item = "depth"});
    v("offset", &S::offset,
      {.unit = "mm", .doc = "mm, finger 1's tips along the tip row from finger 2's centre; a value, a range or a list",
       .item = "offset"});
    v("tips_1", &S::tips_1, {.doc = "finger 1's tips: 1 (three contacts) or 2 (four); a value or a list", .item = "count"});
    v("d_1", &S::d_1,
      {.unit = "mm", .doc = "mm, finger 1's tip spacing when it has two tips; null: as d_f", .item = "spacing"});
    v("contact_tolerance", &S::contact_tolerance, {.unit = "mm", .doc = "tau, mm"});
    v("point_cloud_radius", &S::point_cloud_radius, {.unit = "mm", .doc = "r_pc, mm (point-cloud parts)"});
    v("shape", &S::shape, {.doc = "the printable finger (docs/fingers.md)", .inline_in_file = true});
  }
  [[nodiscard]] static std::vector<double> default_d_f();  // 5, 7, …, 33
  [[nodiscard]] double effective_d_f_max() const;
  // True when the job searches more than SPEC §2's d_f: a parameter other than d_f has more than
  // one value or is not the paper's (offset 0, one tip on finger 1).
  [[nodiscard]] bool beyond_d_f() const;
  void validate(const std::string& field) const;
};

// The hand (SPEC §4 item 4, §11.1).
struct GripperSettings {
  // mm. Under `paper` the stroke check is off unless one is given; under `physical` an unset
  // bound is the Franka Hand's stroke, 0 … 80 mm.
  std::optional<double> opening_min;
  std::optional<double> opening_max;
  double force = 70.0;                     // N per finger, the continuous grip force (§11.1)
  static constexpr double kPhysicalOpeningMin = 0.0, kPhysicalOpeningMax = 80.0;
  // The robot model's hand (issue 18 §3, docs/robot-export.md): finger.mount franka uses the Franka
  // Hand's published values; finger.mount flat this generic two-finger hand, a box body whose
  // fingers slide across its underside. The finger density is for both.
  struct Hand {
    double mass = 500.0;            // g, the hand body without the fingers
    double length = 140.0;          // mm, the body along the closing axis
    double width = 60.0;            // mm, the body along the tip row
    double height = 60.0;           // mm, from the flange (the hand frame) down to the fingers' mount datum
    double finger_speed = 100.0;    // mm/s, each finger's velocity limit
    double finger_density = 1.24;   // g/cm³, the printed fingers' material (PLA): their masses and inertias
    template <class V>
    static void fields(V& v) {
      using S = Hand;
      v("mass", &S::mass, {.unit = "g", .doc = "g, the flat mount's hand body without the fingers"});
      v("length", &S::length, {.unit = "mm", .doc = "mm, the flat mount's hand body along the closing axis"});
      v("width", &S::width, {.unit = "mm", .doc = "mm, the flat mount's hand body along the tip row"});
      v("height", &S::height, {.unit = "mm", .doc = "mm, the flat mount's flange (hand frame) to the finger datum"});
      v("finger_speed", &S::finger_speed, {.unit = "mm/s", .doc = "mm/s, the flat mount's finger velocity limit"});
      v("finger_density", &S::finger_density, {.unit = "g/cm3", .doc = "g/cm3, the printed fingers (both mounts)"});
    }
    bool operator==(const Hand&) const = default;
    void validate(const std::string& field) const;
  } hand;
  template <class V>
  static void fields(V& v) {
    using S = GripperSettings;
    v("force", &S::force, {.unit = "N per finger", .doc = "N per finger, the continuous grip force"});
    v("opening.min", &S::opening_min, {.unit = "mm", .doc = "mm; null: 0 under physical, no check under paper"});
    v("opening.max", &S::opening_max, {.unit = "mm", .doc = "mm; null: 80 under physical, no check under paper"});
    v("hand", &S::hand, {.doc = "the robot model's hand (docs/robot-export.md)", .null_is_default = true});
  }
  [[nodiscard]] std::optional<double> effective_opening_min(Method m) const {
    return m == Method::physical ? std::optional<double>(opening_min.value_or(kPhysicalOpeningMin)) : opening_min;
  }
  [[nodiscard]] std::optional<double> effective_opening_max(Method m) const {
    return m == Method::physical ? std::optional<double>(opening_max.value_or(kPhysicalOpeningMax)) : opening_max;
  }
  void validate(const std::string& field) const;
};

// Q_hold's weight under physical when the job leaves quality.weights.hold unset: set by the
// rank agreement of docs/validation.md ("The defaults this sets", SPEC §11.5).
inline constexpr double kPhysicalHoldWeight = 0.5;

struct QualityWeights {
  double fc = 0.25, com = 0.25, r = 0.25, v = 0.25;
  // Of Q_hold (SPEC §11.3, method physical only; 0 under paper). Unset: the method's default,
  // under physical kPhysicalHoldWeight with the other four scaled by 1 − kPhysicalHoldWeight
  // (their sum stays 1); under paper 0. Given, the five must sum to 1 (never rescaled).
  std::optional<double> hold;
  template <class V>
  static void fields(V& v) {
    using S = QualityWeights;
    v("fc", &S::fc, {.unit = "weight", .doc = "of Q_fc"});
    v("com", &S::com, {.unit = "weight", .doc = "of Q_com"});
    v("r", &S::r, {.unit = "weight", .doc = "of Q_r"});
    v("v", &S::v, {.unit = "weight", .doc = "of Q_v"});
    v("hold", &S::hold,
      {.unit = "weight", .doc = "of Q_hold (method physical; 0 under paper); null: 0.5 under physical, the others x 0.5"});
  }
  // ≥ 0 and summing to 1 within 1e-9 (SPEC §6, §11.3): the four when hold is unset, the five
  // when it is given; InputError naming the weights otherwise.
  void validate(const std::string& field) const;
  // The weights in force under method m: hold set (see above). What Q_net, the run's key,
  // result.json's settings and the report use.
  [[nodiscard]] QualityWeights effective(Method m) const {
    if (hold) return *this;
    QualityWeights w = *this;
    const double h = m == Method::physical ? kPhysicalHoldWeight : 0.0;
    if (h > 0) {
      for (double* x : {&w.fc, &w.com, &w.r, &w.v}) *x *= 1.0 - h;
    }
    w.hold = h;
    return w;
  }
};

// The hold check (SPEC §11.3, method physical): the test load the grip must hold besides the
// part's weight, at the load point (the part's point horizontally farthest from the contacts).
struct HoldSettings {
  double load = 5.0;  // N along −z (the paper's §6.6 weight)
  template <class V>
  static void fields(V& v) {
    using S = HoldSettings;
    v("load", &S::load, {.unit = "N", .doc = "N along -z at the load point, besides the weight (method physical)"});
  }
  void validate(const std::string& field) const;
};

struct RobustnessSettings {
  int samples = 10;             // k
  double sigma_theta = 0.05;    // rad
  double sigma_y = 0.5;         // mm
  double alpha = 0.4;           // Q_fc threshold
  // SPEC §11.4: a perturbed pose counts only if it also passes checks 1, 2, 3 (paper) or 11.2
  // (physical) and 4 there. Unset: the method's default, on under physical, off under paper.
  std::optional<bool> contact_check;
  template <class V>
  static void fields(V& v) {
    using S = RobustnessSettings;
    v("samples", &S::samples, {.doc = "k, perturbed poses per grasp", .min = 1, .max = 100000});
    v("sigma_theta", &S::sigma_theta, {.unit = "rad", .doc = "rad"});
    v("sigma_y", &S::sigma_y, {.unit = "mm", .doc = "mm"});
    v("alpha", &S::alpha, {.unit = "threshold", .doc = "the Q_fc threshold"});
    v("contact_check", &S::contact_check,
      {.doc = "a perturbed pose must also pass the contact, finger and stroke checks (SPEC §11.4); "
              "null: true under physical, false under paper"});
  }
  [[nodiscard]] bool effective_contact_check(Method m) const { return contact_check.value_or(m == Method::physical); }
  void validate(const std::string& field) const;
};

struct QualitySettings {
  QualityWeights weights;
  RobustnessSettings robustness;
  std::uint64_t seed = 0;
  double gravity = 9.81;        // m/s², for M_G (SPEC §8)
  template <class V>
  static void fields(V& v) {
    using S = QualitySettings;
    v("weights", &S::weights, {.doc = ">= 0, summing to 1"});
    v("robustness", &S::robustness, {.doc = "Q_r (SPEC §6)"});
    v("seed", &S::seed, {.doc = "the Q_r stream's seed, a whole number >= 0"});
    v("gravity", &S::gravity, {.unit = "m/s²", .doc = "m/s^2, for M_G"});
  }
  void validate(const std::string& field) const;
};

struct BaselineSettings {
  int cone_edges = 8;                      // m (SPEC §8)
  std::optional<double> torque_scale;      // ρ, mm; default each part's standard-grasp radius
  template <class V>
  static void fields(V& v) {
    using S = BaselineSettings;
    v("cone_edges", &S::cone_edges, {.doc = "m, friction cone edges", .min = 3, .max = 64});
    v("torque_scale", &S::torque_scale, {.unit = "mm", .doc = "mm; null: each part's standard-grasp radius"});
  }
  void validate(const std::string& field) const;
};

// How the design space is searched (issue 17 §3, docs/design.md "The optimiser"): `grid` evaluates
// every design of finger's keys (SPEC §2, §7); `nlopt` searches each parameter given more than one
// value continuously between its smallest and largest value, with NLopt's derivative-free global
// algorithm and then a local polish, finger 1's tip counts enumerated outside it, evaluating at
// most max_evaluations designs.
inline constexpr const char* kOptimiserMethods[] = {"grid", "nlopt"};
inline constexpr const char* kOptimiserAlgorithms[] = {"direct_l", "crs2", "esch"};
inline constexpr const char* kOptimiserPolishes[] = {"bobyqa", "neldermead", "none"};
struct OptimiserSettings {
  std::string method = "grid";
  std::string algorithm = "direct_l";
  std::string polish = "bobyqa";
  int max_evaluations = 400;     // designs evaluated (nlopt), over all of finger 1's tip counts
  // nlopt: each proposed value moved to the parameter's nearest listed value (the grid's designs,
  // whose rows a grid run stored); false: to the nearest 0.01 mm anywhere in the range. Unset: true.
  std::optional<bool> on_steps;
  std::uint64_t seed = 0;        // the stochastic algorithms' (crs2, esch) stream
  template <class V>
  static void fields(V& v) {
    using S = OptimiserSettings;
    v("method", &S::method, {.doc = "grid | nlopt: every design, or NLopt over the parameters' ranges",
                             .choices = kOptimiserMethods});
    v("algorithm", &S::algorithm, {.doc = "nlopt's global algorithm: direct_l | crs2 | esch",
                                   .choices = kOptimiserAlgorithms});
    v("polish", &S::polish, {.doc = "nlopt's local polish of the global best: bobyqa | neldermead | none",
                             .choices = kOptimiserPolishes});
    v("max_evaluations", &S::max_evaluations,
      {.doc = "nlopt: the designs evaluated at most, over all of finger 1's tip counts", .min = 1, .max = 1000000});
    v("on_steps", &S::on_steps,
      {.doc = "nlopt: designs on the ranges' steps (the grid's designs); false: anywhere, to 0.01 mm; null: true"});
    v("seed", &S::seed, {.doc = "nlopt: the seed of crs2's and esch's random stream, a whole number >= 0"});
  }
  [[nodiscard]] bool nlopt() const { return method == "nlopt"; }
  [[nodiscard]] bool effective_on_steps() const { return on_steps.value_or(true); }
  void validate(const std::string& field) const;
};

}  // namespace fingerforge
