// Trials on parts whose outcome is known (issue 8 item 5): a box grasped square across its
// faces holds; with µ too low for its weight at the grip force it slips; a grasp far from
// the COM rotates under the 5 N load; the same inputs give the same result.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/sim/trial.hpp"
#include "sim/sim_fixtures.hpp"

namespace fingerforge::sim {
namespace {

using test::box_mesh;
using test::sim_part_of;

FingerShape fingers_15() { return with_three_contacts(FingerShape{}, 15.0); }

// The hand calculations below are made at 20 N per finger: the default, set here so that they
// stay true if the default changes.
PhysicsSettings at_20_newtons() {
  PhysicsSettings ph;
  ph.grip_force = 20.0;
  return ph;
}

// 40 × 30 × 20 mm, grasped along x through its middle, 5 mm below the top.
SimPart box_part(double mass_g, double mu) {
  return sim_part_of("box", box_mesh(40, 30, 20), mass_g, mu, 15.0, fingers_15());
}

void print(const char* what, const TrialResult& r, double seconds) {
  std::printf("%s: success %d failed '%s' lost %d unstable %d slip %.4f mm rot %.4f deg load %.4f/%.4f contacts %d "
              "plate %d sim %.2f s wall %.2f s\n",
              what, r.success, r.failed_phase.c_str(), r.lost, r.unstable, r.max.slip_mm, r.max.rotation_deg,
              r.load.slip_mm, r.load.rotation_deg, r.tip_contacts, r.plate_contact, r.simulated_s, seconds);
}

TrialResult timed(const char* what, const SimModel& m, const GraspPose& pose, const Vec3& load, const TrialSettings& ts) {
  const auto t0 = std::chrono::steady_clock::now();
  TrialResult r = run_trial(m, pose, load, ts);
  print(what, r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

// Every figure of two trials equal, bit for bit.
void expect_same_trial(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.failed_phase, b.failed_phase);
  EXPECT_EQ(a.lost, b.lost);
  EXPECT_EQ(a.unstable, b.unstable);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.max.slip_mm, b.max.slip_mm);
  EXPECT_EQ(a.max.rotation_deg, b.max.rotation_deg);
  EXPECT_EQ(a.load.slip_mm, b.load.slip_mm);
  EXPECT_EQ(a.load.rotation_deg, b.load.rotation_deg);
  EXPECT_EQ(a.tip_contacts, b.tip_contacts);
  EXPECT_EQ(a.apex_s, b.apex_s);
  EXPECT_EQ(a.grip_shift_mm, b.grip_shift_mm);
  EXPECT_EQ(a.grip_turn_deg, b.grip_turn_deg);
  EXPECT_EQ(a.plate_contact, b.plate_contact);
  EXPECT_EQ(a.penetration_mm, b.penetration_mm);
}

// The box grasped across its 40 mm with d_f = 25 mm, the 5 N at the point farthest from the
// grasp triangle (a corner, 15 mm beside the gripping axis: 75 N·mm against the 150 N·mm that
// friction at finger 2's tips can resist about it).
TEST(SimTrial, BoxSquareGraspHolds) {
  const FingerShape f = with_three_contacts(FingerShape{}, 25.0);
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), 100, 0.6, 15.0, f);
  const SimModel model(part, f, at_20_newtons());
  const Jaw jaw = jaw_of(model, {0.0, 0.0}, 5.0);
  ASSERT_TRUE(jaw.contacts);
  const LoadPoint lp = farthest_point(part.mesh_O, {Vec3(jaw.s1, 0, 0), Vec3(jaw.s2, 12.5, 0), Vec3(jaw.s3, -12.5, 0)});
  EXPECT_NEAR(std::abs(lp.p_O.y()), 15.0, 1e-9);
  TrialSettings ts;  // the defaults: five cycles and the 5 N load
  const TrialResult r = timed("box", model, {0.0, 0.0}, lp.p_O, ts);
  EXPECT_TRUE(r.success) << r.failed_phase;
  EXPECT_EQ(r.tip_contacts, 3);
  EXPECT_LT(r.max.slip_mm, 0.5);
  EXPECT_LT(r.max.rotation_deg, 1.0);
  EXPECT_FALSE(r.plate_contact);
  EXPECT_NEAR(r.apex_s[0], jaw.s1, 0.15);
  EXPECT_NEAR(r.apex_s[1], jaw.s2, 0.15);
  ASSERT_EQ(r.cycles.size(), 5u);
  EXPECT_GT(r.simulated_s, 20.0);
  // Each contact names its tip: finger 1's one, and finger 2's at +12.5 and −12.5 mm along y_g
  // (its tip list's order), so every tip bears: the planned grasp is the one the trial made.
  EXPECT_EQ(r.held.finger_tips, (std::array<int, 2>{1, 2}));
  ASSERT_EQ(r.held.contacts.size(), 3u);
  for (const TrialContact& c : r.held.contacts) {
    ASSERT_GE(c.tip, 0);
    const double offset = f.finger_tips(c.finger)[static_cast<std::size_t>(c.tip)].offset;
    EXPECT_NEAR(c.p_O.y(), offset, 0.5) << "finger " << c.finger << " tip " << c.tip;
  }
  EXPECT_EQ(tips_bearing(r.held.contacts, r.held.finger_tips), (std::array<std::vector<bool>, 2>{{{true}, {true, true}}}));
  EXPECT_TRUE(every_tip_bears(r.held.contacts, r.held.finger_tips));
  // The solver's normal forces: each finger presses its 20 N on the square faces, finger 2's
  // split between its two tips (the load not yet on; the weight is carried by friction).
  const auto forces = tip_normal_forces(r.held.contacts, r.held.finger_tips);
  ASSERT_EQ(forces[0].size(), 1u);
  ASSERT_EQ(forces[1].size(), 2u);
  EXPECT_NEAR(forces[0][0], 20.0, 1.0);
  EXPECT_NEAR(forces[1][0] + forces[1][1], 20.0, 1.0);
  EXPECT_GT(std::min(forces[1][0], forces[1][1]), 2.0);
}

