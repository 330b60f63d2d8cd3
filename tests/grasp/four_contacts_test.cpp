// Four contacts (issue 17 §1: a 2 + 2 finger): G is 6 × 12, the force-closure LP's Σλ_n ≤ 4 and
// Q_com = 1/(4‖λ‖∞) (SPEC §§3–6 read with n_c = 4). Hand-derived cases, invariances, and the
// in-house LP against COIN-OR Clp on more than 10,000 seeded four-contact sets, as for three
// (lp_cross_check_test.cpp): the verdict and d* within 1e-9.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

constexpr double kAgreement = 1e-9;

struct Four {
  GraspSvd4 svd;
  LpResult4 lp;
  double q_fc = 0.0, q_com = 0.0;
};

Four measure4(const ContactSet4& c, double mu, LpBackend backend = LpBackend::in_house) {
  Four f;
  const GraspMatrix4 G = grasp_matrix(c);
  f.svd = decompose(G);
  auto solver = make_lp_solver(backend);
  (void)solver->solve(ForceClosureLp4{G, f.svd, mu}, f.lp);
  f.q_fc = q_fc(f.lp, mu);
  f.q_com = q_com(f.svd);
  return f;
}

// Four contacts 90° apart on a circle of radius r in z = 0, normals to the centre.
ContactSet4 circle4(double r, double phase = 0.0) {
  ContactSet4 c;
  for (int i = 0; i < 4; ++i) {
    const double a = phase + i * M_PI / 2;
    c[static_cast<std::size_t>(i)] = {Vec3(r * std::cos(a), r * std::sin(a), 0), Vec3(-std::cos(a), -std::sin(a), 0)};
  }
  return c;
}

TEST(FourContacts, FourContactsAroundACircleGiveQfc1AndQcom1) {
  // λ_n = 1 at every contact and no tangential force balances (the normals cancel and pass
  // through the centre), so d = a·1; and d ≤ a·min λ_n ≤ a·(Σλ_n)/4 ≤ a: d* = a = µ/√2, Q_fc = 1.
  // The weight at the centre splits evenly: each contact carries 1/4 N along z, Q_com =
  // 1/(4·1/4) = 1.
  for (const double mu : {0.2, 0.6, 1.2}) {
    for (const LpBackend b : {LpBackend::in_house, LpBackend::clp}) {
      const Four f = measure4(circle4(10.0, 0.3), mu, b);
      EXPECT_EQ(f.svd.rank, 6);
      EXPECT_EQ(f.lp.status, LpStatus::optimal);
      EXPECT_TRUE(f.lp.force_closure);
      EXPECT_NEAR(f.lp.d, mu / std::sqrt(2.0), 1e-12) << to_string(b);
      EXPECT_NEAR(f.q_fc, 1.0, 1e-12);
    }
    EXPECT_NEAR(measure4(circle4(10.0, 0.3), mu).q_com, 1.0, 1e-12);
  }
  // G's columns: contact i's frame R_i and r_i × R_i (SPEC §5), 12 of them.
  const ContactSet4 c = circle4(10.0);
  const GraspMatrix4 G = grasp_matrix(c);
  for (int i = 0; i < 4; ++i) {
    const Mat3 R = contact_frame(c[static_cast<std::size_t>(i)].n_O);
    const Mat3 top = G.block<3, 3>(0, 3 * i);
    EXPECT_LE((top - R).cwiseAbs().maxCoeff(), 1e-15) << i;
    for (int k = 0; k < 3; ++k) {
      const Vec3 col = G.block<3, 1>(3, 3 * i + k);
      EXPECT_LE((col - c[static_cast<std::size_t>(i)].p_O.cross(R.col(k))).cwiseAbs().maxCoeff(), 1e-13) << i << k;
    }
  }
}

TEST(FourContacts, EqualNormalsAreNoClosureAndTheLastContactCounts) {
  // Four contacts pushing the same way: fact 2 of lp_in_house.cpp, d* = 0 exactly.
  ContactSet4 c;
  for (int i = 0; i < 4; ++i) c[static_cast<std::size_t>(i)] = {Vec3(i, 2.0 * i, 0), Vec3(1, 0, 0)};
  for (const LpBackend b : {LpBackend::in_house, LpBackend::clp}) {
    const Four f = measure4(c, 0.6, b);
    EXPECT_EQ(f.lp.status, LpStatus::optimal);
    EXPECT_FALSE(f.lp.force_closure);
    EXPECT_EQ(f.q_fc, 0.0);
  }
  // A 2 + 2 box grasp (two tips a side, square on), then the fourth contact turned to push the
  // same way as its neighbour on finger 2: the opposing pair is gone and so is force closure.
  ContactSet4 box{{{Vec3(-30, 8, 0), Vec3(1, 0, 0)},
                   {Vec3(-30, -8, 0), Vec3(1, 0, 0)},
                   {Vec3(30, 8, 0), Vec3(-1, 0, 0)},
                   {Vec3(30, -8, 0), Vec3(-1, 0, 0)}}};
  const Four ok = measure4(box, 0.6);
  EXPECT_TRUE(ok.lp.force_closure);
  EXPECT_GT(ok.q_fc, 0.1);
  box[3].n_O = Vec3(1, 0, 0);
  box[2].n_O = Vec3(1, 0, 0);
  EXPECT_FALSE(measure4(box, 0.6).lp.force_closure);
}

