// The simulator checked against closed forms (issue 15 §1, docs/validation.md "The simulator
// against closed forms"): each threshold is bracketed by bisection over short trials and
// compared with its hand calculation within 10 %; the measured figures are in the test's
// output and its properties (RecordProperty). Trials are short (a 5 mm approach, 20 mm lifts,
// no carry, hand accelerations of 0.1 m/s²): 0.2–2 s each.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/sim/grip_force.hpp"
#include "fingerforge/sim/trial.hpp"
#include "sim/sim_fixtures.hpp"

namespace fingerforge::sim {
namespace {

using test::box_mesh;
using test::sim_part_of;

constexpr double kG = 9.81;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A short trial: no carry, a slow short lift (0.1 m/s², so the lift adds 1 % to g), no load.
TrialSettings short_trial() {
  TrialSettings ts;
  ts.cycles = 1;
  ts.lift = 20.0;
  ts.carry = 0.0;
  ts.max_acceleration = 0.1;
  ts.approach_height = 5.0;
  ts.release_time = 0.1;
  ts.load = 0.0;
  ts.load_time = 0.5;
  return ts;
}

// The bracket [lo, hi] of the value where `pred` turns true, after `steps` halvings of
// [lo, hi] (least_true of sim/grip_force.hpp, the grip-force search's own bracket); `pred` must
// differ at the two ends (checked).
struct Bracket {
  double lo = 0, hi = 0;
  int trials = 0;
  [[nodiscard]] double mid() const { return 0.5 * (lo + hi); }
};
ThresholdSearch halvings(double lo, double hi, int steps) {
  ThresholdSearch s;
  s.min = lo;
  s.max = hi;
  s.tolerance = (hi - lo) / std::ldexp(1.0, steps);
  return s;
}
Bracket bracket_of(const ThresholdSearch& s, const ThresholdResult& r) {
  EXPECT_TRUE(r.least && r.below) << "the bracket [" << s.min << ", " << s.max << "] does not hold the threshold";
  return {r.below.value_or(s.min), r.least.value_or(s.max), static_cast<int>(r.tries.size())};
}
Bracket bisect(double lo, double hi, int steps, const std::function<bool(double)>& pred) {
  const ThresholdSearch s = halvings(lo, hi, steps);
  return bracket_of(s, least_true(s, pred));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// SPEC §2's three contacts at d_f = 25 mm; the box across its 40 mm, through its middle.
FingerShape three_tips() { return with_three_contacts(FingerShape{}, 25.0); }

// 1. A box squeezed at F by three tips (finger 1's one at F, finger 2's two at F/2 each) has
// 2µF of friction against its weight m·g: it lifts when 2µF > m·g and slips when 2µF < m·g.
TEST(SimClosedForm, BoxLiftsAtTheGripForceWhereTwoMuFIsItsWeight) {
  const double mass_g = 200, mu = 0.05;
  const FingerShape f = three_tips();
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), mass_g, mu, 15.0, f);
  const TrialSettings ts = short_trial();
  const double expected = mass_g * 1e-3 * kG / (2 * mu);  // 19.62 N
  const auto t0 = std::chrono::steady_clock::now();
  // The least holding force of the validation (validate --find-grip-force), over these short trials.
  const ThresholdSearch s = halvings(0.5 * expected, 2 * expected, 7);
  const GripForceResult g = least_holding_force(part, f, PhysicsSettings{}, {0.0, 0.0}, Vec3::Zero(), ts, s);
  for (const GripForceTry& t : g.tries) {
    EXPECT_EQ(t.result.tip_contacts, 3) << t.force << " N";
    std::printf("  grip %.3f N: %s (slip %.3f mm)\n", t.force, t.result.success ? "lifts" : "slips", t.result.max.slip_mm);
  }
  ThresholdResult tr;
  tr.least = g.least;
  tr.below = g.below;
  tr.tries.resize(g.tries.size());
  const Bracket b = bracket_of(s, tr);
  const double ratio = b.mid() / expected;
  const std::string msg = "lift threshold " + fmt("%.2f", b.lo) + "–" + fmt("%.2f", b.hi) + " N against m·g/(2µ) = " +
                          fmt("%.2f", expected) + " N: ratio " + fmt("%.3f", ratio) + " (" + std::to_string(b.trials) +
                          " trials, " + fmt("%.1f", seconds_since(t0)) + " s)";
  std::printf("%s\n", msg.c_str());
  RecordProperty("lift_threshold_N", fmt("%.3f", b.mid()));
  RecordProperty("lift_closed_form_N", fmt("%.3f", expected));
  EXPECT_NEAR(ratio, 1.0, 0.10) << msg;
}

// 2. Three contacts turn under a load L at lever arm r about the gripping axis once L·r exceeds
// the friction moment. Point contacts: µ·F·d_f/2 from finger 2's two tips (each µ·F/2 at d_f/2;
// finger 1's tip lies on the axis). With torsional friction τ each contact's sliding force f_t and
// twist m share one elliptic cone, (f_t/µ)² + (m/τ)² ≤ N² (MuJoCo's condim 4): turning about the
// axis, finger 2's tips slide d_f/2·ω and twist ω, and resist N·√((µ·d_f/2)² + τ²) each; finger
// 1's tip carries the vertical load V = m·g + L without sliding and twists τ·F·√(1 − (V/µF)²).
// (Adding τ·F·2 to µ·F·d_f/2 instead, as if twist came free with sliding, overstates it: the
// figure is printed.) A light plate (30 g, 40 × 160 mm) and a 2 N load 75 mm out keep V small
// next to the cones (2.3 N of finger 1's 12 N at 20 N). The same threshold from the hold LP of
// SPEC §11.3 (grasp::HoldSolver) on the three contacts the trial made (at the apexes it measured),
// with the tips' torsion and 64 cone edges (within 0.1 % of the Coulomb cone MuJoCo's elliptic
// one is), the plate's weight and the load at its point.
struct TurnCase {
  double mass_g = 30, mu = 0.6, load = 2.0, r = 75.0;
  FingerShape f = three_tips();
  SimPart part = sim_part_of("plate", box_mesh(40, 160, 20), mass_g, mu, 15.0, f);
  Vec3 load_point() const { return Vec3(0, r, part.z_c); }
  TrialSettings trial(double load_time = 0.5) const {
    TrialSettings ts = short_trial();
    ts.cycles = 0;
    ts.load = load;
    ts.load_time = load_time;
    return ts;
  }
  // Holds at grip force F with the tips' torsion τ (mm).
  TrialResult run(double force, double torsion, double load_time = 0.5) const {
    PhysicsSettings ph;
    ph.grip_force = force;
    ph.tip_torsion = torsion;
    return run_trial(SimModel(part, f, ph), {0.0, 0.0}, load_point(), trial(load_time));
  }
  // The threshold force of the hand formula, twist added to sliding.
  double additive(double torsion) const { return load * r / (mu * f.d_f / 2 + 2 * torsion); }
  // … and with each contact's elliptic cone (above): L·r = F·√((µ·d_f/2)² + τ²) + τ·F·√(1 − (V/µF)²).
  double hand(double torsion) const {
    const double v = mass_g * 1e-3 * kG + load;
    double force = additive(torsion);
    for (int i = 0; i < 50; ++i) {
      const double rho = std::min(1.0, v / (mu * force));
      force = load * r / (std::hypot(mu * f.d_f / 2, torsion) + torsion * std::sqrt(1 - rho * rho));
    }
    return force;
  }
};

TEST(SimClosedForm, ThreeContactsTurnWhereTheLoadsMomentExceedsTheFrictionMoment) {
  const TurnCase c;
  const double derived = tip_torsion_mm(c.part, c.f, PhysicsSettings{});
  EXPECT_NEAR(derived, 0.6 * 4.0 / 4, 1e-12);  // µ·L/4 with the whole 4 mm tip on the 20 mm wall
  for (const double torsion : {0.0, derived}) {
    const double expected = c.hand(torsion);
    const auto t0 = std::chrono::steady_clock::now();
    std::array<double, 2> apex{};
    const Bracket b = bisect(0.5 * expected, 2 * expected, 7, [&](double force) {
      const TrialResult r = c.run(force, torsion);
      EXPECT_EQ(r.tip_contacts, 3) << force << " N";
      apex = r.apex_s;
      std::printf("  torsion %.2f mm, grip %.3f N: %s (load %.3f mm, %.3f deg; last %.2f s %.4f deg)\n", torsion, force,
                  r.success ? "holds" : "turns", r.load.slip_mm, r.load.rotation_deg, c.trial().rest_window,
                  r.rest_motion.rotation_deg);
      return r.success;
    });
    const double ratio = b.mid() / expected;
    const std::string msg = "torsion " + fmt("%.2f", torsion) + " mm: turning threshold " + fmt("%.2f", b.lo) + "–" +
                            fmt("%.2f", b.hi) + " N against the hand formula's " + fmt("%.2f", expected) +
                            " N: ratio " + fmt("%.3f", ratio) + " (twist added to sliding, L·r/(µ·d_f/2 + 2τ) = " +
                            fmt("%.2f", c.additive(torsion)) + " N: ratio " + fmt("%.3f", b.mid() / c.additive(torsion)) +
                            "; " + std::to_string(b.trials) + " trials, " + fmt("%.1f", seconds_since(t0)) + " s)";
    std::printf("%s\n", msg.c_str());
    RecordProperty(torsion > 0 ? "turn_threshold_torsion_N" : "turn_threshold_point_N", fmt("%.3f", b.mid()));
    RecordProperty(torsion > 0 ? "turn_closed_form_torsion_N" : "turn_closed_form_point_N", fmt("%.3f", expected));
    EXPECT_NEAR(ratio, 1.0, 0.10) << msg;

    // The least force at which the plate comes to rest (TrialResult::at_rest): just above the
    // friction limit the plate still turns ~1.4° in the load's last 0.5 s, inside the 2° of the
    // success criterion over this short load but not at rest, so this threshold lies above the
    // one of success, by MuJoCo's creep near the cone's limit.
    const Bracket rest = bisect(0.5 * expected, 2 * expected, 7, [&](double force) {
      const TrialResult r = c.run(force, torsion);
      if (r.at_rest) {
        EXPECT_TRUE(r.success) << force << " N: at rest but not held";
      }
      return r.at_rest;
    });
    const std::string rest_msg = "torsion " + fmt("%.2f", torsion) + " mm: resting threshold " + fmt("%.2f", rest.lo) +
                                 "–" + fmt("%.2f", rest.hi) + " N against the hand formula's " + fmt("%.2f", expected) +
                                 " N: ratio " + fmt("%.3f", rest.mid() / expected);
    std::printf("%s\n", rest_msg.c_str());
    RecordProperty(torsion > 0 ? "rest_threshold_torsion_N" : "rest_threshold_point_N", fmt("%.3f", rest.mid()));
    EXPECT_GE(rest.mid(), b.lo) << rest_msg;
    EXPECT_NEAR(rest.mid() / expected, 1.0, 0.25) << rest_msg;

    // The hold LP on the contacts the trial made.
    const double z = c.part.z_c, h = c.f.d_f / 2;
    grasp::HoldRequest req;
    req.x_g = Vec3::UnitX();
    req.mu = c.mu;
    req.cone_edges = 64;
    req.contacts = {grasp::HoldContact{Contact{Vec3(apex[0], 0, z), Vec3::UnitX()}, 1, torsion},
                    grasp::HoldContact{Contact{Vec3(apex[1], h, z), -Vec3::UnitX()}, 2, torsion},
                    grasp::HoldContact{Contact{Vec3(apex[1], -h, z), -Vec3::UnitX()}, 2, torsion}};
    req.external = grasp::weight_and_load(c.mass_g, kG, c.load, c.load_point());
    grasp::HoldResult hold;
    ASSERT_EQ(grasp::make_hold_solver()->solve(req, hold), grasp::LpStatus::optimal);
    const double lp_ratio = b.mid() / hold.f_req;
    const std::string lp_msg = "torsion " + fmt("%.2f", torsion) + " mm: the hold LP's F_req = " +
                               fmt("%.2f", hold.f_req) + " N against the simulated " + fmt("%.2f", b.mid()) +
                               " N: ratio " + fmt("%.3f", lp_ratio);
    std::printf("%s\n", lp_msg.c_str());
    RecordProperty(torsion > 0 ? "turn_hold_lp_torsion_N" : "turn_hold_lp_point_N", fmt("%.3f", hold.f_req));
    EXPECT_NEAR(lp_ratio, 1.0, 0.10) << lp_msg;
  }
}

// 3. Two contacts on one line (finger 1's tip and one of finger 2's; the other misses the
// 20 mm-wide box) resist a turn about that line by torsional friction alone: τ·F at each, 2·τ·F
// in all, with τ = µ·L/4 = 0.6 mm here. The twisting load L acts 60 mm beside the line; its
// vertical share is tiny next to the cones (0.8 N per contact against µ·F = 42 N at 70 N).
TEST(SimClosedForm, TwoContactsResistTurningAboutTheirLineWithTheTorsionalFriction) {
  FingerShape f;
  f.tips = {std::vector<Tip>{Tip{0.0, 3.0}}, std::vector<Tip>{Tip{0.0, 3.0}, Tip{20.0, 3.0}}};
  const double mu = 0.6, r = 60.0;
  const SimPart part = sim_part_of("narrow box", box_mesh(40, 20, 20), 20, mu, 15.0, f);
  const PhysicsSettings ph;  // the default: 70 N and the derived torsion
  const double torsion = tip_torsion_mm(part, f, ph);
  EXPECT_NEAR(torsion, mu * f.tip_height / 4, 1e-12);
  const double expected = 2 * torsion * ph.grip_force;  // N·mm
  TrialSettings ts = short_trial();
  ts.cycles = 0;
  const SimModel model(part, f, ph);
  const auto t0 = std::chrono::steady_clock::now();
  const Bracket b = bisect(0.3 * expected, 3 * expected, 7, [&](double moment) {
    TrialSettings t = ts;
    t.load = moment / r;
    const TrialResult res = run_trial(model, {0.0, 0.0}, Vec3(0, r, part.z_c), t);
    EXPECT_EQ(res.tip_contacts, 2) << moment << " N·mm";
    std::printf("  twist %.3f N·mm: %s (%.3f deg)\n", moment, res.success ? "holds" : "turns", res.load.rotation_deg);
    return !res.success;  // the least twist that turns it
  });
  const double ratio = b.mid() / expected;
  const std::string msg = "two contacts at " + fmt("%.0f", ph.grip_force) + " N resist " + fmt("%.2f", b.lo) + "–" +
                          fmt("%.2f", b.hi) + " N·mm of twist against 2·τ·F = " + fmt("%.2f", expected) +
                          " N·mm (τ = " + fmt("%.3f", torsion) + " mm): ratio " + fmt("%.3f", ratio) + " (" +
                          std::to_string(b.trials) + " trials, " + fmt("%.1f", seconds_since(t0)) + " s)";
  std::printf("%s\n", msg.c_str());
  RecordProperty("twist_threshold_Nmm", fmt("%.3f", b.mid()));
  RecordProperty("twist_closed_form_Nmm", fmt("%.3f", expected));
  EXPECT_NEAR(ratio, 1.0, 0.10) << msg;

  // Without torsion (point contacts, condim 3) the same grasp turns under a tenth of it.
  PhysicsSettings point = ph;
  point.tip_torsion = 0.0;
  TrialSettings t = ts;
  t.load = 0.1 * expected / r;
  const TrialResult res = run_trial(SimModel(part, f, point), {0.0, 0.0}, Vec3(0, r, part.z_c), t);
  EXPECT_FALSE(res.success) << "point contacts held " << 0.1 * expected << " N·mm of twist";
  EXPECT_EQ(res.failed_phase, "load");
}

// Torsion 0 is the model before issue 15 bit for bit: the box of SimTrial.BoxSquareGraspHolds at
// 20 N and 0.5 ms (five cycles and the 5 N at its corner) gives the figures that build gave
// (MuJoCo 2.2.2, recorded before torsion was added).
TEST(SimClosedForm, ZeroTorsionReproducesThePointContactModelBitForBit) {
  const FingerShape f = three_tips();
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), 100, 0.6, 15.0, f);
  PhysicsSettings ph;
  ph.grip_force = 20.0;
  ph.tip_torsion = 0.0;
  ph.timestep = 5e-4;      // that build's default,
  ph.held_step_factor = 1;  // in every phase
  const SimModel model(part, f, ph);
  EXPECT_EQ(model.mjcf().find("condim=\"4\""), std::string::npos);
  const Jaw jaw = jaw_of(model, {0.0, 0.0}, 5.0);
  const LoadPoint lp = farthest_point(part.mesh_O, {Vec3(jaw.s1, 0, 0), Vec3(jaw.s2, 12.5, 0), Vec3(jaw.s3, -12.5, 0)});
  const TrialResult r = run_trial(model, {0.0, 0.0}, lp.p_O, TrialSettings{});
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.steps, 45549);
  EXPECT_EQ(r.max.slip_mm, 0x1.40714fe94da34p-4);
  EXPECT_EQ(r.max.rotation_deg, 0x1.ba17efd446736p-9);
  EXPECT_EQ(r.load.slip_mm, 0x1.c26dfb0809a11p-11);
  EXPECT_EQ(r.load.rotation_deg, 0x1.ba17efd446736p-9);
  EXPECT_EQ(r.apex_s[0], -0x1.3f21a738e3afp+4);
  EXPECT_EQ(r.apex_s[1], 0x1.3fb544a6ba565p+4);
  EXPECT_EQ(r.penetration_mm, 0x1.3113a9def527ep-4);
  EXPECT_EQ(r.grip_shift_mm, 0x1.6c93e3caee5c1p-9);
  EXPECT_EQ(r.grip_turn_deg, 0x1.58ba0c60fc7acp-12);
  // With the derived torsion the tips are condim 4 with friction [µ, µ·L/4, 0] (m).
  const SimModel soft(part, f, PhysicsSettings{});
  EXPECT_NE(soft.mjcf().find("condim=\"4\" friction=\"0.6 0.0006 0\""), std::string::npos);
}