// A tip that has nothing to bear on is seen as such: at y_o = 10 mm finger 2's tip at +7.5 mm
// stands at 17.5 mm, beside the 30 mm box (its half-disc 1.5 mm clear of the y = 15 face), and
// only the tip at 2.5 mm and finger 1's touch. The close made a two-tip grasp of a three-tip
// plan: the case the study sets apart (docs/validation.md "The study").
TEST(SimTrial, ATipBesideThePartBearsNothing) {
  const FingerShape f = fingers_15();
  const SimModel model(box_part(100, 0.6), f, PhysicsSettings{});
  TrialSettings ts;
  ts.cycles = 1;
  const TrialResult r = timed("box, a tip beside it", model, {0.0, 10.0}, Vec3(20, 15, 10), ts);
  ASSERT_EQ(r.held.finger_tips, (std::array<int, 2>{1, 2}));
  ASSERT_FALSE(r.held.at.empty());
  std::array<std::vector<bool>, 2> expected{{{true}, {}}};
  for (const Tip& t : f.finger_tips(2)) expected[1].push_back(std::abs(10.0 + t.offset) < 15.0);
  ASSERT_EQ(std::count(expected[1].begin(), expected[1].end(), true), 1);
  EXPECT_EQ(tips_bearing(r.held.contacts, r.held.finger_tips), expected);
  EXPECT_FALSE(every_tip_bears(r.held.contacts, r.held.finger_tips));
  // A plate contact bears no tip, and a set without a finger's tips has none that bear.
  std::vector<TrialContact> plate_only{TrialContact{}};
  plate_only[0].finger = 2;
  plate_only[0].plate = true;
  EXPECT_EQ(tips_bearing(plate_only, r.held.finger_tips), (std::array<std::vector<bool>, 2>{{{false}, {false, false}}}));
  // Each tip's normal force is the sum over its contacts; a plate's counts for no tip.
  std::vector<TrialContact> two_on_one(3);
  two_on_one[0].finger = 2, two_on_one[0].tip = 1, two_on_one[0].normal_n = 4.0;
  two_on_one[1].finger = 2, two_on_one[1].tip = 1, two_on_one[1].normal_n = 2.5;
  two_on_one[2].finger = 1, two_on_one[2].plate = true, two_on_one[2].normal_n = 9.0;
  EXPECT_EQ(tip_normal_forces(two_on_one, {1, 2}), (std::array<std::vector<double>, 2>{{{0.0}, {0.0, 6.5}}}));
  EXPECT_FALSE(every_tip_bears(r.held.contacts, {0, 0}));
}

