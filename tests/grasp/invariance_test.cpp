// Invariances of the measures (issue 3 item 7): turning about z, turning about another axis
// through the COM, permuting the contacts, scaling the normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

using test::measure;
using test::rotated;
using test::rotation;

constexpr double kMu = 0.6;

double epsilon_of(const ContactSet& c, double rho = 10.0) {
  EpsilonOptions eo;
  eo.cone_edges = 8;
  eo.torque_scale = rho;
  EpsilonResult r;
  EXPECT_EQ(ferrari_canny(c, kMu, eo, r), EpsilonStatus::ok);
  return r.epsilon;
}

// A few sets: Table 1 and seeded random ones (force closure and not), with normals away from
// vertical so that the e_x fallback of SPEC §5 is not involved.
std::vector<ContactSet> sample_sets() {
  std::vector<ContactSet> sets = {test::table1_object1(), test::table1_object2()};
  std::mt19937_64 rng(77);
  while (sets.size() < 14) {
    ContactSet c = test::random_inward(rng, 12.0, 0.6, 4.0);
    bool steep = false;
    for (const auto& k : c) steep = steep || std::abs(k.n_O.normalized().z()) > 0.95;
    if (!steep) sets.push_back(c);
  }
  return sets;
}

void expect_same_measures(const test::Measures& a, const test::Measures& b, const std::string& what) {
  EXPECT_EQ(a.svd.rank, b.svd.rank) << what;
  EXPECT_EQ(a.lp.force_closure, b.lp.force_closure) << what;
  EXPECT_NEAR(a.lp.d, b.lp.d, 1e-12) << what;
  EXPECT_NEAR(a.q_fc, b.q_fc, 1e-12) << what;
  EXPECT_NEAR(a.q_com, b.q_com, 1e-12) << what;
  EXPECT_NEAR(a.v, b.v, 1e-12 * a.v) << what;
  EXPECT_LT(((a.svd.sigma - b.svd.sigma).array() / a.svd.sigma(0)).abs().maxCoeff(), 1e-13) << what;
}

TEST(Invariance, TurningAboutZChangesNothing) {
  int closure = 0;
  for (const auto& c : sample_sets()) {
    const auto base = measure(c, kMu);
    closure += base.lp.force_closure ? 1 : 0;
    const double eps = epsilon_of(c);
    for (double angle : {0.1, 1.0, 2.5, -0.7, 3.14159}) {
      const ContactSet r = rotated(c, rotation(Vec3::UnitZ(), angle));
      expect_same_measures(base, measure(r, kMu), "Rz " + std::to_string(angle));
      EXPECT_NEAR(epsilon_of(r), eps, 1e-9) << angle;
    }
  }
  EXPECT_GE(closure, 3);
}

TEST(Invariance, TurningAboutAnotherAxisKeepsSingularValuesButNotTheFrictionMeasures) {
  // σ(G) does not depend on the frame (G = G_world·blockdiag(R_i)), so v is unchanged. The
  // friction pyramid of SPEC §5 is tied to e_z, not to the part, so when the part turns about
  // a horizontal axis its pyramids turn relative to it and Q_fc and ε change.
  bool qfc_changed = false;
  bool eps_changed = false;
  for (const auto& c : sample_sets()) {
    const auto base = measure(c, kMu);
    const double eps = epsilon_of(c);
    for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 2, 0.5)}) {
      const ContactSet r = rotated(c, rotation(axis, 0.7));
      const auto m = measure(r, kMu);
      EXPECT_EQ(m.svd.rank, base.svd.rank);
      EXPECT_LT(((m.svd.sigma - base.svd.sigma).array() / base.svd.sigma(0)).abs().maxCoeff(), 1e-13);
      EXPECT_NEAR(m.v, base.v, 1e-12 * base.v);
      qfc_changed = qfc_changed || std::abs(m.q_fc - base.q_fc) > 1e-3;
      eps_changed = eps_changed || std::abs(epsilon_of(r) - eps) > 1e-3;
    }
  }
  EXPECT_TRUE(qfc_changed);
  EXPECT_TRUE(eps_changed);
}

TEST(Invariance, OneSetShowsBothFacts) {
  // A fixed set that needs friction: turned 0.7 rad about x, v stays and Q_fc moves.
  std::mt19937_64 rng(5);
  ContactSet c;
  test::Measures base;
  do {
    c = test::random_inward(rng, 12.0, 0.5, 3.0);
    base = measure(c, kMu);
  } while (!(base.lp.force_closure && base.q_fc < 0.9));
  const ContactSet r = rotated(c, rotation(Vec3::UnitX(), 0.7));
  const auto m = measure(r, kMu);
  EXPECT_NEAR(m.v, base.v, 1e-12 * base.v);
  EXPECT_GT(std::abs(m.q_fc - base.q_fc), 1e-3) << base.q_fc << " vs " << m.q_fc;
  EXPECT_GT(std::abs(epsilon_of(r) - epsilon_of(c)), 1e-4);
  // Turning about z instead leaves Q_fc alone.
  EXPECT_NEAR(measure(rotated(c, rotation(Vec3::UnitZ(), 0.7)), kMu).q_fc, base.q_fc, 1e-12);
}

TEST(Invariance, PermutingContactsChangesNothing) {
  for (const auto& c : sample_sets()) {
    const auto base = measure(c, kMu);
    const double eps = epsilon_of(c);
    std::array<int, 3> p = {0, 1, 2};
    while (std::next_permutation(p.begin(), p.end())) {
      const ContactSet q = {c[static_cast<std::size_t>(p[0])], c[static_cast<std::size_t>(p[1])],
                            c[static_cast<std::size_t>(p[2])]};
      expect_same_measures(base, measure(q, kMu), "permutation");
      EXPECT_NEAR(epsilon_of(q), eps, 1e-9);
    }
  }
}

TEST(Invariance, ScalingNormalsChangesNothing) {
  for (const auto& c : sample_sets()) {
    const auto base = measure(c, kMu);
    const double eps = epsilon_of(c);
    for (double s : {1e-3, 0.5, 7.0, 1e4}) {
      ContactSet q = c;
      for (int i = 0; i < 3; ++i) q[i].n_O *= s * (1.0 + 0.5 * i);  // different lengths per contact
      expect_same_measures(base, measure(q, kMu), "scale " + std::to_string(s));
      EXPECT_NEAR(epsilon_of(q), eps, 1e-9);
    }
  }
}

}  // namespace
}  // namespace fingerforge::grasp
