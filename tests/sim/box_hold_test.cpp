// Issue 15's box (done-when 3): a 60 × 40 × 30 mm box of 500 g at µ 0.6, designed under
// `method: physical` at the default gripper (70 N) and validated at the defaults. Its chosen
// grasp holds at µ 0.6 and slips at µ 0.02; and every trial's outcome, nominal and perturbed,
// is set against SPEC §11.3's hold LP on the contacts that trial actually made
// (TrialResult::held, each with MuJoCo's torsion). docs/validation.md "Trials against
// the hold LP" has the figures this test prints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/sim/validate.hpp"
#include "sim/sim_fixtures.hpp"
#include "support/support.hpp"

namespace fingerforge::sim {
namespace {

class BoxHold : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("sim-box-hold");
    write_stl_binary(test::box_mesh(60, 40, 30), dir_->path() / "box.stl");
    test::write_text(dir_->path() / "box.yaml",
                     "parts:\n  - name: box\n    file: box.stl\n    units: mm\n    mass: 500\n    friction: 0.6\n");
    DesignRunOptions o;
    o.out_dir = dir_->path() / "out";
    o.threads = 2;
    run_ = new DesignRun(run_design(read_job(dir_->path() / "box.yaml"), o));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete dir_;
  }
  static ValidationResult validate(std::optional<double> mu, std::optional<int> samples) {
    ValidationOptions o;
    o.threads = 2;
    o.write_file = false;
    o.store = false;
    o.settings.chosen_only = true;
    o.settings.samples = samples;
    o.settings.physics.friction = mu;
    return validate_run(run_->out_dir, o);
  }
  static test::TempDir* dir_;
  static DesignRun* run_;
};
test::TempDir* BoxHold::dir_ = nullptr;
DesignRun* BoxHold::run_ = nullptr;

struct Verdict {
  bool lp_holds = false;
  double f_req = 0.0;
  std::size_t contacts = 0, tip_contacts = 0;
};

Verdict lp_verdict(const TrialResult& t, const ValidationResult& v, const GraspValidation& g) {
  Verdict out;
  out.contacts = t.held.contacts.size();
  for (const TrialContact& c : t.held.contacts) out.tip_contacts += !c.plate;
  const grasp::HoldRequest req = hold_request_of(t, 500, 9.81, v.load, g.load_point.p_O);
  grasp::HoldResult res;
  (void)grasp::make_hold_solver()->solve(req, res);
  out.f_req = res.f_req;
  out.lp_holds = res.holds_at(v.grip_force);
  return out;
}

// hold_request_of by hand, without physics: the 60 mm box squeezed at x = ∓30 on the y = 0 line,
// no load: the weight splits evenly, so F_req = (m·g / 2) / µ_r with µ_r the inscribed 64-gon's
// friction straight up (between µ·cos(π/64) and µ). The hand tilted by 1e-6 rad about y gives
// the same F_req: x_g is levelled (else the LP's equal jaws could not hold the weight's 5e-6 N
// along x_g).
TEST(HoldRequestOf, ATrialsContactsGiveTheHandDerivedGripForce) {
  TrialResult t;
  t.held.contacts = {TrialContact{Vec3(-30, 0, 10), Vec3::UnitX(), 1, false, 0.6, 0.0, 0.1},
                     TrialContact{Vec3(30, 0, 10), -Vec3::UnitX(), 2, false, 0.6, 0.0, 0.1}};
  t.held.at = "load";
  const double w = 0.5 * 9.81;
  grasp::HoldResult level;
  ASSERT_EQ(grasp::make_hold_solver()->solve(hold_request_of(t, 500, 9.81, 0, Vec3::Zero()), level),
            grasp::LpStatus::optimal);
  EXPECT_GE(level.f_req, w / 2 / 0.6 - 1e-9);
  EXPECT_LE(level.f_req, w / 2 / (0.6 * std::cos(std::numbers::pi / 64)) + 1e-9);
  t.held.x_g_O = Vec3(1, 0, 1e-6).normalized();
  grasp::HoldResult tilted;
  ASSERT_EQ(grasp::make_hold_solver()->solve(hold_request_of(t, 500, 9.81, 0, Vec3::Zero()), tilted),
            grasp::LpStatus::optimal);
  EXPECT_NEAR(tilted.f_req, level.f_req, 1e-6 * level.f_req);
  // Torsion only helps; a finger without a contact is named.
  for (TrialContact& c : t.held.contacts) c.torsion = 0.6;
  grasp::HoldResult soft;
  ASSERT_EQ(grasp::make_hold_solver()->solve(hold_request_of(t, 500, 9.81, 5, Vec3(-30, 20, -15)), soft),
            grasp::LpStatus::optimal);
  t.held.contacts.pop_back();
  try {
    (void)hold_request_of(t, 500, 9.81, 5, Vec3::Zero());
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the trial made no contact with finger 2 at 'load'"), std::string::npos)
        << e.what();
  }
}