// MuJoCo's soft contacts are mass-normalised (its reference acceleration, not a force, follows
// the penetration): at the same 20 N and time constant a tip sinks 0.15 mm into a 30 g box, 0.074
// mm into a 100 g one and 0.044 mm into a 400 g one (the contact's effective mass is the part's
// in series with ~100 g of finger). So whether finger 2's second tip, 0.1 mm behind the first
// (SPEC's τ), bears depends on the part's mass: on the 30 g box both tips bear (3.4 N on the
// second) and it holds, on the 100 g box one bears nothing and the load turns it 2.3° (docs/
// validation.md "The tips' sink and the part's mass"). The box is turned by 0.004 rad, so finger 2's tips 25 mm apart stand 0.1 mm apart.
TEST(SimTrial, TheTipsSinkLessIntoAHeavierPartSoASecondTipBearsOnlyOnALightOne) {
  const FingerShape f = with_three_contacts(FingerShape{}, 25.0);
  TrialSettings ts;
  ts.cycles = 1;
  auto sink_of = [](const TrialResult& r) {
    double d = 0.0;
    for (const TrialContact& c : r.held.contacts) d = std::max(d, c.depth_mm);
    return d;
  };
  auto trial = [&](double mass_g, double theta) {
    const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), mass_g, 0.6, 15.0, f);  // the model keeps a reference
    const SimModel model(part, f, at_20_newtons());
    return timed("box, turned", model, {theta, 0.0}, Vec3(20, 0, 10), ts);
  };
  const TrialResult light = trial(30, 0.004), mid = trial(100, 0.004), heavy = trial(400, 0.0);
  const double s30 = sink_of(light), s100 = sink_of(mid), s400 = sink_of(heavy);
  std::printf("tip sink at 20 N: %.4f mm (30 g), %.4f mm (100 g), %.4f mm (400 g)\n", s30, s100, s400);
  EXPECT_NEAR(s100, 0.074, 0.01);
  // The tip stiffness the close's split takes (tip_stiffness_n_per_mm, fitted to these sinks):
  // 20 N over it is the sink measured here within 8 %.
  for (const auto& [mass, sink] : {std::pair{30.0, s30}, {100.0, s100}, {400.0, s400}}) {
    const double k = tip_stiffness_n_per_mm(at_20_newtons(), mass);
    std::printf("  %g g: tip stiffness %.1f N/mm, 20 N sinks %.4f mm (measured %.4f)\n", mass, k, 20 / k, sink);
    EXPECT_NEAR(20 / k, sink, 0.08 * sink) << mass << " g";
  }
  EXPECT_GT(s30 / s400, 2.5);
  EXPECT_LT(s30 / s400, 4.5);
  EXPECT_GT(s30 / s100, 1.5);
  EXPECT_EQ(tips_bearing(light.held.contacts, light.held.finger_tips), (std::array<std::vector<bool>, 2>{{{true}, {true, true}}}));
  const auto mid_bearing = tips_bearing(mid.held.contacts, mid.held.finger_tips);
  EXPECT_EQ(std::count(mid_bearing[1].begin(), mid_bearing[1].end(), true), 1);
  const auto forces = tip_normal_forces(light.held.contacts, light.held.finger_tips);
  EXPECT_GT(std::min(forces[1][0], forces[1][1]), 1.0);
  EXPECT_TRUE(every_tip_bears(heavy.held.contacts, heavy.held.finger_tips));
  EXPECT_TRUE(light.success) << light.failed_phase;
  EXPECT_FALSE(mid.success);
  EXPECT_TRUE(heavy.success) << heavy.failed_phase;
}

// A trial past its limits is still at rest when the part stops moving: the box held square (it
// moves micrometres) against limits of 1e-4 mm and 1e-4° fails them, but over the load's last
// 0.5 s it moves less than rest_slip and rest_rotation. The slippery box below is not at rest.
TEST(SimTrial, APartPastTheLimitsThatStopsMovingIsAtRest) {
  const SimPart part = box_part(100, 0.6);
  const SimModel model(part, fingers_15(), PhysicsSettings{});  // 70 N
  TrialSettings ts;
  ts.cycles = 1;
  const TrialResult loose = timed("box, default limits", model, {0.0, 0.0}, Vec3(20, 15, 10), ts);
  EXPECT_TRUE(loose.success) << loose.failed_phase;
  EXPECT_TRUE(loose.at_rest);
  ts.slip_limit = 1e-4;
  ts.rotation_limit = 1e-4;
  ts.lost_factor = 1e6;    // never stopped
  ts.settle_factor = 1e6;  // nor too far settled
  const TrialResult r = timed("box, 1e-4 limits", model, {0.0, 0.0}, Vec3(20, 15, 10), ts);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.at_rest) << "rest motion " << r.rest_motion.slip_mm << " mm, " << r.rest_motion.rotation_deg << " deg";
  EXPECT_LE(r.rest_motion.slip_mm, ts.rest_slip);
  EXPECT_LE(r.rest_motion.rotation_deg, ts.rest_rotation);
  // Bit for bit the same physics: the limits only judge it.
  EXPECT_EQ(r.rest_motion.slip_mm, loose.rest_motion.slip_mm);
  EXPECT_EQ(r.max.slip_mm, loose.max.slip_mm);
}

