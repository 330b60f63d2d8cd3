// Contact frames, G and its SVD (SPEC §5; issue 3 items 1–2).
#include <gtest/gtest.h>

#include <random>

#include "fingerforge/core/error.hpp"
#include "grasp/grasp_fixtures.hpp"

namespace fingerforge::grasp {
namespace {

using test::table1_object1;

void expect_orthonormal_right_handed(const Mat3& R) {
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(ContactFrame, TangentIsEzCrossNormal) {
  // n = −e_y: t = e_z × n / |…| = e_x, o = n × t = e_z.
  const Mat3 R = contact_frame(Vec3(0, -1, 0));
  EXPECT_EQ(R.col(0), Vec3(0, -1, 0));
  EXPECT_LT((R.col(1) - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((R.col(2) - Vec3(0, 0, 1)).norm(), 1e-15);
  expect_orthonormal_right_handed(R);
}

TEST(ContactFrame, NormalIsNormalisedAndFrameIsOrthonormal) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 n(g(rng), g(rng), g(rng));
    const Mat3 R = contact_frame(3.7 * n);
    EXPECT_LT((R.col(0) - n.normalized()).norm(), 1e-15);
    expect_orthonormal_right_handed(R);
    // t is horizontal (e_z × n ⟂ e_z) away from the fallback.
    EXPECT_LT(std::abs(R.col(1).z()), 1e-15);
  }
}

TEST(ContactFrame, FallsBackToExWhenNormalIsVertical) {
  for (const Vec3& n : {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1e-7, 0, 1).normalized(), Vec3(0, 5e-7, -1).normalized()}) {
    const Mat3 R = contact_frame(n);
    const Vec3 expected_t = Vec3::UnitX().cross(n).normalized();
    EXPECT_LT((R.col(1) - expected_t).norm(), 1e-15) << n.transpose();
    expect_orthonormal_right_handed(R);
    EXPECT_TRUE(R.allFinite());
  }
  // Just above the 1e-6 switch, e_z × n is used.
  const Vec3 n = Vec3(2e-6, 0, 1).normalized();
  EXPECT_LT((contact_frame(n).col(1) - Vec3::UnitZ().cross(n).normalized()).norm(), 1e-12);
}

TEST(GraspMatrix, MapsContactForcesToTheNetWrench) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const ContactSet c = test::random_inward(rng, 20.0, 0.5, 5.0);
    const GraspMatrix G = grasp_matrix(c);
    ContactForces lambda;
    for (int i = 0; i < 9; ++i) lambda(i) = g(rng);
    Vec3 f = Vec3::Zero();
    Vec3 tau = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const Vec3 fi = contact_frame(c[i].n_O) * lambda.segment<3>(3 * i);
      f += fi;
      tau += c[i].p_O.cross(fi);
    }
    const Wrench w = G * lambda;
    EXPECT_LT((w.head<3>() - f).norm(), 1e-12);
    EXPECT_LT((w.tail<3>() - tau).norm(), 1e-11);
  }
}

TEST(GraspSvd, GivesRankSingularValuesPseudoInverseAndNullSpace) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const ContactSet c = test::random_inward(rng, 15.0, 0.7, 4.0);
    const GraspMatrix G = grasp_matrix(c);
    const GraspSvd s = decompose(G);
    ASSERT_EQ(s.rank, 6);
    for (int i = 0; i + 1 < 6; ++i) EXPECT_GE(s.sigma(i), s.sigma(i + 1));
    // Moore–Penrose conditions.
    const Eigen::Matrix<double, 9, 6>& P = s.pinv;
    EXPECT_LT((G * P * G - G).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((P * G * P - P).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT(((G * P).transpose() - G * P).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT(((P * G).transpose() - P * G).cwiseAbs().maxCoeff(), 1e-11);
    // Null space: 9×3, orthonormal, G·N = 0.
    const Eigen::Matrix<double, 9, Eigen::Dynamic> N = s.null_space();
    ASSERT_EQ(N.cols(), 3);
    EXPECT_LT((N.transpose() * N - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((G * N).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_NEAR(s.volume(), s.sigma.prod(), 0.0);
  }
}

TEST(GraspSvd, SingularValuesDependOnPositionsOnly) {
  // G = G_world·blockdiag(R_i) with orthogonal R_i, so σ(G) does not depend on the normals.
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const ContactSet a = test::random_inward(rng, 10.0, 0.3, 2.0);
    ContactSet b = test::random_inward(rng, 10.0, 1.0, 2.0);
    for (int i = 0; i < 3; ++i) b[i].p_O = a[i].p_O;
    const GraspSvd sa = decompose(grasp_matrix(a));
    const GraspSvd sb = decompose(grasp_matrix(b));
    EXPECT_LT(((sa.sigma - sb.sigma).array() / sa.sigma.array()).abs().maxCoeff(), 1e-13);
  }
}

TEST(GraspSvd, RankFollowsTheGeometry) {
  // Table 1 as printed (first point (3,5,0), twice): two contacts coincide, rank 5 (SPEC §9).
  ContactSet printed = table1_object1();
  printed[0].p_O = Vec3(3, 5, 0);
  EXPECT_EQ(decompose(grasp_matrix(printed)).rank, 5);
  EXPECT_EQ(decompose(grasp_matrix(table1_object1())).rank, 6);
  // Collinear contacts: rank 5. All three at one point: rank 3.
  ContactSet line = table1_object1();
  line[0].p_O = Vec3(-5, 0, 0);
  line[1].p_O = Vec3(0, 0, 0);
  line[2].p_O = Vec3(5, 0, 0);
  EXPECT_EQ(decompose(grasp_matrix(line)).rank, 5);
  ContactSet point = table1_object1();
  for (auto& c : point) c.p_O = Vec3(1, 2, 3);
  const GraspSvd sp = decompose(grasp_matrix(point));
  EXPECT_EQ(sp.rank, 3);
  EXPECT_EQ(sp.null_space().cols(), 6);
  EXPECT_LT((grasp_matrix(point) * sp.null_space()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(GraspInput, ValidateContactsNamesTheField) {
  ContactSet c = table1_object1();
  c[1].n_O = Vec3::Zero();
  try {
    validate_contacts(c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contacts[1].n"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("zero-length"), std::string::npos) << e.what();
  }
  c = table1_object1();
  c[2].p_O.x() = std::nan("");
  EXPECT_THROW(validate_contacts(c), InputError);
  c = table1_object1();
  c[0].n_O.y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate_contacts(c), InputError);
}

}  // namespace
}  // namespace fingerforge::grasp
