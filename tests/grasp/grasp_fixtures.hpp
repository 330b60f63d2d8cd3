#pragma once
// Contact sets shared by the grasp tests: the paper's Table 1 (SPEC §9), rotations, and seeded
// random sets.
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "fingerforge/grasp/quality.hpp"

namespace fingerforge::grasp::test {

// Table 1, object 1, with SPEC §9's correction of the first point (the paper prints (3,5,0)).
inline ContactSet table1_object1() {
  ContactSet c;
  c[0] = {Vec3(-3, 5, 0), Vec3(0, -1, 0)};
  c[1] = {Vec3(3, 5, 0), Vec3(0, -1, 0)};
  c[2] = {Vec3(0, -5, 0), Vec3(0, 1, 0)};
  return c;
}

// Table 1, object 2: three contacts 120° apart on a circle of radius 10, normals to the centre.
inline ContactSet table1_object2() {
  const double s3 = std::sqrt(3.0);
  ContactSet c;
  c[0] = {Vec3(5 * s3, 5, 0), Vec3(-s3 / 2, -0.5, 0)};
  c[1] = {Vec3(-5 * s3, 5, 0), Vec3(s3 / 2, -0.5, 0)};
  c[2] = {Vec3(0, -10, 0), Vec3(0, 1, 0)};
  return c;
}

inline ContactSet rotated(const ContactSet& in, const Mat3& R) {
  ContactSet out = in;
  for (auto& c : out) {
    c.p_O = R * c.p_O;
    c.n_O = R * c.n_O;
  }
  return out;
}

inline Mat3 rotation(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

// Contacts on a part of about `size` mm, normals pointing roughly at the z axis plus Gaussian
// noise of the given weight (0: straight in; 1: mostly random); three, or N (four: a 2 + 2 finger).
template <int N = kNumContacts>
inline ContactSetOf<N> random_inward(std::mt19937_64& rng, double size, double noise, double z_extent) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  ContactSetOf<N> c;
  for (auto& k : c) {
    k.p_O = Vec3(size * uni(rng), size * uni(rng), z_extent * uni(rng));
    Vec3 radial(k.p_O.x(), k.p_O.y(), 0.0);
    if (radial.norm() < 1e-3) radial = Vec3::UnitX();
    const Vec3 n = -radial.normalized() + noise * Vec3(gauss(rng), gauss(rng), gauss(rng));
    k.n_O = n.norm() > 1e-6 ? n : Vec3::UnitX();
  }
  return c;
}

// Every measure of one contact set, from the public API.
struct Measures {
  GraspSvd svd;
  LpResult lp;
  double q_fc = 0.0;
  double q_com = 0.0;
  double v = 0.0;
};

inline Measures measure(const ContactSet& contacts, double mu, LpBackend backend = LpBackend::in_house) {
  Measures m;
  const GraspMatrix G = grasp_matrix(contacts);
  m.svd = decompose(G);
  auto solver = make_lp_solver(backend);
  (void)solver->solve(ForceClosureLp{G, m.svd, mu}, m.lp);
  m.q_fc = q_fc(m.lp, mu);
  m.q_com = q_com(m.svd);
  m.v = m.svd.volume();
  return m;
}

}  // namespace fingerforge::grasp::test