// 200 g, µ = 0.02: the friction the grip can give, µ·(20 N + 2 × 10 N) = 0.8 N, is less than
// the weight, 1.96 N, so the box slides down as soon as the hand lifts.
TEST(SimTrial, BoxWithTooLittleFrictionSlips) {
  const SimPart part = box_part(200, 0.02);
  const SimModel model(part, fingers_15(), at_20_newtons());
  TrialSettings ts;
  ts.cycles = 1;
  ts.load = 0;  // the weight alone
  const TrialResult r = timed("slippery box", model, {0.0, 0.0}, Vec3(20, 15, 10), ts);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failed_phase, "cycle 1 lift");
  EXPECT_GT(r.max.slip_mm, ts.slip_limit);
  EXPECT_EQ(r.tip_contacts, 3);  // it was gripped, and slipped
  EXPECT_FALSE(r.at_rest);

  // The same box at µ = 0.1 (4 N of friction) holds it: the slip above is the friction's doing.
  const SimModel grippy(box_part(200, 0.1), fingers_15(), at_20_newtons());
  const TrialResult ok = timed("box at mu 0.1", grippy, {0.0, 0.0}, Vec3(20, 15, 10), ts);
  EXPECT_TRUE(ok.success) << ok.failed_phase;
}

// A 20 × 200 × 20 mm bar (50 g) gripped across its width 80 mm from its middle, so that the
// COM is 80 mm outside the grasp triangle (lateral ±7.5 mm about the gripping axis). The
// grip carries the bar's own weight through the cycles, but the 5 N at the far end (180 mm
// from the gripping axis, 900 N·mm) exceeds what friction at finger 2's two tips can resist
// about that axis (µ·10 N·15 mm = 90 N·mm): the bar rotates in the grasp under the load.
TEST(SimTrial, LoadFarOutsideTheGraspTriangleRotatesThePart) {
  FingerShape f = fingers_15();
  const SimPart part = sim_part_of("bar", box_mesh(20, 200, 20), 50, 0.6, 15.0, f);
  const SimModel model(part, f, at_20_newtons());
  TrialSettings ts;
  ts.cycles = 1;
  const GraspPose pose{0.0, -80.0};
  const std::array<Vec3, 3> tri{Vec3(-10, -80, 5), Vec3(10, -72.5, 5), Vec3(10, -87.5, 5)};
  const LoadPoint lp = farthest_point(part.mesh_O, tri);
  EXPECT_NEAR(lp.p_O.y(), 100.0, 1e-9);  // the far end
  EXPECT_GT(lp.distance, 172.5);  // a far corner, beyond the triangle's far edge
  const TrialResult r = timed("bar", model, pose, lp.p_O, ts);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failed_phase, "load");
  EXPECT_GT(r.load.rotation_deg, ts.rotation_limit);
  ASSERT_EQ(r.cycles.size(), 1u);
  EXPECT_LT(r.cycles[0].rotation_deg, ts.rotation_limit);  // it held through the cycle
  EXPECT_LT(r.cycles[0].slip_mm, ts.slip_limit);

  // Without the load the same grasp holds.
  TrialSettings no_load = ts;
  no_load.load = 0;
  EXPECT_TRUE(timed("bar, no load", model, pose, lp.p_O, no_load).success);
}