TEST(FourContacts, MeasuresAreInvariantUnderRotationAndContactOrder) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  int closure = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ContactSet4 c;
    for (auto& k : c) {
      k.p_O = Vec3(15 * u(rng), 15 * u(rng), 3 * u(rng));
      k.n_O = (-Vec3(k.p_O.x(), k.p_O.y(), 0).normalized() + 0.4 * Vec3(u(rng), u(rng), u(rng))).normalized();
    }
    const double mu = 0.3 + 0.5 * (u(rng) + 1);
    const Four a = measure4(c, mu);
    // The contact frames' tangents follow e_z × n (SPEC §5), so only turns about z keep them.
    ContactSet4 turned = c;
    const Mat3 R = test::rotation(Vec3::UnitZ(), 2.0 * u(rng));
    for (auto& k : turned) {
      k.p_O = R * k.p_O;
      k.n_O = R * k.n_O;
    }
    ContactSet4 swapped = c;
    std::swap(swapped[0], swapped[2]);
    std::swap(swapped[1], swapped[3]);
    const Four b = measure4(turned, mu), s = measure4(swapped, mu);
    EXPECT_EQ(a.lp.force_closure, b.lp.force_closure) << trial;
    EXPECT_EQ(a.lp.force_closure, s.lp.force_closure) << trial;
    EXPECT_NEAR(a.lp.d, b.lp.d, 1e-9) << trial;
    EXPECT_NEAR(a.lp.d, s.lp.d, 1e-9) << trial;
    EXPECT_NEAR(a.q_com, b.q_com, 1e-9) << trial;
    EXPECT_NEAR(a.q_com, s.q_com, 1e-9) << trial;
    EXPECT_NEAR(a.svd.volume(), s.svd.volume(), 1e-9 * a.svd.volume()) << trial;
    closure += a.lp.force_closure ? 1 : 0;
  }
  EXPECT_GT(closure, 40);
}

// The largest violation of the four-contact LP's constraints by (λ, d).
double violation(const GraspMatrix4& G, const ContactForces4& l, double d, double mu) {
  const double a = mu / std::sqrt(2.0);
  double v = (G * l).cwiseAbs().maxCoeff();
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double n = l(3 * i), t = l(3 * i + 1), o = l(3 * i + 2);
    sum += n;
    v = std::max({v, t + d - a * n, -t + d - a * n, o + d - a * n, -o + d - a * n});
  }
  return std::max(v, sum - 4.0);
}

struct Tally {
  int compared = 0, closure = 0, no_closure = 0, rank_deficient = 0, failures = 0;
  double max_diff = 0.0;
};

class CrossCheck4 {
 public:
  CrossCheck4() : ours_(make_lp_solver(LpBackend::in_house)), clp_(make_clp_solver()) {}
  double d_ours(const GraspMatrix4& G, const GraspSvd4& s, double mu) {
    LpResult4 r;
    (void)ours_->solve(ForceClosureLp4{G, s, mu}, r);
    return r.d;
  }
  void compare(const ContactSet4& c, double mu, const std::string& family, Tally& t) {
    const GraspMatrix4 G = grasp_matrix(c);
    const GraspSvd4 s = decompose(G);
    LpResult4 a, b;
    const LpStatus sa = ours_->solve(ForceClosureLp4{G, s, mu}, a);
    const LpStatus sb = clp_->solve(ForceClosureLp4{G, s, mu}, b);
    ++t.compared;
    (a.force_closure ? t.closure : t.no_closure) += 1;
    t.rank_deficient += s.rank < 6 ? 1 : 0;
    const double diff = std::abs(a.d - b.d);
    t.max_diff = std::max(t.max_diff, diff);
    const double viol = violation(G, a.lambda, a.d, mu);
    const bool ok = sa == LpStatus::optimal && sb == LpStatus::optimal && a.force_closure == b.force_closure &&
                    diff <= kAgreement && viol <= 1e-12;
    if (!ok && ++t.failures <= 10) {
      ADD_FAILURE() << family << ": µ = " << mu << ", rank " << s.rank << ": in-house " << to_string(sa)
                    << " d* = " << a.d << " (fc " << a.force_closure << ", violation " << viol << "), Clp "
                    << to_string(sb) << " d* = " << b.d << " (fc " << b.force_closure << ")";
    }
  }

