// Degenerate and near-degenerate contact sets (issue 3 item 8): no NaN anywhere, correct
// verdicts, both LP solvers and ε.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

using test::table1_object1;
using test::table1_object2;

struct Outcome {
  QualityResult in_house;
  QualityResult clp;
};

// Evaluates with both solvers and ε, and checks that nothing is NaN or infinite.
Outcome evaluate_all(const ContactSet& c, double mu, const std::string& what) {
  QualityModelSettings s;
  s.mu = mu;
  s.bbox = Vec2(20.0, 20.0);
  s.d_f_max = 33.0;
  const QualityModel model(s);
  Outcome out;
  for (LpBackend b : {LpBackend::in_house, LpBackend::clp}) {
    QualityWorkspace ws(b);
    QualityRequest req;
    req.contacts = c;
    req.with_epsilon = true;
    QualityResult& r = b == LpBackend::clp ? out.clp : out.in_house;
    EXPECT_EQ(evaluate(model, ws, req, r), LpStatus::optimal) << what << " " << to_string(b);
    EXPECT_TRUE(std::isfinite(r.lp.d)) << what;
    EXPECT_TRUE(r.lp.lambda.allFinite()) << what;
    EXPECT_TRUE(std::isfinite(r.q_fc) && r.q_fc >= 0.0 && r.q_fc <= 1.0) << what;
    EXPECT_TRUE(std::isfinite(r.q_com) && r.q_com >= 0.0 && r.q_com <= 1.0) << what;
    EXPECT_TRUE(std::isfinite(r.v) && r.v >= 0.0) << what;
    EXPECT_TRUE(r.q_v && std::isfinite(*r.q_v)) << what;
    EXPECT_TRUE(r.svd.sigma.allFinite() && r.svd.pinv.allFinite() && r.svd.V.allFinite()) << what;
    EXPECT_TRUE(r.epsilon && std::isfinite(r.epsilon->epsilon) && r.epsilon->epsilon >= 0.0) << what;
  }
  EXPECT_EQ(out.in_house.force_closure(), out.clp.force_closure()) << what;
  EXPECT_NEAR(out.in_house.lp.d, out.clp.lp.d, 1e-9) << what;
  return out;
}

TEST(Degenerate, ThreeEqualNormals) {
  // All contacts push along +y: no internal force can have three positive normal components.
  ContactSet c = table1_object1();
  for (auto& k : c) k.n_O = Vec3(0, 1, 0);
  const auto o = evaluate_all(c, 0.6, "equal normals");
  EXPECT_EQ(o.in_house.rank(), 6);
  EXPECT_FALSE(o.in_house.force_closure());
  EXPECT_EQ(o.in_house.lp.d, 0.0);
  EXPECT_EQ(o.in_house.q_fc, 0.0);
  EXPECT_EQ(o.in_house.epsilon->epsilon, 0.0);
  EXPECT_FALSE(o.in_house.epsilon->origin_inside);
}

TEST(Degenerate, CollinearContacts) {
  // Three contacts on the x axis, squeezed along it: rank 5, never force closure.
  ContactSet c;
  c[0] = {Vec3(-5, 0, 0), Vec3(1, 0, 0)};
  c[1] = {Vec3(5, 0, 0), Vec3(-1, 0, 0)};
  c[2] = {Vec3(2, 0, 0), Vec3(-1, 0, 0)};
  const auto o = evaluate_all(c, 0.6, "collinear");
  EXPECT_EQ(o.in_house.rank(), 5);
  EXPECT_FALSE(o.in_house.force_closure());
  EXPECT_FALSE(o.clp.force_closure());
  EXPECT_EQ(o.in_house.epsilon->epsilon, 0.0);
  EXPECT_EQ(o.in_house.epsilon->status, EpsilonStatus::degenerate);
  EXPECT_LT(o.in_house.v, 1e-9 * o.in_house.svd.sigma(0));
  EXPECT_EQ(o.in_house.svd.null_space().cols(), 4);
  // Collinear points in the paper's contact plane, normals across the line.
  ContactSet d;
  d[0] = {Vec3(-4, 0, 0), Vec3(0, 1, 0)};
  d[1] = {Vec3(0, 0, 0), Vec3(0, -1, 0)};
  d[2] = {Vec3(4, 0, 0), Vec3(0, 1, 0)};
  const auto p = evaluate_all(d, 0.6, "collinear, normals across");
  EXPECT_EQ(p.in_house.rank(), 5);
  EXPECT_FALSE(p.in_house.force_closure());
}

TEST(Degenerate, CoincidentContacts) {
  ContactSet two = table1_object1();
  two[0].p_O = two[1].p_O;  // the paper's misprint of Table 1
  const auto o = evaluate_all(two, 0.6, "two coincident");
  EXPECT_EQ(o.in_house.rank(), 5);
  EXPECT_FALSE(o.in_house.force_closure());
  EXPECT_EQ(o.in_house.epsilon->status, EpsilonStatus::degenerate);

  ContactSet three = table1_object2();
  for (auto& k : three) k.p_O = Vec3(0, 0, 0);
  const auto p = evaluate_all(three, 0.6, "three coincident");
  EXPECT_EQ(p.in_house.rank(), 3);
  EXPECT_FALSE(p.in_house.force_closure());
  EXPECT_FALSE(p.clp.force_closure());
  EXPECT_EQ(p.in_house.epsilon->epsilon, 0.0);
}