// More grip force must not lose a part: the box of BoxSquareGraspHolds from 20 N to the
// Franka Hand's 140 N peak holds at every force, slips no more as the force rises, and its
// tips sink in more but boundedly (MuJoCo's soft contacts: 0.07 mm at 20 N, 0.3 mm at 140 N,
// less than proportional). Before the closing speed was a setting of its own, a 70 N grip
// closed 3.5 times faster than a 20 N one and knocked parts about on the table
// (docs/validation.md "Grip force"). At 8 N the friction at finger 2's tips resists
// µ·4 N·12.5 mm·2 = 60 N·mm about the gripping axis, less than the load's 75 N·mm: the box
// holds through the cycle and turns under the load.
TEST(SimTrial, BoxHoldsAtEveryGripForceWithBoundedTipDepth) {
  const FingerShape f = with_three_contacts(FingerShape{}, 25.0);
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), 100, 0.6, 15.0, f);
  TrialSettings ts;
  ts.cycles = 1;
  const Vec3 corner(20, 15, 10);
  double last_depth = 0.0, last_slip = 1e9, last_force = 0.0;
  for (double force : {20.0, 40.0, 70.0, 140.0}) {
    PhysicsSettings ph;
    ph.grip_force = force;
    const SimModel model(part, f, ph);
    const Jaw jaw = jaw_of(model, {0.0, 0.0}, ts.clearance);
    char what[32];
    std::snprintf(what, sizeof what, "box at %.0f N", force);
    const TrialResult r = timed(what, model, {0.0, 0.0}, corner, ts);
    std::printf("  tips %.4f mm deep, apexes %.4f / %.4f mm from the planned contacts, grip moved %.4f mm, %.4f deg\n",
                r.penetration_mm, r.apex_s[0] - jaw.s1, r.apex_s[1] - jaw.s2, r.grip_shift_mm, r.grip_turn_deg);
    EXPECT_TRUE(r.success) << force << " N: " << r.failed_phase;
    EXPECT_EQ(r.tip_contacts, 3) << force << " N";
    EXPECT_FALSE(r.plate_contact) << force << " N";
    EXPECT_GT(r.penetration_mm, last_depth) << force << " N";
    EXPECT_LT(r.penetration_mm, 0.4) << force << " N";  // below the tip radius and solimp's width
    if (last_force > 0) {
      EXPECT_LT(r.penetration_mm / force, last_depth / last_force) << force << " N";
    }
    EXPECT_LE(r.max.slip_mm, last_slip + 0.01) << force << " N";
    last_depth = r.penetration_mm;
    last_slip = r.max.slip_mm;
    last_force = force;
  }
  PhysicsSettings weak;
  weak.grip_force = 8.0;
  const TrialResult r = timed("box at 8 N", SimModel(part, f, weak), {0.0, 0.0}, corner, ts);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failed_phase, "load");
  ASSERT_EQ(r.cycles.size(), 1u);
  EXPECT_LT(r.cycles[0].slip_mm, ts.slip_limit);
  EXPECT_GT(r.load.rotation_deg, ts.rotation_limit);
}

// The fingers open symmetrically about the jaw's centre, as the Franka Hand's coupled fingers
// do, so both tips reach their contacts at the same moment. The part: the 40 × 30 × 20 mm box
// with a 2 mm bump on its +x face between finger 2's tips (|y| ≤ 5 mm, lower than the tips'
// 3 mm depth, so it never touches the finger). Opened to the band's extent on each side
// instead, finger 2 would start 2 mm farther out than finger 1, finger 1 would push the box
// across the table for 2 mm / (2 × 50 mm/s) = 20 ms, about 1 mm, until finger 2 came.
TEST(SimTrial, FingersOpenSymmetricallySoTheGripDoesNotPushThePart) {
  const FingerShape f = with_three_contacts(FingerShape{}, 25.0);
  const std::vector<Vec2> outline{{-20, -15}, {20, -15}, {20, -5}, {22, -5}, {22, 5}, {20, 5}, {20, 15}, {-20, 15}};
  const SimPart part = sim_part_of("bumped box", test::extrude_polygon(outline, 0, 20), 100, 0.6, 15.0, f);
  const SimModel model(part, f, at_20_newtons());
  TrialSettings ts;
  const Jaw jaw = jaw_of(model, {0.0, 0.0}, ts.clearance);
  ASSERT_TRUE(jaw.contacts);
  EXPECT_NEAR(jaw.s2 - jaw.s1, 40.0, 1e-9);
  EXPECT_NEAR(jaw.centre, 0.5 * (jaw.s1 + jaw.s2), 1e-12);
  EXPECT_NEAR(jaw.centre - jaw.open1, jaw.open2 - jaw.centre, 1e-12);
  EXPECT_NEAR(jaw.open2 - jaw.s2, 2.0 + ts.clearance, 1e-9);  // the bump's 2 mm, then the clearance
  ts.cycles = 1;
  ts.load = 0;
  const TrialResult r = timed("bumped box", model, {0.0, 0.0}, Vec3::Zero(), ts);
  std::printf("  the grip moved the box %.4f mm and turned it %.4f deg\n", r.grip_shift_mm, r.grip_turn_deg);
  EXPECT_TRUE(r.success) << r.failed_phase;
  EXPECT_EQ(r.tip_contacts, 3);
  EXPECT_FALSE(r.plate_contact);
  EXPECT_LT(r.grip_shift_mm, 0.1);
  EXPECT_LT(r.grip_turn_deg, 0.1);
}

