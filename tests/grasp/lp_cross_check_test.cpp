// The licence of the in-house LP solver (issue 3 item 9; CONVENTIONS habit 10): on more than
// 10,000 seeded random contact sets — force closure, not force closure, near the boundary, and
// rank-deficient — it agrees with COIN-OR Clp on the verdict and on d* within 1e-9.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

constexpr double kAgreement = 1e-9;

struct Tally {
  int compared = 0;
  int closure = 0;
  int no_closure = 0;
  int rank_deficient = 0;
  int failures = 0;
  double max_diff = 0.0;
};

// The largest violation of the SPEC §6 constraints by (λ, d), for an independent check of the
// in-house optimum (it must be a feasible point, not just a number).
double violation(const GraspMatrix& G, const ContactForces& l, double d, double mu) {
  const double a = mu / std::sqrt(2.0);
  double v = (G * l).cwiseAbs().maxCoeff();
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double n = l(3 * i), t = l(3 * i + 1), o = l(3 * i + 2);
    sum += n;
    v = std::max({v, t + d - a * n, -t + d - a * n, o + d - a * n, -o + d - a * n});
  }
  return std::max(v, sum - 3.0);
}

class CrossCheck {
 public:
  explicit CrossCheck(ClpForm form = ClpForm::normalized)
      : ours_(make_lp_solver(LpBackend::in_house)), clp_(make_clp_solver(form)) {}

  double d_ours(const GraspMatrix& G, const GraspSvd& s, double mu) {
    LpResult r;
    (void)ours_->solve(ForceClosureLp{G, s, mu}, r);
    return r.d;
  }

  void compare(const ContactSet& c, double mu, const std::string& family, Tally& t) {
    const GraspMatrix G = grasp_matrix(c);
    const GraspSvd s = decompose(G);
    LpResult a;
    LpResult b;
    const LpStatus sa = ours_->solve(ForceClosureLp{G, s, mu}, a);
    const LpStatus sb = clp_->solve(ForceClosureLp{G, s, mu}, b);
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
  std::unique_ptr<LpSolver> ours_;
  std::unique_ptr<LpSolver> clp_;
};

void report(const char* name, const Tally& t, int sets) {
  std::printf("[ cross-check ] %s: %d contact sets, %d LPs (%d force closure, %d not, %d rank < 6), max |Δd*| = %.3g\n",
              name, sets, t.compared, t.closure, t.no_closure, t.rank_deficient, t.max_diff);
}

TEST(LpCrossCheck, InHouseAgreesWithClpOnTenThousandSeededSets) {
  std::mt19937_64 rng(20240501);
  std::uniform_real_distribution<double> mu_dist(0.1, 1.5);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  CrossCheck check;
  Tally t;
  int sets = 0;

  // A: contacts around a part, normals roughly inwards (a mixture of verdicts).
  for (int i = 0; i < 5000; ++i, ++sets) {
    const double noise = 0.2 + 0.8 * (i % 5) / 4.0;
    check.compare(test::random_inward(rng, 5.0 + 20.0 * std::abs(uni(rng)), noise, 5.0 * std::abs(uni(rng))),
                  mu_dist(rng), "inward", t);
  }
  // B: uniformly random normals (mostly not force closure).
  for (int i = 0; i < 1500; ++i, ++sets) check.compare(test::random_inward(rng, 15.0, 50.0, 10.0), mu_dist(rng), "random", t);
  // C: the paper's setting: contacts in one plane z = 0, horizontal normals.
  for (int i = 0; i < 2000; ++i, ++sets) {
    ContactSet c = test::random_inward(rng, 15.0, 0.5, 0.0);
    for (auto& k : c) k.n_O.z() = 0.0;
    if (c[0].n_O.norm() < 1e-6 || c[1].n_O.norm() < 1e-6 || c[2].n_O.norm() < 1e-6) continue;
    check.compare(c, mu_dist(rng), "planar", t);
  }
  // D: rank-deficient sets: collinear or coincident contacts.
  for (int i = 0; i < 300; ++i, ++sets) {
    ContactSet c = test::random_inward(rng, 10.0, 0.5, 2.0);
    if (i % 2 == 0) {
      const Vec3 dir = Vec3(uni(rng), uni(rng), uni(rng)).normalized();
      for (auto& k : c) k.p_O = c[0].p_O + 10.0 * uni(rng) * dir;
    } else {
      c[1].p_O = c[0].p_O;
    }
    check.compare(c, mu_dist(rng), "rank-deficient", t);
  }
  // E: near the boundary. For a force-closure set, µ_c is the critical friction (d* = 0 below
  // it, > 0 above); µ_t is where d* crosses the 1e-9 threshold, and µ_lo, µ_hi where
  // d* = 0.5e-9 and 2e-9 (the verdict is then decided by a margin of ≥ 5e-10, far above
  // either solver's error). Bisection uses the in-house solver; every LP is then compared.
  int near = 0;
  while (near < 1500) {
    const ContactSet c = test::random_inward(rng, 12.0, 0.7, 3.0);
    const GraspMatrix G = grasp_matrix(c);
    const GraspSvd s = decompose(G);
    if (s.rank < 6 || check.d_ours(G, s, 3.0) <= 1e-6) continue;
    auto bisect = [&](double level) {
      double lo = 0.0;
      double hi = 3.0;
      for (int k = 0; k < 80; ++k) {
        const double mid = 0.5 * (lo + hi);
        (check.d_ours(G, s, mid) > level ? hi : lo) = mid;
      }
      return hi;
    };
    const double mu_c = bisect(0.0);
    if (mu_c < 0.02) continue;  // squeezes without friction: no critical µ
    ++near;
    ++sets;
    for (double delta : {-1e-3, -1e-6, -1e-9, 0.0, 1e-6, 1e-3}) check.compare(c, mu_c * (1.0 + delta), "critical µ", t);
    check.compare(c, bisect(0.5e-9), "d* = 0.5e-9", t);
    check.compare(c, bisect(2e-9), "d* = 2e-9", t);
  }
  report("in-house vs Clp", t, sets);
  EXPECT_GE(sets, 10000);
  EXPECT_GE(t.closure, 2000);
  EXPECT_GE(t.no_closure, 2000);
  EXPECT_GE(t.rank_deficient, 250);
  EXPECT_EQ(t.failures, 0);
}

TEST(LpCrossCheck, ClpOnTheLiteralSpecFormAgreesAwayFromTheCriticalFriction) {
  // The reference states the LP with Σλ_n = 3 and d ≥ 0 (grasp/lp.hpp, ClpForm); SPEC's own form
  // (free variables, Σλ_n ≤ 3) gives the same optimum wherever Clp does not stall on the
  // degenerate origin, i.e. away from the critical µ.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> mu_dist(0.1, 1.5);
  CrossCheck check(ClpForm::literal);
  Tally t;
  for (int i = 0; i < 2000; ++i) check.compare(test::random_inward(rng, 15.0, 0.2 + 0.2 * (i % 4), 4.0), mu_dist(rng), "literal", t);
  report("in-house vs Clp (literal SPEC form)", t, 2000);
  EXPECT_GE(t.closure, 300);
  EXPECT_EQ(t.failures, 0);
}

}  // namespace
}  // namespace fingerforge::grasp