// 5. Creep: a held box's drift in the hand during the load hold grows slowly (MuJoCo's soft
// friction), and the verdict does not depend on how long the load is held: the same at 2 s and
// 8 s, for the box at 20 and 70 N and for the plate of test 2 at 1.15 × its threshold.
TEST(SimClosedForm, CreepIsSmallAndTheVerdictDoesNotDependOnTheHoldTime) {
  const FingerShape f = three_tips();
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), 100, 0.6, 15.0, f);
  TrialSettings ts = short_trial();
  ts.cycles = 0;
  ts.load = 5.0;
  for (const double force : {20.0, 70.0}) {
    PhysicsSettings ph;
    ph.grip_force = force;
    const SimModel model(part, f, ph);
    TrialResult at[2];
    for (int i = 0; i < 2; ++i) {
      TrialSettings t = ts;
      t.load_time = i == 0 ? 2.0 : 8.0;
      at[i] = run_trial(model, {0.0, 0.0}, Vec3(20, 15, 10), t);
    }
    const double slip_rate = (at[1].load.slip_mm - at[0].load.slip_mm) / 6.0 * 1e3;   // µm/s
    const double turn_rate = (at[1].load.rotation_deg - at[0].load.rotation_deg) / 6.0;  // °/s
    const std::string msg = "box at " + fmt("%.0f", force) + " N, 5 N at its corner: slip " +
                            fmt("%.4f", at[0].load.slip_mm) + " mm after 2 s, " + fmt("%.4f", at[1].load.slip_mm) +
                            " mm after 8 s: creep " + fmt("%.2f", slip_rate) + " µm/s, " + fmt("%.5f", turn_rate) +
                            " °/s";
    std::printf("%s\n", msg.c_str());
    RecordProperty(force < 50 ? "creep_20N_um_per_s" : "creep_70N_um_per_s", fmt("%.3f", slip_rate));
    EXPECT_TRUE(at[0].success) << msg;
    EXPECT_EQ(at[0].success, at[1].success) << msg;
    EXPECT_LT(slip_rate, 10.0) << msg;  // 8 s of it would be 0.08 mm, 4 % of the slip limit
  }
  const TurnCase c;
  const double torsion = tip_torsion_mm(c.part, c.f, PhysicsSettings{});
  const double force = 1.15 * c.hand(torsion);
  const TrialResult a = c.run(force, torsion, 2.0), b = c.run(force, torsion, 8.0);
  const std::string msg = "plate at " + fmt("%.2f", force) + " N (1.15 × its threshold): rotation " +
                          fmt("%.4f", a.load.rotation_deg) + "° after 2 s, " + fmt("%.4f", b.load.rotation_deg) +
                          "° after 8 s: " + fmt("%.5f", (b.load.rotation_deg - a.load.rotation_deg) / 6) + " °/s";
  std::printf("%s\n", msg.c_str());
  EXPECT_TRUE(a.success) << msg;
  EXPECT_EQ(a.success, b.success) << msg;
}

}  // namespace
}  // namespace fingerforge::sim