// A scanned part's walls (a vertex row every 0.27 mm, leaning in by 1e-4 so that no two slabs
// merge) on the 40 × 30 × 20 box: the tips' slab gives the tips the contact plane's section,
// so each tip makes one side contact (normal horizontal) and the box holds at 70 N. Cut at the
// rows (tip_slab false), slab boundaries lay inside the tips' heights: on the YCB wood block
// their contacts had vertical normals (up to 298 N) and the block was lost in every lift
// (docs/validation.md "Collision geometry").
TEST(SimTrial, ScanLikeWallRowsGiveTheTipsOnlySideContacts) {
  const FingerShape f = fingers_15();
  const SimPart part = sim_part_of("rows", test::layered_box_mesh(40, 30, test::scan_like_levels(20), 1e-4), 100.0,
                                   0.6, 15.0, f);
  TrialSettings ts;
  ts.cycles = 1;
  const SimModel model(part, f, PhysicsSettings{});
  const TrialResult r = timed("scan-like rows, tips' slab", model, {0.0, 0.0}, Vec3(20, 15, 10), ts);
  EXPECT_TRUE(r.success) << r.failed_phase;
  EXPECT_LT(r.max.slip_mm, 0.1);
  EXPECT_EQ(r.tip_contacts, 3);
  ASSERT_EQ(r.held.contacts.size(), 3u);
  for (const TrialContact& c : r.held.contacts) {
    EXPECT_FALSE(c.plate);
    EXPECT_LT(std::abs(c.n_O.z()), 0.01) << "finger " << c.finger << " at z " << c.p_O.z() << " mm";
  }
  // The same three at the load's end, where it came to rest.
  EXPECT_TRUE(r.at_rest);
  EXPECT_EQ(r.rest_contacts.at, "load end");
  ASSERT_EQ(r.rest_contacts.contacts.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.rest_contacts.contacts[i].finger, r.held.contacts[i].finger);
    EXPECT_LT((r.rest_contacts.contacts[i].p_O - r.held.contacts[i].p_O).norm(), 0.1);
  }
}

TEST(SimTrial, SameInputsGiveTheSameResultBitForBit) {
  const SimPart part = box_part(100, 0.6);
  TrialSettings ts;
  ts.cycles = 1;
  const GraspPose pose{0.05, 1.3};
  const TrialResult a = run_trial(SimModel(part, fingers_15(), PhysicsSettings{}), pose, Vec3(20, 15, 10), ts);
  const TrialResult b = run_trial(SimModel(part, fingers_15(), PhysicsSettings{}), pose, Vec3(20, 15, 10), ts);
  expect_same_trial(a, b);
  EXPECT_GT(a.max.slip_mm, 0.0);
}

// The held phases (lift, carry, place, load) step four times as long as the closes and releases
// by default (1 ms, half the contacts' time constant): the box of BoxSquareGraspHolds, one cycle
// and the load at 70 N, moves by micrometres in the hand either way, and its grip (contacts,
// apexes, depth) is the same bit for bit: it is made in the close, at the short step.
TEST(SimTrial, TheLongerStepWhileHeldChangesTheBoxTrialByMicrometres) {
  const FingerShape f = with_three_contacts(FingerShape{}, 25.0);
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), 100, 0.6, 15.0, f);
  TrialSettings ts;
  ts.cycles = 1;
  PhysicsSettings same_step;
  same_step.held_step_factor = 1;
  EXPECT_DOUBLE_EQ(PhysicsSettings{}.held_timestep(), 1e-3);
  EXPECT_DOUBLE_EQ(same_step.held_timestep(), 2.5e-4);
  const TrialResult held = timed("held step 1 ms", SimModel(part, f, PhysicsSettings{}), {0.0, 0.0}, Vec3(20, 15, 10), ts);
  const TrialResult fine = timed("every step 0.25 ms", SimModel(part, f, same_step), {0.0, 0.0}, Vec3(20, 15, 10), ts);
  EXPECT_TRUE(held.success);
  EXPECT_TRUE(fine.success);
  EXPECT_NEAR(held.simulated_s, fine.simulated_s, 5e-3);  // each held phase ends on a 1 ms step
  EXPECT_LT(held.steps, 0.7 * static_cast<double>(fine.steps));
  EXPECT_EQ(held.tip_contacts, fine.tip_contacts);
  EXPECT_EQ(held.apex_s, fine.apex_s);
  EXPECT_EQ(held.grip_shift_mm, fine.grip_shift_mm);
  EXPECT_NEAR(held.max.slip_mm, fine.max.slip_mm, 0.005);
  EXPECT_NEAR(held.max.rotation_deg, fine.max.rotation_deg, 0.005);
  EXPECT_NEAR(held.penetration_mm, fine.penetration_mm, 0.005);
  // At most half the contacts' time constant: a 1 ms step stays 1 ms while held.
  PhysicsSettings coarse;
  coarse.timestep = 1e-3;
  EXPECT_DOUBLE_EQ(coarse.held_timestep(), 1e-3);
  coarse.held_step_factor = 0;
  EXPECT_THROW(coarse.validate("sim.physics"), InputError);
}

