// The hold check of SPEC §11.3 in the search (method physical): F_req against a hand
// calculation, the rejection as `hold`, Q_hold, and the paper method untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/grasp/grasp_matrix.hpp"
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

// 40 mm across x (the closing direction at θ = 0), 60 mm along y, 20 mm tall; 500 g, µ 0.6.
PreparedPart box_part(const Job& job) { return test::prepared_mesh("box", test::box_mesh(40, 60, 20), job, 500, 0.6); }

Job square_job(Method method) {
  Job job;
  job.method = method;
  job.finger.d_f = {25};
  job.grasp_space.theta = {0, 0, 0.1};
  job.grasp_space.y_o = {0, 0, 1};
  return job;
}

PoseOutcome only_outcome(const PreparedPart& p, const Job& job) { return test::first_pose_outcome(p, job); }

// The radius of SPEC §8's inscribed m-gon (circumradius µ) in the tangent direction d, for the
// contact frame of a normal n: µ·cos(π/m) / cos(δ − π/m), δ the angle from the nearest edge.
double polygon_friction(const Vec3& n, const Vec3& d, double mu, int m) {
  const Mat3 R = grasp::contact_frame(n);
  const double beta = std::atan2(d.dot(R.col(2)), d.dot(R.col(1)));
  const double sector = 2 * std::numbers::pi / m;
  double delta = std::fmod(beta, sector);
  if (delta < 0) delta += sector;
  return mu * std::cos(std::numbers::pi / m) / std::cos(delta - std::numbers::pi / m);
}

// Squeezed across its 40 mm at θ = 0, y_o = 0, without the test load: the contacts' vertical
// friction carries the weight, and the moment about y of those forces (at x = ∓20) makes each
// finger carry half. So F_req = (m·g / 2) / µ_r of the weaker finger, µ_r the inscribed cone's
// friction straight up in that contact's frame: between µ·cos(π/8) and µ.
TEST(HoldCheck, SqueezedBoxNeedsHalfItsWeightOverTheConesFriction) {
  Job job = square_job(Method::physical);
  job.hold.load = 0;
  const PoseOutcome o = only_outcome(box_part(job), job);
  ASSERT_EQ(o.check, Check::feasible);
  const double w = 0.5 * 9.81;
  const double mu1 = polygon_friction(Vec3::UnitX(), Vec3::UnitZ(), 0.6, 8);   // finger 1 at x = −20
  const double mu2 = polygon_friction(-Vec3::UnitX(), Vec3::UnitZ(), 0.6, 8);  // finger 2 at x = +20
  const double expected = (w / 2) / std::min(mu1, mu2);
  EXPECT_NEAR(o.m.f_req, expected, 1e-7 * expected) << "hand: " << expected << " N";
  EXPECT_GE(o.m.f_req, w / (2 * 0.6) - 1e-9);
  EXPECT_LE(o.m.f_req, w / (2 * 0.6 * std::cos(std::numbers::pi / 8)) + 1e-9);
  EXPECT_NEAR(o.m.q_hold, 1 - o.m.f_req / 70.0, 1e-15);
  // The test load (5 N at the farthest corner) needs more.
  job.hold.load = 5;
  const PoseOutcome loaded = only_outcome(box_part(job), job);
  EXPECT_GT(loaded.m.f_req, o.m.f_req + 1);
}

// Rejected as `hold` when the gripper is weaker than F_req; F_req is kept, Q_hold is 0; the
// part is then ruled out by the hold check, and the decisive reason says so.
TEST(HoldCheck, WeakGripperRejectsAsHold) {
  Job job = square_job(Method::physical);
  job.hold.load = 0;
  const double f_req = only_outcome(box_part(job), job).m.f_req;
  job.gripper.force = f_req * 0.99;
  const PoseOutcome weak = only_outcome(box_part(job), job);
  EXPECT_EQ(weak.check, Check::hold);
  EXPECT_DOUBLE_EQ(weak.m.f_req, f_req);  // F_req does not depend on the gripper's force
  EXPECT_EQ(weak.m.q_hold, 0.0);
  const SearchResult r = run_search({box_part(job)}, job);
  EXPECT_FALSE(r.chosen);
  EXPECT_NE(r.summaries.at(0).why_infeasible.find("hold"), std::string::npos) << r.summaries.at(0).why_infeasible;
  job.gripper.force = f_req * 1.01;
  EXPECT_EQ(only_outcome(box_part(job), job).check, Check::feasible);
}

// The in-house LP and Clp give the same F_req on every pose that reaches the hold check: the
// box gripped across either side from both ends (θ = 0, π/2, π, 3π/2), at 41 offsets, the load
// point moving from corner to corner.
TEST(HoldCheck, InHouseAndClpAgreeOverAGrid) {
  Job job = square_job(Method::physical);
  job.grasp_space.theta = {0, 1.5 * std::numbers::pi, 0.5 * std::numbers::pi};
  job.grasp_space.y_o = {-10, 10, 0.5};
  const PreparedPart p = box_part(job);
  const PoseGrid grid = make_grid(job.grasp_space);
  SearchWorkspace in_house(grasp::LpBackend::in_house), clp(grasp::LpBackend::clp);
  std::vector<std::vector<PoseOutcome>> a, b;
  int compared = 0;
  for (std::size_t ti = 0; ti < grid.theta.size(); ++ti) {
    evaluate_theta(p, job, grid, ti, in_house, a);
    evaluate_theta(p, job, grid, ti, clp, b);
    for (std::size_t yi = 0; yi < grid.y_o.size(); ++yi) {
      const PoseOutcome& x = a[0][yi];
      const PoseOutcome& y = b[0][yi];
      ASSERT_EQ(x.check, y.check) << ti << " " << yi;
      if (x.check == Check::feasible || x.check == Check::hold) {
        EXPECT_NEAR(x.m.f_req, y.m.f_req, 1e-6 * y.m.f_req) << ti << " " << yi;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
}

// Under paper nothing of §11.3 runs: the same pose is feasible with no F_req at a grip too weak
// for physical.
TEST(HoldCheck, PaperMethodHasNoHoldCheck) {
  Job job = square_job(Method::paper);
  job.gripper.force = 1;
  const PoseOutcome o = only_outcome(box_part(job), job);
  EXPECT_EQ(o.check, Check::feasible);
  EXPECT_EQ(o.m.f_req, 0.0);
  EXPECT_EQ(o.m.q_hold, 0.0);
  const std::vector<Check> checks = method_checks(Method::paper);
  EXPECT_EQ(std::count(checks.begin(), checks.end(), Check::hold), 0);
}

// Q_hold's weight enters Q_net under physical (and is refused under paper).
TEST(HoldCheck, HoldWeightEntersQnet) {
  Job job = square_job(Method::physical);
  job.quality.weights = {.fc = 0.2, .com = 0.2, .r = 0.2, .v = 0.2, .hold = 0.2};
  const PoseOutcome o = only_outcome(box_part(job), job);
  ASSERT_EQ(o.check, Check::feasible);
  EXPECT_NEAR(o.m.q_net, 0.2 * (o.m.q_fc + o.m.q_com + o.m.q_r + o.m.q_v + o.m.q_hold), 1e-12);
  job.method = Method::paper;
  PartSpec spec;
  spec.name = "box";
  spec.file = "box.stl";
  spec.mass_g = 500;
  job.parts.push_back(spec);
  EXPECT_THROW(job.validate(), InputError);
}

}  // namespace
}  // namespace fingerforge
