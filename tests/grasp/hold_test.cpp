// The hold LP of SPEC §11.3 (grasp/hold.hpp): hand-derived optima, torsion, invariances,
// infeasible and malformed requests, and the in-house solver against Clp on 10,000 seeded grasps.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/hold.hpp"

// Counts the test binary's heap allocations, for the in-house solver's "no allocation once warm".
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace fingerforge::grasp {
namespace {

constexpr double kPi = std::numbers::pi;

HoldContact at(const Vec3& p, const Vec3& n, int finger, double torsion = 0.0) {
  return HoldContact{Contact{p, n}, finger, torsion};
}

// A box 2a wide across x, squeezed along x_g = x at z = 0: finger 1's tip at (−a, 0, 0), finger 2's
// at (a, ±d/2, 0), normals inward (horizontal).
HoldRequest box_squeeze(double a, double d, double mu, int m) {
  HoldRequest rq;
  rq.contacts = {at(Vec3(-a, 0, 0), Vec3(1, 0, 0), 1), at(Vec3(a, d / 2, 0), Vec3(-1, 0, 0), 2),
                 at(Vec3(a, -d / 2, 0), Vec3(-1, 0, 0), 2)};
  rq.mu = mu;
  rq.cone_edges = m;
  return rq;
}

struct Solvers {
  std::unique_ptr<HoldSolver> ours = make_hold_solver(LpBackend::in_house);
  std::unique_ptr<HoldSolver> clp = make_hold_solver(LpBackend::clp);
};

// The largest violation of the LP's equations by a result's forces (N, N·mm).
double equilibrium_residual(const HoldRequest& rq, const HoldResult& r) {
  Vec3 f = rq.external.force;
  Vec3 t = rq.external.torque;
  double push1 = 0.0, push2 = 0.0;
  for (std::size_t i = 0; i < rq.contacts.size(); ++i) {
    const HoldContact& c = rq.contacts[i];
    f += r.forces[i];
    t += c.contact.p_O.cross(r.forces[i]) + r.torsion_moments[i] * c.contact.n_O.normalized();
    (c.finger == 1 ? push1 : push2) += (c.finger == 1 ? 1.0 : -1.0) * rq.x_g.dot(r.forces[i]);
  }
  return std::max({f.cwiseAbs().maxCoeff(), t.cwiseAbs().maxCoeff(), std::abs(push1 - r.f_req),
                   std::abs(push2 - r.f_req)});
}

// µ_eff: the inscribed pyramid's friction straight up, per unit normal force, for the frame of a
// horizontal normal (t horizontal, o = +z): the largest µ·sin φ_j, φ_j = 2πj/m.
double mu_up(double mu, int m) {
  double best = -1.0;
  for (int j = 0; j < m; ++j) best = std::max(best, std::sin(2.0 * kPi * j / m));
  return mu * best;
}

TEST(HoldLp, WeightAloneNeedsHalfTheWeightOverMuEff) {
  // The weight W at the COM; by the torque balance about y each finger's tips carry W/2 upwards
  // (and finger 2's two tips W/4 each, by the balance about x); each tip can give µ_eff·f_n, and
  // finger 2's normal forces sum to F: F_req = W / (2 µ_eff). With the contact frame of SPEC §5,
  // o = +z for these normals, so for m ≡ 0 (mod 4) an edge points straight up (µ_eff = µ) and for
  // m ≡ 2 (mod 4) the vertical lies halfway between two edges (µ_eff = µ cos(π/m)).
  const double mass = 200.0, g = 9.81, mu = 0.5;
  const double W = mass / 1000.0 * g;
  Solvers s;
  double previous = std::numeric_limits<double>::infinity();
  for (int m : {4, 6, 8, 10, 12, 16, 18, 34, 66, 130, 258}) {
    HoldRequest rq = box_squeeze(20.0, 25.0, mu, m);
    rq.external = weight_and_load(mass, g, 0.0, Vec3::Zero());
    const double expected = W / (2.0 * mu_up(mu, m));
    if (m % 4 == 0) {
      EXPECT_NEAR(mu_up(mu, m), mu, 1e-15);
    } else {
      EXPECT_NEAR(mu_up(mu, m), mu * std::cos(kPi / m), 1e-15);
    }
    for (HoldSolver* solver : {s.ours.get(), s.clp.get()}) {
      HoldResult r;
      ASSERT_EQ(solver->solve(rq, r), LpStatus::optimal) << m;
      EXPECT_NEAR(r.f_req, expected, 1e-12 * expected) << "m = " << m << " " << to_string(solver->backend());
      EXPECT_LE(equilibrium_residual(rq, r), 1e-9);
      EXPECT_TRUE(r.holds_at(expected * (1 + 1e-9)));
      EXPECT_FALSE(r.holds_at(expected * (1 - 1e-6)));
    }
    if (m % 4 == 2) {  // the between-edges sequence falls towards W/(2µ)
      HoldResult r;
      ASSERT_EQ(s.ours->solve(rq, r), LpStatus::optimal);
      EXPECT_LT(r.f_req, previous);
      EXPECT_GT(r.f_req, W / (2.0 * mu));
      previous = r.f_req;
    }
  }
  EXPECT_NEAR(previous, W / (2.0 * mu), 1e-4 * W / (2.0 * mu));  // m = 130: cos(π/130) ≈ 1 − 2.9e-4
  // Example figures: 200 g at µ = 0.5: 1.962 N at m = 8, 2.2655… N at m = 6.
  HoldResult r8, r6;
  HoldRequest rq8 = box_squeeze(20.0, 25.0, mu, 8), rq6 = box_squeeze(20.0, 25.0, mu, 6);
  rq8.external = rq6.external = weight_and_load(mass, g, 0.0, Vec3::Zero());
  ASSERT_EQ(s.ours->solve(rq8, r8), LpStatus::optimal);
  ASSERT_EQ(s.ours->solve(rq6, r6), LpStatus::optimal);
  EXPECT_NEAR(r8.f_req, 1.962, 1e-12);
  EXPECT_NEAR(r6.f_req, 1.962 / std::cos(kPi / 6), 1e-12);
}

TEST(HoldLp, LoadBesideTheGrippingAxisByTheTorqueBalance) {
  // Weight W at the COM and a load L at (0, r, 0): a moment r·L about the gripping axis (x).
  // With m = 4 the pyramid is the diamond |f_y| + |f_z| ≤ µ f_n. The vertical forces follow from
  // three balances: Σf_z = W + L; about y, finger 1 carries Z = (W + L)/2 and finger 2 the same;
  // about x, finger 2's tips at ±d/2 resist r·L: z2 = Z/2 + rL/d, z3 = Z/2 − rL/d (≥ 0 here).
  // Without sideways friction f2n = f3n = F/2 and the outer tip sets F = 2·z2/µ = (Z + 2rL/d)/µ.
  // The jaw does better: it loads tip 2 more (f2n − f3n = 2Δ) and balances the yaw dΔ by sideways
  // friction, f_1y = cΔ with c = d/(2a), taken at tip 3 (f_3y = −cΔ). The diamond then needs
  //   µF ≥ Z + cΔ (tip 1),  µF ≥ 2z2 − 2µΔ (tip 2),  µF ≥ 2z3 + 2(µ + c)Δ (tip 3),
  // all three equal at Δ* = (2rL/d)/(2µ + c): F_req = (Z + cΔ*)/µ.
  const double mass = 200.0, g = 9.81, load = 5.0, r_arm = 2.0, a = 20.0, d = 25.0, mu = 0.6;
  const double W = mass / 1000.0 * g;
  const double Z = (W + load) / 2.0;
  const double c = d / (2.0 * a);
  const double delta = (2.0 * r_arm * load / d) / (2.0 * mu + c);
  const double expected = (Z + c * delta) / mu;
  const double naive = (Z + 2.0 * r_arm * load / d) / mu;
  ASSERT_GE(Z / 2.0 - r_arm * load / d, 0.0);
  HoldRequest rq = box_squeeze(a, d, mu, 4);
  rq.external = weight_and_load(mass, g, load, Vec3(0, r_arm, 0));
  EXPECT_NEAR(rq.external.torque.x(), -r_arm * load, 1e-15);
  Solvers s;
  for (HoldSolver* solver : {s.ours.get(), s.clp.get()}) {
    HoldResult r;
    ASSERT_EQ(solver->solve(rq, r), LpStatus::optimal);
    EXPECT_NEAR(r.f_req, expected, 1e-12 * expected) << to_string(solver->backend());
    EXPECT_LT(r.f_req, naive - 0.1);
    EXPECT_LE(equilibrium_residual(rq, r), 1e-9);
    // The vertical forces are the balances' own.
    EXPECT_NEAR(r.forces[0].z(), Z, 1e-9);
    EXPECT_NEAR(r.forces[1].z(), Z / 2 + r_arm * load / d, 1e-9);
    EXPECT_NEAR(r.forces[2].z(), Z / 2 - r_arm * load / d, 1e-9);
  }
  // The load on the gripping axis at x_l = 7 mm from the COM (r = 0): no moment about the axis,
  // but one about y, so finger 2's side carries Z + x_l·L/(2a) upwards: F = (Z + x_l·L/(2a))/µ.
  rq.external = weight_and_load(mass, g, load, Vec3(7, 0, 0));
  HoldResult r0;
  ASSERT_EQ(s.ours->solve(rq, r0), LpStatus::optimal);
  EXPECT_NEAR(r0.f_req, (Z + 7 * load / (2 * a)) / mu, 1e-12);
}

TEST(HoldLp, TorsionHoldsAMomentAboutTheLineOfTwoContacts) {
  // One contact per finger on the x axis, a moment M about it and no force. Point contacts give
  // forces whose moments p × f are all ⊥ x: infeasible. With torsion κ each contact resists up to
  // κ·f_n about its normal; the poles (ψ = ±90°) are generators, so F_req = M / (2κ), each contact
  // taking M/2.
  const double M = 30.0, kappa = 1.5;
  HoldRequest rq;
  rq.contacts = {at(Vec3(-10, 0, 0), Vec3(1, 0, 0), 1, kappa), at(Vec3(10, 0, 0), Vec3(-1, 0, 0), 2, kappa)};
  rq.external.torque = Vec3(M, 0, 0);
  Solvers s;
  for (HoldSolver* solver : {s.ours.get(), s.clp.get()}) {
    HoldResult r;
    ASSERT_EQ(solver->solve(rq, r), LpStatus::optimal) << to_string(solver->backend());
    EXPECT_NEAR(r.f_req, M / (2 * kappa), 1e-12);
    EXPECT_NEAR(r.torsion_moments[0], -M / 2, 1e-9);
    EXPECT_NEAR(r.torsion_moments[1], M / 2, 1e-9);
    EXPECT_LE(equilibrium_residual(rq, r), 1e-9);
  }
  for (auto& c : rq.contacts) c.torsion = 0.0;
  for (HoldSolver* solver : {s.ours.get(), s.clp.get()}) {
    HoldResult r;
    EXPECT_EQ(solver->solve(rq, r), LpStatus::infeasible) << to_string(solver->backend());
    EXPECT_EQ(r.f_req, std::numeric_limits<double>::infinity());
    EXPECT_FALSE(r.holds_at(1e300));
    EXPECT_EQ(q_hold(r.f_req, 70.0), 0.0);
  }
  // Torsion only adds generators: it never raises F_req (here: the weight and a load).
  HoldRequest box = box_squeeze(20, 25, 0.4, 8);
  box.external = weight_and_load(300, 9.81, 5, Vec3(3, 18, 4));
  HoldResult plain, soft;
  ASSERT_EQ(s.ours->solve(box, plain), LpStatus::optimal);
  for (auto& c : box.contacts) c.torsion = 1.0;
  ASSERT_EQ(s.ours->solve(box, soft), LpStatus::optimal);
  EXPECT_LE(soft.f_req, plain.f_req + 1e-12);
  EXPECT_LT(soft.f_req, plain.f_req);  // the load's yaw and roll use the torsion
}

TEST(HoldLp, InvariantUnderRotationAboutZAndPermutationOfAFingersContacts) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Solvers s;
  for (int trial = 0; trial < 50; ++trial) {
    HoldRequest rq = box_squeeze(15 + 5 * u(rng), 20 + 5 * u(rng), 0.7 + 0.2 * u(rng), 5 + trial % 6);
    for (auto& c : rq.contacts) {
      c.contact.n_O += 0.05 * Vec3(u(rng), u(rng), u(rng));
      c.contact.p_O.z() += 2 * u(rng);
      c.torsion = trial % 3 == 0 ? 1.0 + u(rng) : 0.0;
    }
    rq.external = weight_and_load(100 + 90 * u(rng), 9.81, 5, Vec3(10 * u(rng), 20 * u(rng), 5 * u(rng)));
    HoldResult base;
    ASSERT_EQ(s.ours->solve(rq, base), LpStatus::optimal);
    const double angle = kPi * u(rng);
    const Mat3 R = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
    HoldRequest turned = rq;
    for (auto& c : turned.contacts) {
      c.contact.p_O = R * c.contact.p_O;
      c.contact.n_O = R * c.contact.n_O;
    }
    turned.x_g = R * rq.x_g;
    turned.external.force = R * rq.external.force;
    turned.external.torque = R * rq.external.torque;
    HoldResult rot;
    ASSERT_EQ(s.ours->solve(turned, rot), LpStatus::optimal);
    EXPECT_NEAR(rot.f_req, base.f_req, 1e-9 * base.f_req) << trial;
    HoldRequest swapped = rq;
    std::swap(swapped.contacts[1], swapped.contacts[2]);
    HoldResult sw;
    ASSERT_EQ(s.ours->solve(swapped, sw), LpStatus::optimal);
    EXPECT_NEAR(sw.f_req, base.f_req, 1e-10 * base.f_req) << trial;
    EXPECT_NEAR((sw.forces[1] + sw.forces[2] - base.forces[1] - base.forces[2]).z(), 0.0, 1e-9);
    std::rotate(swapped.contacts.begin(), swapped.contacts.begin() + 1, swapped.contacts.end());  // order of fingers too
    ASSERT_EQ(s.ours->solve(swapped, sw), LpStatus::optimal);
    EXPECT_NEAR(sw.f_req, base.f_req, 1e-10 * base.f_req) << trial;
  }
}

TEST(HoldLp, InfeasibleRequests) {
  Solvers s;
  // All contacts on one finger: no squeeze.
  HoldRequest one = box_squeeze(20, 25, 0.6, 8);
  for (auto& c : one.contacts) c.finger = 2;
  one.external = weight_and_load(100, 9.81, 0, Vec3::Zero());
  // A pyramid: the faces under the tips lean outwards by α = 20°, the inward normals point down
  // (n = (±cos α, 0, −sin α)), so squeezing pushes the part down; friction must exceed
  // tan α ≈ 0.364 (on the inscribed pyramid, a little more). µ = 0.01: no F holds; µ = 0.6: one does.
  const double alpha = 20.0 * kPi / 180.0;
  HoldRequest wedge;
  wedge.contacts = {at(Vec3(-10, 0, 0), Vec3(std::cos(alpha), 0, -std::sin(alpha)), 1),
                    at(Vec3(10, 5, 0), Vec3(-std::cos(alpha), 0, -std::sin(alpha)), 2),
                    at(Vec3(10, -5, 0), Vec3(-std::cos(alpha), 0, -std::sin(alpha)), 2)};
  wedge.external = weight_and_load(100, 9.81, 0, Vec3::Zero());
  wedge.mu = 0.01;
  HoldRequest tiny = box_squeeze(20, 25, 1e-4, 8);  // little friction: a finite but large F_req
  tiny.external = weight_and_load(100, 9.81, 0, Vec3::Zero());
  for (HoldSolver* solver : {s.ours.get(), s.clp.get()}) {
    HoldResult r;
    EXPECT_EQ(solver->solve(one, r), LpStatus::infeasible);
    EXPECT_TRUE(std::isinf(r.f_req));
    EXPECT_EQ(r.forces.size(), 3u);
    EXPECT_EQ(solver->solve(wedge, r), LpStatus::infeasible) << to_string(solver->backend());
    EXPECT_TRUE(std::isinf(r.f_req));
    HoldRequest grippy = wedge;
    grippy.mu = 0.6;
    ASSERT_EQ(solver->solve(grippy, r), LpStatus::optimal);
    EXPECT_GT(r.f_req, 0.0);
    EXPECT_LE(equilibrium_residual(grippy, r), 1e-9);
    ASSERT_EQ(solver->solve(tiny, r), LpStatus::optimal) << to_string(solver->backend());
    EXPECT_NEAR(r.f_req, 0.981 / 2e-4, 1e-9 * 0.981 / 2e-4);
  }
}

TEST(HoldLp, MalformedRequestsNameTheField) {
  const HoldRequest ok = box_squeeze(20, 25, 0.6, 8);
  struct Case {
    HoldRequest rq;
    std::string message;
  };
  std::vector<Case> cases;
  auto add = [&](auto edit, const std::string& message) {
    HoldRequest rq = ok;
    edit(rq);
    cases.push_back({rq, message});
  };
  add([](HoldRequest& r) { r.contacts.clear(); }, "hold: contacts: expected at least one contact, found none");
  add([](HoldRequest& r) { r.contacts[1].contact.n_O.setZero(); }, "hold: contacts[1].n: zero-length normal");
  add([](HoldRequest& r) { r.contacts[0].contact.p_O.x() = std::nan(""); }, "hold: contacts[0].p: expected finite");
  add([](HoldRequest& r) { r.contacts[2].finger = 3; }, "hold: contacts[2].finger: expected 1 or 2, found 3");
  add([](HoldRequest& r) { r.contacts[0].torsion = -1; }, "hold: contacts[0].torsion: expected a torsional friction length >= 0");
  add([](HoldRequest& r) { r.x_g = Vec3(2, 0, 0); }, "hold: x_g: expected a unit vector");
  add([](HoldRequest& r) { r.mu = 0; }, "hold: mu: expected a friction coefficient > 0, found 0");
  add([](HoldRequest& r) { r.mu = std::numeric_limits<double>::infinity(); }, "hold: mu: expected");
  add([](HoldRequest& r) { r.cone_edges = 2; }, "hold: cone_edges: expected an integer from 3 to 1024, found 2");
  add([](HoldRequest& r) { r.external.torque.y() = std::numeric_limits<double>::infinity(); }, "hold: external.torque");
  add([](HoldRequest& r) { r.external.force.z() = std::nan(""); }, "hold: external.force");
  add([](HoldRequest& r) { r.shares = {{3, 0.5, 0.0}}; }, "hold: shares[0].contact: expected a contact index below 3, found 3");
  add([](HoldRequest& r) { r.shares = {{1, std::nan(""), 0.0}}; }, "hold: shares[0].share: expected a finite share");
  add([](HoldRequest& r) { r.shares = {{1, 0.5, 0.0}, {2, 0.5, std::numeric_limits<double>::infinity()}}; },
      "hold: shares[1].offset: expected a finite force");
  Solvers s;
  for (const Case& c : cases) {
    for (HoldSolver* solver : {s.ours.get(), s.clp.get()}) {
      HoldResult r;
      try {
        (void)solver->solve(c.rq, r);
        ADD_FAILURE() << "no error for: " << c.message;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what() << "\nexpected " << c.message;
      }
    }
  }
  EXPECT_THROW((void)weight_and_load(-1, 9.81, 5, Vec3::Zero()), InputError);
  EXPECT_THROW((void)weight_and_load(100, 9.81, std::nan(""), Vec3::Zero()), InputError);
  EXPECT_THROW((void)weight_and_load(100, 9.81, 5, Vec3(0, std::nan(""), 0)), InputError);
}

TEST(HoldLp, WeightAndLoadAndQHold) {
  const ExternalWrench w = weight_and_load(300, 9.8, 5, Vec3(10, -4, 2));
  EXPECT_NEAR(w.force.z(), -(2.94 + 5), 1e-12);
  EXPECT_EQ(w.force.x(), 0.0);
  // (10, −4, 2) × (0, 0, −5) = (20, 50, 0).
  EXPECT_NEAR(w.torque.x(), 20, 1e-12);
  EXPECT_NEAR(w.torque.y(), 50, 1e-12);
  EXPECT_NEAR(w.torque.z(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(q_hold(17.5, 70), 0.75);
  EXPECT_EQ(q_hold(90, 70), 0.0);
  EXPECT_EQ(q_hold(0, 70), 1.0);
  EXPECT_EQ(q_hold(std::numeric_limits<double>::infinity(), 70), 0.0);
}

TEST(HoldLp, AWarmInHouseSolverDoesNotAllocate) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<HoldRequest> requests;
  for (int i = 0; i < 200; ++i) {
    HoldRequest rq = box_squeeze(15 + 5 * u(rng), 20 + 5 * u(rng), 0.6, 8);
    for (auto& c : rq.contacts) {
      c.contact.n_O += 0.1 * Vec3(u(rng), u(rng), u(rng));
      c.torsion = i % 2 == 0 ? 1.0 : 0.0;
    }
    rq.external = weight_and_load(200, 9.81, 5, Vec3(10 * u(rng), 30 * u(rng), 5 * u(rng)));
    requests.push_back(rq);
  }
  auto solver = make_hold_solver(LpBackend::in_house);
  HoldResult r;
  for (const HoldRequest& rq : requests) (void)solver->solve(rq, r);  // warm-up: the largest sizes
  const long before = g_allocations.load();
  int optimal = 0;
  for (const HoldRequest& rq : requests) optimal += solver->solve(rq, r) == LpStatus::optimal ? 1 : 0;
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(optimal, 150);
}

// ---------------------------------------------------------------------------------------------
// The close's split (hold_after_close).

// A torque T about z on a box squeezed along x: finger 1's tip at (−w, 0, 0), finger 2's near
// tip B at (w + δ, a, 0) and far tip C at (w, −a, 0) (B touches first: finger 2 comes from +x).
// In the plane z = 0 only the normals N and the friction along y act; the contacts' torque about
// z is a(N_B − N_C) + (2w + δ) f_yB + 2w f_yC (f_yA = −f_yB − f_yC), at most
// a(N_B − N_C) + µ((2w + δ) N_B + 2w N_C) with N_B + N_C = F. So:
//   free split (SPEC §11.3) and the far tip off (F ≤ kδ): N_B = F,  F = T / (a + µ(2w + δ));
//   the far tip bearing, N_B − N_C = kδ:  F = (T − a kδ − µ kδ²/2) / (µ(2w + δ/2)).
// 1024 edges: the friction along y within 5e-6 of µN.
TEST(HoldClose, ATorqueAboutTheGripIsHeldByTheCloseSplitByHand) {
  const double w = 20, a = 12, delta = 0.08, mu = 0.5, T = 400;
  HoldRequest rq;
  rq.contacts = {at(Vec3(-w, 0, 0), Vec3(1, 0, 0), 1), at(Vec3(w, -a, 0), Vec3(-1, 0, 0), 2),
                 at(Vec3(w + delta, a, 0), Vec3(-1, 0, 0), 2)};  // C before B: the order does not matter
  rq.mu = mu;
  rq.cone_edges = 1024;
  rq.external.torque = Vec3(0, 0, -T);
  const double free_split = T / (a + mu * (2 * w + delta));
  Solvers s;
  for (HoldSolver* solver : {s.ours.get(), s.clp.get()}) {
    HoldResult r;
    ASSERT_EQ(solver->solve(rq, r), LpStatus::optimal);
    EXPECT_NEAR(r.f_req, free_split, 1e-4 * free_split);
    // Stiff tips: the far tip bears only from k δ = 800 N, beyond the near tip's F alone.
    CloseHoldResult stiff;
    ASSERT_EQ(hold_after_close(*solver, rq, 1e4, stiff), LpStatus::optimal);
    EXPECT_NEAR(stiff.hold.f_req, free_split, 1e-4 * free_split);
    EXPECT_FALSE(stiff.far_tip_bears[1]);
    EXPECT_TRUE(stiff.far_tip_bears[0]);  // finger 1 has one tip
    EXPECT_NEAR(stiff.gap_mm[1], delta, 1e-12);
    EXPECT_EQ(stiff.gap_mm[0], 0.0);
    EXPECT_EQ(stiff.hold.forces[1], Vec3::Zero());  // C, off
    // Soft tips: k δ = 4 N, the far tip bears at F_req and takes (F − kδ)/2 of the squeeze.
    const double k = 50, kd = k * delta;
    const double expect = (T - a * kd - mu * kd * delta / 2) / (mu * (2 * w + delta / 2));
    CloseHoldResult soft;
    ASSERT_EQ(hold_after_close(*solver, rq, k, soft), LpStatus::optimal);
    EXPECT_NEAR(soft.hold.f_req, expect, 1e-4 * expect);
    EXPECT_TRUE(soft.far_tip_bears[1]);
    EXPECT_GT(soft.hold.f_req, free_split * 1.2);  // the free split leans on B alone
    EXPECT_NEAR(-soft.hold.forces[1].x(), (soft.hold.f_req - kd) / 2, 1e-7 * soft.hold.f_req);
    EXPECT_NEAR(-soft.hold.forces[2].x(), (soft.hold.f_req + kd) / 2, 1e-7 * soft.hold.f_req);
    // Rigid tips (+∞) never reach the far tip; nearly limp ones split the squeeze equally.
    CloseHoldResult rigid, equal;
    ASSERT_EQ(hold_after_close(*solver, rq, std::numeric_limits<double>::infinity(), rigid), LpStatus::optimal);
    EXPECT_NEAR(rigid.hold.f_req, free_split, 1e-4 * free_split);
    EXPECT_FALSE(rigid.far_tip_bears[1]);
    ASSERT_EQ(hold_after_close(*solver, rq, 1e-9, equal), LpStatus::optimal);
    EXPECT_NEAR(equal.hold.f_req, T / (mu * (2 * w + delta / 2)), 1e-4 * equal.hold.f_req);
    EXPECT_TRUE(equal.far_tip_bears[1]);
    // No gap: the equal split at any stiffness, rigid ones too.
    HoldRequest flush = rq;
    flush.contacts[2].contact.p_O.x() = w;
    CloseHoldResult f0, f1;
    ASSERT_EQ(hold_after_close(*solver, flush, std::numeric_limits<double>::infinity(), f0), LpStatus::optimal);
    ASSERT_EQ(hold_after_close(*solver, flush, 300, f1), LpStatus::optimal);
    EXPECT_NEAR(f0.hold.f_req, T / (mu * 2 * w), 1e-4 * f0.hold.f_req);
    EXPECT_NEAR(f0.hold.f_req, f1.hold.f_req, 1e-9 * f1.hold.f_req);
  }
}

TEST(HoldClose, MalformedRequestsNameTheField) {
  Solvers s;
  HoldRequest rq = box_squeeze(20, 25, 0.6, 8);
  CloseHoldResult r;
  auto message = [&](const HoldRequest& q, double k) {
    try {
      (void)hold_after_close(*s.ours, q, k, r);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(rq, 0.0), "hold: tip_stiffness: expected a stiffness > 0 (N/mm), found 0");
  EXPECT_EQ(message(rq, std::nan("")), "hold: tip_stiffness: expected a stiffness > 0 (N/mm), found nan");
  rq.shares = {{1, 0.5, 0.0}};
  EXPECT_EQ(message(rq, 100.0), "hold: shares: expected none (hold_after_close sets them), found 1");
  rq.shares.clear();
  rq.mu = -1;
  EXPECT_NE(message(rq, 100.0).find("hold: mu: expected a friction coefficient > 0"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// The cross-check: random grasps on random boxes, elliptic cylinders and ellipsoids.

struct Shape {
  int kind = 0;  // 0 box, 1 elliptic cylinder, 2 ellipsoid
  Vec3 r;        // half extents / semi-axes (mm)
};

// The line p0 + s·x meets the shape: the entry (smallest s) and exit (largest s), with the
// inward normals there. False when it misses.
bool hits(const Shape& sh, const Vec3& p0, const Vec3& x, Contact& entry, Contact& exit) {
  if (sh.kind == 0) {
    if (std::abs(p0.z()) > sh.r.z()) return false;
    double lo = -1e300, hi = 1e300;
    int lo_axis = -1, hi_axis = -1;
    for (int k = 0; k < 2; ++k) {
      if (std::abs(x(k)) < 1e-12) {
        if (std::abs(p0(k)) > sh.r(k)) return false;
        continue;
      }
      double t0 = (-sh.r(k) - p0(k)) / x(k), t1 = (sh.r(k) - p0(k)) / x(k);
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > lo) lo = t0, lo_axis = k;
      if (t1 < hi) hi = t1, hi_axis = k;
    }
    if (!(lo < hi) || lo_axis < 0 || hi_axis < 0) return false;
    entry.p_O = p0 + lo * x;
    exit.p_O = p0 + hi * x;
    entry.n_O = Vec3::Zero();
    exit.n_O = Vec3::Zero();
    entry.n_O(lo_axis) = x(lo_axis) > 0 ? 1.0 : -1.0;  // inward: along the line's direction at the entry
    exit.n_O(hi_axis) = x(hi_axis) > 0 ? -1.0 : 1.0;
    return true;
  }
  const Vec3 w = sh.kind == 1 ? Vec3(1 / sh.r.x(), 1 / sh.r.y(), 0) : sh.r.cwiseInverse();
  if (sh.kind == 1 && std::abs(p0.z()) > sh.r.z()) return false;
  const Vec3 q = p0.cwiseProduct(w), v = x.cwiseProduct(w);
  const double A = v.squaredNorm(), B = 2 * q.dot(v), C = q.squaredNorm() - 1;
  const double disc = B * B - 4 * A * C;
  if (!(disc > 1e-9)) return false;
  const double s0 = (-B - std::sqrt(disc)) / (2 * A), s1 = (-B + std::sqrt(disc)) / (2 * A);
  entry.p_O = p0 + s0 * x;
  exit.p_O = p0 + s1 * x;
  entry.n_O = -entry.p_O.cwiseProduct(w).cwiseProduct(w).normalized();
  exit.n_O = -exit.p_O.cwiseProduct(w).cwiseProduct(w).normalized();
  return true;
}

struct CrossTally {
  int compared = 0, optimal = 0, infeasible = 0, torsion = 0, edge = 0, failures = 0;
  double max_rel = 0.0, max_abs = 0.0, max_residual = 0.0;
  long iterations = 0;
};

// One seeded grasp: a random box, elliptic cylinder or ellipsoid gripped along a random line by
// one, two or a 2 + 2 finger's tips, random µ, cone, torsion, normals' noise and load. False
// when a tip's line misses the shape (draw again).
bool seeded_request(std::mt19937_64& rng, Shape& sh, HoldRequest& rq, bool& torsion) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  rq = HoldRequest{};
  sh.kind = static_cast<int>(u(rng) * 3);
  sh.r = Vec3(5 + 35 * u(rng), 5 + 35 * u(rng), 5 + 25 * u(rng));
  const double theta = 2 * kPi * u(rng);
  const Vec3 x(std::cos(theta), std::sin(theta), 0), y(-std::sin(theta), std::cos(theta), 0);
  const double y_o = (2 * u(rng) - 1) * 0.6 * std::min(sh.r.x(), sh.r.y());
  const double z_c = (2 * u(rng) - 1) * 0.9 * sh.r.z();
  const double d_f = 2 + 0.8 * std::min(sh.r.x(), sh.r.y()) * u(rng);
  // Tips: finger 1 at lateral 0 (sometimes two, ±d1/2), finger 2 at ±d_f/2 (sometimes one).
  const int layout = static_cast<int>(u(rng) * 10);
  std::vector<std::pair<double, int>> tips;  // (lateral offset, finger)
  if (layout == 0) {
    tips = {{0.0, 1}, {0.0, 2}};
  } else if (layout == 1) {
    const double d1 = d_f * u(rng);
    tips = {{d1 / 2, 1}, {-d1 / 2, 1}, {d_f / 2, 2}, {-d_f / 2, 2}};
  } else {
    tips = {{0.0, 1}, {d_f / 2, 2}, {-d_f / 2, 2}};
  }
  rq.x_g = x;
  rq.mu = 0.05 + 1.45 * u(rng);
  rq.cone_edges = 3 + static_cast<int>(u(rng) * 10);
  torsion = u(rng) < 0.25 || layout == 0;
  const double noise = u(rng) < 0.3 ? 0.3 * u(rng) : 0.0;  // normals off the surface's
  bool ok = true;
  for (const auto& [lat, finger] : tips) {
    Contact entry, exit;
    if (!hits(sh, (y_o + lat) * y + z_c * Vec3::UnitZ(), x, entry, exit)) {
      ok = false;
      break;
    }
    Contact c = finger == 1 ? entry : exit;
    if (noise > 0) c.n_O = (c.n_O + noise * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)).normalized();
    rq.contacts.push_back({c, finger, torsion ? 0.1 + 3 * u(rng) : 0.0});
  }
  if (!ok) return false;
  const Vec3 load_point(sh.r.x() * (2 * u(rng) - 1), sh.r.y() * (2 * u(rng) - 1), sh.r.z() * (2 * u(rng) - 1));
  rq.external = weight_and_load(10 + 990 * u(rng), 9.81, u(rng) < 0.2 ? 0.0 : 10 * u(rng), load_point);
  return true;
}

TEST(HoldCrossCheck, InHouseAgreesWithClpOnTenThousandSeededGrasps) {
  std::mt19937_64 rng(20241115);
  Solvers s;
  CrossTally t;
  HoldResult a, b;
  while (t.compared < 10000) {
    Shape sh;
    HoldRequest rq;
    bool torsion = false;
    if (!seeded_request(rng, sh, rq, torsion)) continue;
    const LpStatus sa = s.ours->solve(rq, a);
    const LpStatus sb = s.clp->solve(rq, b);
    ++t.compared;
    t.torsion += torsion ? 1 : 0;
    t.iterations += a.iterations;
    bool agree = sa == sb && (sa == LpStatus::optimal || sa == LpStatus::infeasible);
    if (sa == LpStatus::optimal && sb == LpStatus::optimal) {
      ++t.optimal;
      const double diff = std::abs(a.f_req - b.f_req);
      const double rel = diff / std::max(std::abs(b.f_req), 1e-300);
      t.max_abs = std::max(t.max_abs, diff);
      if (diff > 1e-9) t.max_rel = std::max(t.max_rel, rel);
      const double residual = equilibrium_residual(rq, a) / std::max(1.0, a.f_req);
      t.max_residual = std::max(t.max_residual, residual);
      agree = agree && (diff <= 1e-9 || rel <= 1e-6) && residual <= 1e-8;
    } else if (sa == LpStatus::infeasible && sb == LpStatus::infeasible) {
      ++t.infeasible;
    } else if (sa == LpStatus::numerical_trouble && sb == LpStatus::optimal && b.f_req > 1e5) {
      // On the edge of feasibility (F_req beyond 10⁵ N, the basis ill-conditioned by as much),
      // the in-house solver may give up. Both answers mean "no gripper holds it": counted and
      // bounded below, not hidden.
      ++t.edge;
      agree = true;
    }
    if (!agree && ++t.failures <= 10) {
      ADD_FAILURE() << "grasp " << t.compared << " (shape " << sh.kind << ", " << rq.contacts.size()
                    << " contacts, µ = " << rq.mu << ", m = " << rq.cone_edges << "): in-house " << to_string(sa)
                    << " F = " << a.f_req << ", Clp " << to_string(sb) << " F = " << b.f_req;
    }
  }
  std::printf("[ cross-check ] hold LP, in-house vs Clp: %d grasps (%d optimal, %d infeasible, %d with torsion; "
              "%d in-house numerical_trouble where Clp's F_req > 1e5 N), max |ΔF_req| = %.3g N, max relative "
              "(where > 1e-9 N) = %.3g, max residual/F = %.3g, %.2f pivots\n",
              t.compared, t.optimal, t.infeasible, t.torsion, t.edge, t.max_abs, t.max_rel, t.max_residual,
              static_cast<double>(t.iterations) / t.compared);
  EXPECT_EQ(t.failures, 0);
  EXPECT_LE(t.edge, 2);
  EXPECT_GE(t.optimal, 5000);
  EXPECT_GE(t.infeasible, 300);
  EXPECT_GE(t.torsion, 2000);
}

// hold_after_close on seeded grasps (three contacts and a 2 + 2 finger's four), a random tip
// stiffness: both solvers give the same F, it is never below the free split's (each regime
// restricts SPEC §11.3's LP), and the forces keep the close's split — a far tip that bears takes
// (F − kδ)/2 of its finger's squeeze, from F ≥ kδ; one that does not bears nothing, below kδ.
TEST(HoldCrossCheck, TheCloseSplitAgreesWithClpAndNeverNeedsLessForce) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Solvers s;
  int compared = 0, optimal = 0, far_off = 0, far_on = 0, raised = 0, failures = 0, four = 0;
  double max_rel = 0.0;
  HoldResult free_split;
  CloseHoldResult a, b;
  while (compared < 600) {
    Shape sh;
    HoldRequest rq;
    bool torsion = false;
    if (!seeded_request(rng, sh, rq, torsion)) continue;
    if (rq.contacts.size() < 3) continue;
    const double k = 20 + 1000 * u(rng);  // N/mm
    ++compared;
    four += rq.contacts.size() == 4 ? 1 : 0;
    const LpStatus sa = hold_after_close(*s.ours, rq, k, a);
    const LpStatus sb = hold_after_close(*s.clp, rq, k, b);
    const LpStatus sf = s.clp->solve(rq, free_split);
    bool ok = sa == sb || (sa == LpStatus::numerical_trouble && sb == LpStatus::optimal && b.hold.f_req > 1e5);
    if (sa == LpStatus::optimal && sb == LpStatus::optimal) {
      ++optimal;
      const double rel = std::abs(a.hold.f_req - b.hold.f_req) / std::max(1.0, b.hold.f_req);
      max_rel = std::max(max_rel, rel);
      ok = ok && rel <= 1e-6 && a.far_tip_bears == b.far_tip_bears && a.gap_mm == b.gap_mm;
      ok = ok && sf == LpStatus::optimal && a.hold.f_req >= free_split.f_req * (1 - 1e-7) - 1e-9;
      raised += a.hold.f_req > free_split.f_req * (1 + 1e-6) ? 1 : 0;
      for (int finger = 1; finger <= 2; ++finger) {
        std::vector<std::size_t> on;
        for (std::size_t i = 0; i < rq.contacts.size(); ++i) {
          if (rq.contacts[i].finger == finger) on.push_back(i);
        }
        if (on.size() != 2) continue;
        const double sign = finger == 1 ? 1.0 : -1.0;
        const double p0 = sign * rq.x_g.dot(rq.contacts[on[0]].contact.p_O), p1 = sign * rq.x_g.dot(rq.contacts[on[1]].contact.p_O);
        const std::size_t far = p1 < p0 ? on[0] : on[1];
        const double gap = std::abs(p0 - p1), onset = gap == 0.0 ? 0.0 : k * gap;
        ok = ok && a.gap_mm[static_cast<std::size_t>(finger - 1)] == gap;
        const double push_far = sign * rq.x_g.dot(a.hold.forces[far]);
        const double tol = 1e-7 * std::max(1.0, a.hold.f_req);
        if (a.far_tip_bears[static_cast<std::size_t>(finger - 1)]) {
          ++far_on;
          ok = ok && a.hold.f_req >= onset - tol && std::abs(push_far - (a.hold.f_req - onset) / 2) <= tol;
        } else {
          ++far_off;
          ok = ok && a.hold.f_req <= onset + tol && a.hold.forces[far] == Vec3::Zero();
        }
      }
    }
    if (!ok && ++failures <= 10) {
      ADD_FAILURE() << "grasp " << compared << " (" << rq.contacts.size() << " contacts, k = " << k << "): in-house "
                    << to_string(sa) << " F = " << a.hold.f_req << ", Clp " << to_string(sb) << " F = " << b.hold.f_req
                    << ", free split " << to_string(sf) << " F = " << free_split.f_req;
    }
  }
  std::printf("[ cross-check ] the close's split, in-house vs Clp: %d grasps (%d of four contacts, %d optimal; far tips "
              "bearing %d, off %d; %d needing more force than the free split), max relative ΔF = %.3g\n",
              compared, four, optimal, far_on, far_off, raised, max_rel);
  EXPECT_EQ(failures, 0);
  EXPECT_GE(optimal, 250);
  EXPECT_GE(far_on, 100);
  EXPECT_GE(far_off, 30);
  EXPECT_GE(four, 30);
  EXPECT_GE(raised, 100);
}

}  // namespace
}  // namespace fingerforge::grasp