// A 12-toothed gear (teeth 6 mm deep, deeper than h_t = 3 mm, so that a base plate can meet a
// tooth) has 60-odd convex pieces. Pair pruning leaves most finger–piece pairs out of MuJoCo's
// collision, re-deciding as the fingers move; MuJoCo would have found no contact in any of them,
// so every figure of the trial is the same bit for bit as with every pair tested at every step.
TEST(SimTrial, PairPruningChangesNoTrialBitForBit) {
  std::vector<Vec2> gear;
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * M_PI * i / 24, r = i % 2 == 0 ? 30.0 : 24.0;
    gear.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  const FingerShape f = with_three_contacts(FingerShape{}, 25.0);
  const SimPart part = sim_part_of("gear", test::extrude_polygon(gear, 0, 20), 100, 0.6, 15.0, f);
  ASSERT_GT(part.collision.prisms.size(), 10u);
  TrialSettings ts;
  ts.cycles = 1;
  ts.lift = 20;
  ts.carry = 0;
  PhysicsSettings all_pairs;
  all_pairs.pair_pruning = false;
  const SimModel pruned_model(part, f, PhysicsSettings{});
  const SimModel full_model(part, f, all_pairs);
  bool some_plate = false;
  for (const GraspPose& pose : {GraspPose{0.0, 0.0}, GraspPose{0.13, 2.0}, GraspPose{0.26, -4.0}}) {
    const TrialResult a = timed("pruned", pruned_model, pose, Vec3(25, 10, 5), ts);
    const TrialResult b = timed("all pairs", full_model, pose, Vec3(25, 10, 5), ts);
    std::printf("  %ld decisions, %.1f of %zu finger-piece pairs enabled\n", a.pair_decisions, a.pairs_enabled,
                5 * part.collision.prisms.size());
    EXPECT_GT(a.pair_decisions, 0);
    EXPECT_LT(a.pairs_enabled, 0.1 * 5 * static_cast<double>(part.collision.prisms.size()));
    EXPECT_EQ(b.pair_decisions, 0);
    expect_same_trial(a, b);
    some_plate = some_plate || a.plate_contact;
  }
  EXPECT_TRUE(some_plate) << "no pose made a base plate touch a tooth";
}

// The fingers' tip geoms and the jaw's tip lines come from the shape's tip list: finger 2's tips
// moved to +4 and −9 mm along y_g stand at y_F = −4 and +9 mm in its (turned) body (MJCF in m),
// and on a 40 × 30 box the lines at y_o + 4 and y_o − 9 still meet the x = 20 face.
TEST(SimModelTips, TipGeomsAndLinesComeFromTheShape) {
  FingerShape f = with_three_contacts(FingerShape{}, 15.0);
  f.tips[1] = {Tip{4.0, 3.0}, Tip{-9.0, 3.0}};
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), 100, 0.6, 15.0, f);
  const std::string x = model_mjcf(part, f, PhysicsSettings{});
  EXPECT_NE(x.find("name=\"tip1_0\" type=\"mesh\" mesh=\"tip\" pos=\"0 0 0\""), std::string::npos) << x;
  EXPECT_NE(x.find("name=\"tip2_0\" type=\"mesh\" mesh=\"tip\" pos=\"0 -0.004 0\""), std::string::npos) << x;
  EXPECT_NE(x.find("name=\"tip2_1\" type=\"mesh\" mesh=\"tip\" pos=\"0 0.009 0\""), std::string::npos) << x;
  EXPECT_EQ(x.find("tip2_2"), std::string::npos);
  // A tip 1 mm shallower than h_t stands 1 mm back from the apex plane.
  f.tips[0][0].depth = 2.0;
  EXPECT_NE(model_mjcf(part, f, PhysicsSettings{}).find("name=\"tip1_0\" type=\"mesh\" mesh=\"tip\" pos=\"-0.001 0 0\""),
            std::string::npos);
  f.tips[0][0].depth = 3.0;
  const SimModel model(part, f, PhysicsSettings{});
  const Jaw jaw = jaw_of(model, {0.0, 2.0}, 5.0);
  ASSERT_TRUE(jaw.contacts);
  EXPECT_NEAR(jaw.s1, -20.0, 1e-9);
  EXPECT_NEAR(jaw.s2, 20.0, 1e-9);
  EXPECT_NEAR(jaw.s3, 20.0, 1e-9);
  // Lines beyond the box's y = ±15 faces miss: finger 2's first tip at y_o + 4 = 16.
  EXPECT_FALSE(jaw_of(model, {0.0, 12.0}, 5.0).contacts);
}