TEST(Degenerate, NormalsOneNanoRadianFromParallel) {
  // Nearly equal normals: still no squeeze, d* = 0 exactly (lp_in_house.cpp fact 2).
  ContactSet c = table1_object1();
  c[0].n_O = Vec3(0, 1, 0);
  c[1].n_O = Vec3(1e-9, 1, 0);
  c[2].n_O = Vec3(0, 1, 1e-9);
  const auto o = evaluate_all(c, 0.6, "1e-9 from parallel");
  EXPECT_FALSE(o.in_house.force_closure());
  EXPECT_EQ(o.in_house.lp.d, 0.0);
  EXPECT_LT(std::abs(o.clp.lp.d), 1e-12);
  EXPECT_EQ(o.in_house.epsilon->epsilon, 0.0);

  // Table 1 with its normals turned by 1e-9 rad: the measures move by ~1e-9 at most.
  for (const ContactSet& base : {table1_object1(), table1_object2()}) {
    const auto ref = test::measure(base, 0.6);
    ContactSet t = base;
    t[0].n_O = test::rotation(Vec3(0.3, 0.2, 1.0), 1e-9) * t[0].n_O;
    t[2].n_O = test::rotation(Vec3(1.0, 0.0, 0.4), -1e-9) * t[2].n_O;
    const auto p = evaluate_all(t, 0.6, "Table 1 turned by 1e-9");
    EXPECT_TRUE(p.in_house.force_closure());
    EXPECT_NEAR(p.in_house.q_fc, ref.q_fc, 1e-8);
    EXPECT_NEAR(p.in_house.q_com, ref.q_com, 1e-8);
  }
}

TEST(Degenerate, AntiparallelPairAndVerticalNormal) {
  // Two opposed contacts and a third with a vertical normal (the e_x fallback frame).
  ContactSet c;
  c[0] = {Vec3(-5, 0, 0), Vec3(1, 0, 0)};
  c[1] = {Vec3(5, 0, 0), Vec3(-1, 0, 0)};
  c[2] = {Vec3(0, 3, 2), Vec3(0, 0, -1)};
  const auto o = evaluate_all(c, 0.6, "vertical normal");
  EXPECT_EQ(o.in_house.rank(), 6);
  EXPECT_FALSE(o.in_house.force_closure());  // nothing opposes the third normal
}

TEST(Degenerate, FrictionTendingToZero) {
  // Object 2 squeezes without friction: Q_fc = 1 for every µ > 0, but the verdict needs
  // d* = a > 1e-9 (SPEC §4, an absolute slack), so it fails once µ < √2·1e-9. d* is exact to
  // ~1e-16 absolute, so Q_fc = d*/a is exact to ~1e-16/a: it degrades only for µ far below
  // any physical friction (and ends at 0 for µ = 1e-300), never to NaN.
  for (double mu : {1e-2, 1e-4, 1e-6, 1e-8, 1.5e-9, 1e-9, 1e-12, 1e-300}) {
    const auto o = evaluate_all(table1_object2(), mu, "object 2, µ = " + std::to_string(mu));
    if (mu >= 1e-8) {
      EXPECT_NEAR(o.in_house.q_fc, 1.0, 1e-15 / mu) << mu;
    }
    EXPECT_EQ(o.in_house.force_closure(), mu / std::sqrt(2.0) > 1e-9) << mu;
  }
  // Object 1 likewise at 0.75; a set that needs friction loses it as µ → 0.
  for (double mu : {1e-3, 1e-7, 1e-12}) {
    const auto o = evaluate_all(table1_object1(), mu, "object 1");
    EXPECT_NEAR(o.in_house.q_fc, 0.75, 1e-15 / mu) << mu;
  }
  ContactSet f = table1_object1();
  f[2].n_O = Vec3(0.3, 1, 0);  // the lower normal tilted: balance needs friction
  EXPECT_TRUE(test::measure(f, 0.6).lp.force_closure);
  for (double mu : {1e-3, 1e-6, 1e-12}) {
    const auto o = evaluate_all(f, mu, "friction needed");
    EXPECT_FALSE(o.in_house.force_closure()) << mu;
    EXPECT_EQ(o.in_house.q_fc, 0.0) << mu;
  }
}

TEST(Degenerate, NearlyCollinearContacts) {
  // 1e-12 mm off a line: σ_6/σ_1 far below 1e-9, so rank 5 and no force closure.
  ContactSet c;
  c[0] = {Vec3(-5, 0, 0), Vec3(0, 1, 0)};
  c[1] = {Vec3(0, 1e-12, 0), Vec3(0, -1, 0)};
  c[2] = {Vec3(5, 0, 0), Vec3(0, 1, 0)};
  const auto o = evaluate_all(c, 0.6, "nearly collinear");
  EXPECT_EQ(o.in_house.rank(), 5);
  EXPECT_FALSE(o.in_house.force_closure());
  // 1e-3 mm off the line is a (poor) genuine triangle.
  c[1].p_O.y() = 1e-3;
  const auto p = evaluate_all(c, 0.6, "slightly off the line");
  EXPECT_EQ(p.in_house.rank(), 6);
}

}  // namespace
}  // namespace fingerforge::grasp
