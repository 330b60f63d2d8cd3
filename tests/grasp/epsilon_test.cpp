// Ferrari–Canny ε (SPEC §8; issue 3 item 4): a case checked by hand, Qhull against a brute-force
// enumeration of supporting hyperplanes, the origin outside, degenerate input, silence.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

std::vector<Wrench> primitive_wrenches(const ContactSet& c, double mu, int m, double rho) {
  std::vector<Wrench> w;
  for (const auto& k : c) {
    const Mat3 R = contact_frame(k.n_O);
    for (int j = 0; j < m; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / m;
      const Vec3 f = R.col(0) + mu * (std::cos(phi) * R.col(1) + std::sin(phi) * R.col(2));
      Wrench x;
      x << f, k.p_O.cross(f) / rho;
      w.push_back(x);
    }
  }
  return w;
}

// The distance from the origin to the nearest facet hyperplane, by trying every 6 points, O(C(n,6)).
// Six points with A (their rows) of rank 6 span the hyperplane u·x = 1, u = A⁻¹·1: it supports
// a facet with the origin inside if every point has u·x ≤ 1 (distance 1/|u|), and one with the
// origin beyond it if every point has u·x ≥ 1. Rank 5 means a hyperplane through the origin;
// if it supports the set, the origin is on the boundary. Returns 0 unless strictly inside.
double brute_force_epsilon(const std::vector<Wrench>& w) {
  const int n = static_cast<int>(w.size());
  const double tol = 1e-9;
  double best = std::numeric_limits<double>::infinity();
  bool not_inside = false;
  std::array<int, 6> idx{};
  std::function<void(int, int)> choose = [&](int start, int k) {
    if (k == 6) {
      Eigen::Matrix<double, 6, 6> A;
      for (int r = 0; r < 6; ++r) A.row(r) = w[static_cast<std::size_t>(idx[static_cast<std::size_t>(r)])].transpose();
      Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(A);
      lu.setThreshold(1e-10);
      if (lu.rank() == 6) {
        const Wrench u = lu.solve(Wrench::Ones());
        bool below = true;
        bool above = true;
        for (const auto& x : w) {
          below = below && u.dot(x) <= 1.0 + tol;
          above = above && u.dot(x) >= 1.0 - tol;
        }
        if (below) best = std::min(best, 1.0 / u.norm());
        if (above) not_inside = true;
      } else if (lu.rank() == 5) {
        const Wrench u = lu.kernel().col(0).normalized();
        double lo = 0.0;
        double hi = 0.0;
        for (const auto& x : w) {
          lo = std::min(lo, u.dot(x));
          hi = std::max(hi, u.dot(x));
        }
        if (lo > -tol || hi < tol) not_inside = true;
      }
      return;
    }
    for (int i = start; i < n; ++i) {
      idx[static_cast<std::size_t>(k)] = i;
      choose(i + 1, k + 1);
    }
  };
  choose(0, 0);
  return not_inside || !std::isfinite(best) ? 0.0 : best;
}

EpsilonResult run(const ContactSet& c, double mu, int m, double rho) {
  EpsilonOptions eo;
  eo.cone_edges = m;
  eo.torque_scale = rho;
  EpsilonResult r;
  (void)ferrari_canny(c, mu, eo, r);
  return r;
}

TEST(Epsilon, Table1Object2WithThreeEdgesByHand) {
  // Object 2, m = 3, ρ = R = 10. With t_i = e_z × n_i and o_i = e_z (horizontal normals),
  // w_ij = (n_i + µ c_j t_i, µ s_j | µ s_j t_i, −µ c_j), (c_j, s_j) = (cos, sin)(2πj/3), and
  // t_1 = (1/2, −√3/2, 0), t_2 = (1/2, √3/2, 0), t_3 = (−1, 0, 0). For the unit vector
  // u = (0, 0, 1, −2, −2√3, −√3)/√20:
  //   u·w_ij = µ/√20 · [s_j (1 − 2 t_i,x − 2√3 t_i,y) + √3 c_j], and 1 − 2t_x − 2√3t_y = 3, −3, 3,
  // so u·w_ij = µ√3/√20 for six wrenches (i = 1, 3: j = 0, 1; i = 2: j = 0, 2) and −2µ√3/√20 for
  // the other three: a facet at distance µ√(3/20) from the origin. It is the nearest one
  // (checked against every 6-subset below), so ε = µ·√(3/20).
  const ContactSet c = test::table1_object2();
  const double s3 = std::sqrt(3.0);
  const Wrench u = (Wrench() << 0, 0, 1, -2, -2 * s3, -s3).finished() / std::sqrt(20.0);
  for (double mu : {0.6, 0.3}) {
    const double expected = mu * std::sqrt(3.0 / 20.0);
    const auto w = primitive_wrenches(c, mu, 3, 10.0);
    int on_facet = 0;
    for (const auto& x : w) {
      const double h = u.dot(x);
      if (std::abs(h - expected) < 1e-14) ++on_facet;
      else EXPECT_NEAR(h, -2.0 * expected, 1e-14);
    }
    EXPECT_EQ(on_facet, 6);
    EXPECT_NEAR(brute_force_epsilon(w), expected, 1e-14);
    const EpsilonResult r = run(c, mu, 3, 10.0);
    EXPECT_EQ(r.status, EpsilonStatus::ok);
    EXPECT_TRUE(r.origin_inside);
    EXPECT_NEAR(r.epsilon, expected, 1e-12) << mu;
  }
}