// A 2 + 2 finger (issue 17 §1): finger 1's two tips are two geoms, the jaw's s1 is the foremost
// of their lines' first hits, and the box grasped square across its 40 mm with all four tips
// holds under the 5 N load at the point farthest from the four contacts' hull, touching with
// all four tips.
TEST(SimTrial, ATwoPlusTwoFingerHoldsABoxWithFourTips) {
  Design d;
  d.d_f = 25;
  d.tips_1 = 2;
  d.d_1 = 16;
  FingerShape f = with_three_contacts(FingerShape{}, 25.0);
  f.tips = design_tips(d);
  const SimPart part = sim_part_of("box", box_mesh(40, 30, 20), 100, 0.6, 15.0, f);
  const std::string x = model_mjcf(part, f, PhysicsSettings{});
  EXPECT_NE(x.find("name=\"tip1_0\" type=\"mesh\" mesh=\"tip\" pos=\"0 0.008 0\""), std::string::npos) << x;
  EXPECT_NE(x.find("name=\"tip1_1\" type=\"mesh\" mesh=\"tip\" pos=\"0 -0.008 0\""), std::string::npos) << x;
  const SimModel model(part, f, at_20_newtons());
  const Jaw jaw = jaw_of(model, {0.0, 0.0}, 5.0);
  ASSERT_TRUE(jaw.contacts);
  EXPECT_NEAR(jaw.s1, -20.0, 1e-9);
  const std::array<Contact, 4> c{Contact{Vec3(jaw.s1, 8, 0), Vec3::UnitX()}, Contact{Vec3(jaw.s1, -8, 0), Vec3::UnitX()},
                                 Contact{Vec3(jaw.s2, 12.5, 0), -Vec3::UnitX()},
                                 Contact{Vec3(jaw.s3, -12.5, 0), -Vec3::UnitX()}};
  const LoadPoint lp = farthest_point(part.mesh_O, std::span<const Contact>(c));
  EXPECT_NEAR(std::abs(lp.p_O.y()), 15.0, 1e-9);  // a corner, as for three contacts
  const TrialResult r = timed("box 2+2", model, {0.0, 0.0}, lp.p_O, TrialSettings{});
  EXPECT_TRUE(r.success) << r.failed_phase;
  EXPECT_EQ(r.tip_contacts, 4);
  EXPECT_LT(r.max.slip_mm, 0.5);
  EXPECT_FALSE(r.plate_contact);
  // A finger 1 tip whose line misses the box (y_o + 8 + 8 > 15) leaves the jaw without contacts.
  EXPECT_FALSE(jaw_of(model, {0.0, 8.0}, 5.0).contacts);
}

TEST(SimTrial, SettingsAreCheckedAndNamed) {
  TrialSettings ts;
  ts.slip_limit = 0;
  EXPECT_THROW(ts.validate("sim.trial"), InputError);
  TrialSettings rest;
  rest.rest_window = rest.load_time + 0.1;  // the window must lie inside the load
  try {
    rest.validate("sim.trial");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.trial.rest_window"), std::string::npos) << e.what();
  }
  PhysicsSettings ph;
  ph.contact_time_constant = ph.timestep;  // MuJoCo would silently stiffen it
  try {
    ph.validate("sim.physics");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.physics.contact_time_constant"), std::string::npos) << e.what();
  }
  // The closing speed decides each finger joint's damping unless the damping is given.
  PhysicsSettings speed;
  EXPECT_DOUBLE_EQ(speed.grip_force, 70.0);  // the Franka Hand's continuous force (SPEC §11.1)
  speed.grip_force = 20.0;
  EXPECT_DOUBLE_EQ(speed.damping(), 400.0);  // 20 N at 50 mm/s
  EXPECT_DOUBLE_EQ(speed.approach_speed(), 0.05);
  speed.grip_force = 70.0;
  EXPECT_DOUBLE_EQ(speed.approach_speed(), 0.05);  // the same speed at any force
  speed.finger_damping = 700.0;
  EXPECT_DOUBLE_EQ(speed.approach_speed(), 0.1);
  speed.finger_damping = -1.0;
  try {
    speed.validate("sim.physics");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.physics.finger_damping"), std::string::npos) << e.what();
  }
  speed.finger_damping.reset();
  speed.closing_speed = 0.0;
  EXPECT_THROW(speed.validate("sim.physics"), InputError);
}

}  // namespace
}  // namespace fingerforge::sim