TEST_F(BoxHold, ChosenGraspHoldsAtMuPointSixAndSlipsAtMuPointZeroTwo) {
  ASSERT_TRUE(run_->result.chosen.has_value()) << "the box has a chosen design";
  const ValidationResult grippy = validate(std::nullopt, 0);
  ASSERT_EQ(grippy.parts.size(), 1u);
  ASSERT_FALSE(grippy.parts[0].grasps.empty());
  const GraspValidation& g = grippy.parts[0].grasps[0];
  EXPECT_EQ(grippy.grip_force, 70.0);
  EXPECT_EQ(grippy.load, 5.0);
  EXPECT_TRUE(g.nominal.success) << "at µ 0.6 the chosen grasp (θ " << g.pose.theta << ", y_o " << g.pose.y_o
                                 << ") failed in '" << g.nominal.failed_phase << "', slip " << g.nominal.max.slip_mm
                                 << " mm";
  const Verdict held = lp_verdict(g.nominal, grippy, g);
  EXPECT_TRUE(held.lp_holds) << "LP on the trial's contacts: F_req " << held.f_req << " N";
  EXPECT_EQ(g.nominal.held.at, "load");

  // µ 0.02: 2·µ·70 N = 2.8 N of friction against 4.9 N of weight: it slides out at the first lift.
  const ValidationResult slippery = validate(0.02, 0);
  const GraspValidation& s = slippery.parts.at(0).grasps.at(0);
  EXPECT_FALSE(s.nominal.success);
  EXPECT_EQ(s.nominal.failed_phase, "cycle 1 lift");
  const Verdict slips = lp_verdict(s.nominal, slippery, s);
  EXPECT_FALSE(slips.lp_holds);
  // Two flat jaws, weight and load: F_req ≥ (m·g + L) / (2µ) = (4.905 + 5) / 0.04 = 247.6 N.
  EXPECT_GE(slips.f_req, (0.5 * 9.81 + 5) / (2 * 0.02) * (1 - 1e-9));
  std::printf("  µ 0.6: held, F_req on its %zu contacts %.2f N; µ 0.02: failed in '%s', F_req %.1f N\n",
              held.contacts, held.f_req, s.nominal.failed_phase.c_str(), slips.f_req);
}

// Every perturbed trial (SPEC §6's k draws) against the hold LP on the contacts it made.
TEST_F(BoxHold, EveryTrialAgreesWithTheHoldLpOnTheContactsItMade) {
  const ValidationResult v = validate(std::nullopt, std::nullopt);
  const GraspValidation& g = v.parts.at(0).grasps.at(0);
  ASSERT_GE(g.perturbed.size(), 10u);
  int agree = 0, held = 0, total = 0;
  std::ostringstream table;
  auto check = [&](const char* what, double dth, double dy, const TrialResult& t) {
    const Verdict lp = lp_verdict(t, v, g);
    ++total;
    held += t.success;
    agree += lp.lp_holds == t.success;
    char line[256];
    std::snprintf(line, sizeof line, "  %-9s dθ %+.4f dy %+.3f: sim %-4s (%s) %zu contacts (%zu tips) F_req %7.2f N: %s\n",
                  what, dth, dy, t.success ? "held" : "fail", t.failed_phase.c_str(), lp.contacts, lp.tip_contacts,
                  lp.f_req, lp.lp_holds == t.success ? "agree" : "DISAGREE");
    table << line;
    EXPECT_EQ(lp.lp_holds, t.success) << line;
  };
  check("nominal", 0, 0, g.nominal);
  for (const PerturbedTrial& p : g.perturbed) check("perturbed", p.d_theta, p.d_y, p.result);
  std::printf("%s  held %d of %d; the hold LP on the trial's contacts agrees on %d of %d\n", table.str().c_str(), held,
              total, agree, total);
  RecordProperty("agreement", std::to_string(agree) + " of " + std::to_string(total));
}

}  // namespace
}  // namespace fingerforge::sim