TEST(Epsilon, QhullMatchesBruteForceEnumeration) {
  std::mt19937_64 rng(8);
  int inside = 0;
  int outside = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const ContactSet c = test::random_inward(rng, 10.0, 0.1 + 0.1 * (trial % 5), 3.0);
    const int m = trial % 2 == 0 ? 3 : 4;
    const double rho = 5.0 + trial;
    const EpsilonResult r = run(c, 1.0, m, rho);
    ASSERT_EQ(r.status, EpsilonStatus::ok);
    const double bf = brute_force_epsilon(primitive_wrenches(c, 1.0, m, rho));
    EXPECT_NEAR(r.epsilon, bf, 1e-10) << trial;
    (r.origin_inside ? inside : outside) += 1;
  }
  EXPECT_GE(inside, 5);
  EXPECT_GE(outside, 5);
}

TEST(Epsilon, EightEdgesMatchBruteForce) {
  // The default m = 8 (24 wrenches, C(24, 6) = 134,596 hyperplanes) on Table 1 object 1.
  const ContactSet c = test::table1_object1();
  const EpsilonResult r = run(c, 0.6, 8, 5.0);
  ASSERT_EQ(r.status, EpsilonStatus::ok);
  EXPECT_TRUE(r.origin_inside);
  EXPECT_NEAR(r.epsilon, brute_force_epsilon(primitive_wrenches(c, 0.6, 8, 5.0)), 1e-10);
}

TEST(Epsilon, IsZeroWhenTheOriginIsOutside) {
  // Every normal has a +y component larger than the cone's reach: every force pushes along +y,
  // so the origin is outside a full-dimensional hull. (With three equal normals the wrenches
  // lie in the hyperplane f·n = 1 and the hull is flat: status degenerate.)
  ContactSet c = test::table1_object1();
  c[0].n_O = Vec3(0.3, 1, 0);
  c[1].n_O = Vec3(-0.2, 1, 0.1);
  c[2].n_O = Vec3(0, 1, -0.3);
  const EpsilonResult r = run(c, 0.6, 8, 10.0);
  EXPECT_EQ(brute_force_epsilon(primitive_wrenches(c, 0.6, 4, 10.0)), 0.0);
  EXPECT_EQ(r.status, EpsilonStatus::ok);
  EXPECT_FALSE(r.origin_inside);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_GT(r.facets, 0);
}

TEST(Epsilon, DegenerateInputIsZeroWithAStatusAndPrintsNothing) {
  ContactSet line;
  line[0] = {Vec3(-5, 0, 0), Vec3(1, 0, 0)};
  line[1] = {Vec3(5, 0, 0), Vec3(-1, 0, 0)};
  line[2] = {Vec3(1, 0, 0), Vec3(0, 1, 0)};
  ContactSet point = test::table1_object2();
  for (auto& k : point) k.p_O = Vec3::Zero();
  for (const ContactSet& c : {line, point}) {
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    const EpsilonResult r = run(c, 0.6, 8, 10.0);
    const std::string out = ::testing::internal::GetCapturedStdout();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(out, "");
    EXPECT_EQ(err, "");
    EXPECT_NE(r.status, EpsilonStatus::ok);
    EXPECT_EQ(r.epsilon, 0.0);
    EXPECT_FALSE(r.origin_inside);
    EXPECT_FALSE(r.message.empty());  // Qhull's own explanation, kept for diagnostics
  }
  // Friction so small that each cone collapses onto its normal: no crash, ε = 0.
  const EpsilonResult tiny = run(test::table1_object2(), 1e-300, 8, 10.0);
  EXPECT_EQ(tiny.epsilon, 0.0);
}

TEST(Epsilon, RejectsBadOptions) {
  EpsilonResult r;
  EpsilonOptions eo;
  eo.cone_edges = 2;
  EXPECT_THROW((void)ferrari_canny(test::table1_object1(), 0.6, eo, r), InputError);
  eo = EpsilonOptions{};
  eo.torque_scale = 0.0;
  EXPECT_THROW((void)ferrari_canny(test::table1_object1(), 0.6, eo, r), InputError);
  eo = EpsilonOptions{};
  EXPECT_THROW((void)ferrari_canny(test::table1_object1(), -0.1, eo, r), InputError);
}

TEST(Epsilon, GrowsWithFrictionAndTorqueScaleMatters) {
  const ContactSet c = test::table1_object1();
  const double e1 = run(c, 0.3, 8, 10.0).epsilon;
  const double e2 = run(c, 0.6, 8, 10.0).epsilon;
  EXPECT_GT(e2, e1);
  EXPECT_NE(run(c, 0.6, 8, 2.0).epsilon, e2);
}

}  // namespace
}  // namespace fingerforge::grasp