 private:
  std::unique_ptr<LpSolver> ours_, clp_;
};

ContactSet4 random_inward4(std::mt19937_64& rng, double size, double noise, double z_extent) {
  return test::random_inward<4>(rng, size, noise, z_extent);
}

TEST(FourContacts, InHouseAgreesWithClpOnTenThousandSeededSets) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> mu_dist(0.1, 1.5);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  CrossCheck4 check;
  Tally t;
  int sets = 0;
  // A: around a part, normals roughly inwards (a mixture of verdicts).
  for (int i = 0; i < 5000; ++i, ++sets) {
    const double noise = 0.2 + 0.8 * (i % 5) / 4.0;
    check.compare(random_inward4(rng, 5.0 + 20.0 * std::abs(uni(rng)), noise, 5.0 * std::abs(uni(rng))), mu_dist(rng),
                  "inward", t);
  }
  // B: uniformly random normals (mostly not force closure).
  for (int i = 0; i < 1500; ++i, ++sets) check.compare(random_inward4(rng, 15.0, 50.0, 10.0), mu_dist(rng), "random", t);
  // C: the 2 + 2 finger's setting: in one plane, two contacts a side, horizontal normals.
  for (int i = 0; i < 2200; ++i, ++sets) {
    ContactSet4 c = random_inward4(rng, 15.0, 0.5, 0.0);
    for (auto& k : c) k.n_O.z() = 0.0;
    if (std::any_of(c.begin(), c.end(), [](const Contact& k) { return k.n_O.norm() < 1e-6; })) continue;
    check.compare(c, mu_dist(rng), "planar", t);
  }
  // D: rank-deficient: collinear or coincident contacts.
  for (int i = 0; i < 300; ++i, ++sets) {
    ContactSet4 c = random_inward4(rng, 10.0, 0.5, 2.0);
    if (i % 2 == 0) {
      const Vec3 dir = Vec3(uni(rng), uni(rng), uni(rng)).normalized();
      for (auto& k : c) k.p_O = c[0].p_O + 10.0 * uni(rng) * dir;
    } else {
      c[1].p_O = c[0].p_O;
      c[3].p_O = c[2].p_O;
      c[3].n_O = c[2].n_O;
    }
    check.compare(c, mu_dist(rng), "rank-deficient", t);
  }
  // E: near the boundary: the critical µ by bisection on the in-house d*, then µ around it
  // and where d* = 0.5e-9 and 2e-9 (the verdict decided by a margin of ≥ 5e-10).
  int near = 0;
  while (near < 1000) {
    const ContactSet4 c = random_inward4(rng, 12.0, 0.7, 3.0);
    const GraspMatrix4 G = grasp_matrix(c);
    const GraspSvd4 s = decompose(G);
    if (s.rank < 6 || check.d_ours(G, s, 3.0) <= 1e-6) continue;
    auto bisect = [&](double level) {
      double lo = 0.0, hi = 3.0;
      for (int k = 0; k < 80; ++k) {
        const double mid = 0.5 * (lo + hi);
        (check.d_ours(G, s, mid) > level ? hi : lo) = mid;
      }
      return hi;
    };
    const double mu_c = bisect(0.0);
    if (mu_c < 0.02) continue;
    ++near;
    ++sets;
    for (double delta : {-1e-3, -1e-6, 0.0, 1e-6, 1e-3}) check.compare(c, mu_c * (1.0 + delta), "critical µ", t);
    check.compare(c, bisect(0.5e-9), "d* = 0.5e-9", t);
    check.compare(c, bisect(2e-9), "d* = 2e-9", t);
  }
  std::printf("[ cross-check ] four contacts, in-house vs Clp: %d contact sets, %d LPs (%d force closure, %d not, %d "
              "rank < 6), max |Δd*| = %.3g\n",
              sets, t.compared, t.closure, t.no_closure, t.rank_deficient, t.max_diff);
  EXPECT_GE(sets, 10000);
  EXPECT_GE(t.closure, 2000);
  EXPECT_GE(t.no_closure, 2000);
  EXPECT_GE(t.rank_deficient, 250);
  EXPECT_EQ(t.failures, 0);
}

}  // namespace
}  // namespace fingerforge::grasp
