// Known answers for the measures (SPEC §6, §8, §9; issue 3 items 4, 6).
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "fingerforge/core/error.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

using test::measure;
using test::table1_object1;
using test::table1_object2;

constexpr double kMu = 0.6;  // SPEC §9

class Table1 : public ::testing::TestWithParam<LpBackend> {};

}  // namespace
// Readable parameter in test listings (found by ADL).
void PrintTo(LpBackend b, std::ostream* os) { *os << to_string(b); }
namespace {

// A Table 1 object in force closure with the paper's Q_fc and Q_com (and d* = Q_fc·µ/√2
// where Q_fc is not clamped at 1).
void expect_force_closure(const ContactSet& contacts, LpBackend backend, double q_fc, double q_com) {
  const auto m = measure(contacts, kMu, backend);
  EXPECT_EQ(m.lp.status, LpStatus::optimal);
  EXPECT_EQ(m.svd.rank, 6);
  EXPECT_TRUE(m.lp.force_closure);
  EXPECT_NEAR(m.q_fc, q_fc, 1e-12);
  if (q_fc < 1.0) {
    EXPECT_NEAR(m.lp.d, q_fc * kMu / std::sqrt(2.0), 1e-12);
  }
  EXPECT_NEAR(m.q_com, q_com, 1e-12);
}

TEST_P(Table1, Object1GivesQfc075AndQcomTwoThirds) { expect_force_closure(table1_object1(), GetParam(), 0.75, 2.0 / 3.0); }

TEST_P(Table1, Object2GivesQfc1AndQcom1) { expect_force_closure(table1_object2(), GetParam(), 1.0, 1.0); }

TEST_P(Table1, PrintedObject1IsRankFiveAndNotForceClosure) {
  // The paper prints (3,5,0) twice: G has rank 5, so no force closure whatever d* is (SPEC §9).
  ContactSet printed = table1_object1();
  printed[0].p_O = Vec3(3, 5, 0);
  const auto m = measure(printed, kMu, GetParam());
  EXPECT_EQ(m.svd.rank, 5);
  EXPECT_FALSE(m.lp.force_closure);
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, Table1, ::testing::Values(LpBackend::in_house, LpBackend::clp),
                         [](const auto& info) { return info.param == LpBackend::clp ? "Clp" : "InHouse"; });

TEST(Qfc, OptimalForcesAreFeasibleAndBalanced) {
  // Object 1: squeezing needs no friction; the normal forces are 3/4, 3/4, 3/2 (sum 3, torque
  // balance about the third contact), so d* = a·min λ_n = 0.75·a.
  const ContactSet c = table1_object1();
  const auto m = measure(c, kMu);
  const GraspMatrix G = grasp_matrix(c);
  EXPECT_LT((G * m.lp.lambda).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(m.lp.lambda(0), 0.75, 1e-12);
  EXPECT_NEAR(m.lp.lambda(3), 0.75, 1e-12);
  EXPECT_NEAR(m.lp.lambda(6), 1.5, 1e-12);
}

TEST(Qfc, IsZeroUnlessOptimalAndClamped) {
  LpResult r;
  r.status = LpStatus::numerical_trouble;
  r.d = 0.3;
  EXPECT_EQ(q_fc(r, kMu), 0.0);
  r.status = LpStatus::optimal;
  r.d = -1e-17;
  EXPECT_EQ(q_fc(r, kMu), 0.0);
  r.d = 10.0;
  EXPECT_EQ(q_fc(r, kMu), 1.0);
}

TEST(Qcom, UsesThePseudoInverseOfG) {
  // Object 1 by hand: the minimum-norm λ holding 1 N along −z has ‖λ‖∞ = 1/2 → Q_com = 2/3.
  const GraspSvd s = decompose(grasp_matrix(table1_object1()));
  const ContactForces lambda = com_forces(s);
  const GraspMatrix G = grasp_matrix(table1_object1());
  Wrench w = Wrench::Zero();
  w(2) = -1.0;
  EXPECT_LT((G * lambda + w).cwiseAbs().maxCoeff(), 1e-12);  // G λ = −w: the weight is held
  EXPECT_NEAR(lambda.cwiseAbs().maxCoeff(), 0.5, 1e-12);
}

TEST(StandardGrasp, FollowsFigure8) {
  const StandardGrasp sg = standard_grasp(20.0, 40.0, 33.0);
  EXPECT_DOUBLE_EQ(sg.radius, 15.0);
  EXPECT_DOUBLE_EQ(sg.spacing, 28.5);  // min(33, 1.9·15)
  for (const auto& c : sg.contacts) {
    EXPECT_NEAR(c.p_O.norm(), 15.0, 1e-12);
    EXPECT_NEAR(c.p_O.z(), 0.0, 0.0);
    EXPECT_LT((c.n_O + c.p_O / 15.0).norm(), 1e-15);  // towards the centre
  }
  EXPECT_EQ(sg.contacts[0].p_O, Vec3(-15, 0, 0));
  EXPECT_NEAR(sg.contacts[1].p_O.y() - sg.contacts[2].p_O.y(), 28.5, 1e-12);
  EXPECT_NEAR(sg.v_std, decompose(grasp_matrix(sg.contacts)).volume(), 0.0);
  EXPECT_GT(sg.v_std, 0.0);
  // A small gripper spacing is used as is.
  EXPECT_DOUBLE_EQ(standard_grasp(20.0, 40.0, 7.0).spacing, 7.0);
}

TEST(StandardGrasp, RejectsBadBoxOrSpacing) {
  EXPECT_THROW((void)standard_grasp(0.0, 10.0, 5.0), InputError);
  EXPECT_THROW((void)standard_grasp(10.0, -1.0, 5.0), InputError);
  EXPECT_THROW((void)standard_grasp(10.0, 10.0, 0.0), InputError);
  EXPECT_THROW((void)standard_grasp(10.0, 10.0, std::nan("")), InputError);
}

TEST(Qv, IsTheClampedRatioToTheStandardGrasp) {
  const StandardGrasp sg = standard_grasp(20.0, 20.0, 33.0);
  const GraspSvd s = decompose(grasp_matrix(sg.contacts));
  EXPECT_DOUBLE_EQ(q_v(s.volume(), sg.v_std), 1.0);  // the standard grasp itself
  EXPECT_DOUBLE_EQ(q_v(0.5 * sg.v_std, sg.v_std), 0.5);
  EXPECT_DOUBLE_EQ(q_v(3.0 * sg.v_std, sg.v_std), 1.0);
  EXPECT_EQ(q_v(std::nan(""), sg.v_std), 0.0);
}

TEST(WeightMoment, MatchesTable13) {
  // SPEC §9: 300 g, y_o = −5 mm, g = 9.8 → 14.7 N·mm.
  EXPECT_NEAR(weight_moment(300.0, -5.0, 9.8), 14.7, 1e-12);
  EXPECT_NEAR(weight_moment(300.0, 5.0, 9.8), 14.7, 1e-12);
  EXPECT_NEAR(weight_moment(300.0, -5.0), 0.3 * 9.81 * 5.0, 1e-12);
  EXPECT_EQ(weight_moment(300.0, 0.0), 0.0);
}

TEST(Quality, EvaluateReportsEveryMeasureOfTable1Object2) {
  QualityModelSettings s;
  s.mu = kMu;
  s.bbox = Vec2(20.0, 20.0);
  s.d_f_max = 33.0;
  const QualityModel model(s);
  ASSERT_TRUE(model.standard_grasp().has_value());
  ASSERT_TRUE(model.epsilon_options().has_value());
  EXPECT_DOUBLE_EQ(model.epsilon_options()->torque_scale, 10.0);  // R = (20 + 20)/4
  for (LpBackend b : {LpBackend::in_house, LpBackend::clp}) {
    QualityWorkspace ws(b);
    QualityRequest req;
    req.contacts = table1_object2();
    req.with_epsilon = true;
    QualityResult r;
    EXPECT_EQ(evaluate(model, ws, req, r), LpStatus::optimal);
    EXPECT_EQ(r.rank(), 6);
    EXPECT_TRUE(r.force_closure());
    EXPECT_NEAR(r.q_fc, 1.0, 1e-12);
    EXPECT_NEAR(r.q_com, 1.0, 1e-12);
    ASSERT_TRUE(r.q_v && r.v_std && r.epsilon);
    EXPECT_NEAR(*r.v_std, model.standard_grasp()->v_std, 0.0);
    EXPECT_NEAR(*r.q_v, std::min(1.0, r.v / *r.v_std), 0.0);
    EXPECT_EQ(r.epsilon->status, EpsilonStatus::ok);
    EXPECT_GT(r.epsilon->epsilon, 0.0);
  }
}

TEST(Quality, OptionalMeasuresFollowTheSettings) {
  QualityModelSettings s;
  s.mu = kMu;
  QualityModel bare(s);
  EXPECT_FALSE(bare.standard_grasp());
  EXPECT_FALSE(bare.epsilon_options());
  s.torque_scale = 4.0;
  QualityModel rho(s);
  EXPECT_FALSE(rho.standard_grasp());
  ASSERT_TRUE(rho.epsilon_options());
  EXPECT_DOUBLE_EQ(rho.epsilon_options()->torque_scale, 4.0);
  s.torque_scale.reset();
  s.bbox = Vec2(10.0, 30.0);
  QualityModel box(s);  // no d_f_max: no Q_v, but ρ = R = 10
  EXPECT_FALSE(box.standard_grasp());
  ASSERT_TRUE(box.epsilon_options());
  EXPECT_DOUBLE_EQ(box.epsilon_options()->torque_scale, 10.0);

  QualityWorkspace ws;
  QualityRequest req;
  req.contacts = table1_object1();
  req.with_epsilon = true;
  QualityResult r;
  EXPECT_EQ(evaluate(bare, ws, req, r), LpStatus::optimal);
  EXPECT_FALSE(r.q_v || r.v_std || r.epsilon);
  req.with_epsilon = false;
  EXPECT_EQ(evaluate(box, ws, req, r), LpStatus::optimal);
  EXPECT_FALSE(r.epsilon);  // not asked for
}

TEST(Quality, SettingsValidationNamesTheField) {
  auto message = [](QualityModelSettings s) -> std::string {
    try {
      QualityModel m(s);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  QualityModelSettings s;
  s.mu = 0.0;
  EXPECT_EQ(message(s).rfind("mu:", 0), 0u) << message(s);
  s.mu = -0.5;
  EXPECT_EQ(message(s).rfind("mu:", 0), 0u);
  s.mu = std::nan("");
  EXPECT_EQ(message(s).rfind("mu:", 0), 0u);
  s = QualityModelSettings{};
  s.bbox = Vec2(10.0, 0.0);
  EXPECT_EQ(message(s).rfind("bbox:", 0), 0u) << message(s);
  s = QualityModelSettings{};
  s.d_f_max = -3.0;
  EXPECT_EQ(message(s).rfind("d_f_max:", 0), 0u) << message(s);
  s = QualityModelSettings{};
  s.cone_edges = 2;
  EXPECT_EQ(message(s).rfind("cone_edges:", 0), 0u) << message(s);
  s = QualityModelSettings{};
  s.torque_scale = 0.0;
  EXPECT_EQ(message(s).rfind("torque_scale:", 0), 0u) << message(s);
}

TEST(LpBackendNames, RoundTrip) {
  EXPECT_EQ(parse_lp_backend("clp"), LpBackend::clp);
  EXPECT_EQ(parse_lp_backend("in-house"), LpBackend::in_house);
  EXPECT_FALSE(parse_lp_backend("glpk"));
  EXPECT_EQ(to_string(LpBackend::clp), "clp");
  EXPECT_EQ(to_string(LpStatus::numerical_trouble), "numerical_trouble");
  EXPECT_EQ(make_lp_solver(LpBackend::clp)->backend(), LpBackend::clp);
  EXPECT_EQ(make_lp_solver()->backend(), LpBackend::in_house);
}

}  // namespace
}  // namespace fingerforge::grasp
