#include "fingerforge/grasp/grasp_matrix.hpp"

#include <cmath>
#include <string>

#include <Eigen/SVD>

#include "fingerforge/core/error.hpp"

namespace fingerforge::grasp {

namespace {

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return s;
}

}  // namespace

Mat3 contact_frame(const Vec3& n_O) {
  const double len = n_O.norm();
  FF_ASSERT(std::isfinite(len) && len > 0.0, "contact normal must be finite and non-zero");
  const Vec3 n = n_O / len;
  Vec3 t = Vec3::UnitZ().cross(n);
  if (t.norm() < kTangentFallback) t = Vec3::UnitX().cross(n);
  t.normalize();
  Mat3 R;
  R.col(0) = n;
  R.col(1) = t;
  R.col(2) = n.cross(t);
  return R;
}

namespace {

template <int N>
GraspMatrixOf<N> grasp_matrix_of(const ContactSetOf<N>& contacts) {
  GraspMatrixOf<N> G;
  for (int i = 0; i < N; ++i) {
    const Mat3 R = contact_frame(contacts[i].n_O);
    G.template block<3, 3>(0, 3 * i) = R;
    G.template block<3, 3>(3, 3 * i) = skew(contacts[i].p_O) * R;
  }
  return G;
}

template <int N>
void validate_contacts_of(const ContactSetOf<N>& contacts) {
  auto where = [](int i) { return "contacts[" + std::to_string(i) + "]"; };  // built only on error
  for (int i = 0; i < N; ++i) {
    if (!contacts[i].p_O.allFinite()) throw InputError(where(i) + ".p: expected finite coordinates");
    const double len = contacts[i].n_O.norm();
    if (!std::isfinite(len)) throw InputError(where(i) + ".n: expected finite coordinates");
    if (!(len > 0.0)) throw InputError(where(i) + ".n: zero-length normal (expected a non-zero vector)");
  }
}

template <int N>
GraspSvdOf<N> decompose_of(const GraspMatrixOf<N>& G) {
  // Fixed-size: no heap allocation. Full V gives the null-space basis; thin U would do for G⁺,
  // but U is 6×6 either way.
  Eigen::JacobiSVD<GraspMatrixOf<N>> svd(G, Eigen::ComputeFullU | Eigen::ComputeFullV);
  GraspSvdOf<N> out;
  out.sigma = svd.singularValues();
  out.V = svd.matrixV();
  const double cutoff = kRankTolerance * out.sigma(0);
  out.rank = 0;
  for (int i = 0; i < 6; ++i) {
    if (out.sigma(i) > cutoff) ++out.rank;
  }
  const auto& U = svd.matrixU();
  out.pinv.setZero();
  for (int i = 0; i < out.rank; ++i) {
    out.pinv.noalias() += (out.V.col(i) / out.sigma(i)) * U.col(i).transpose();
  }
  return out;
}

}  // namespace

GraspMatrix grasp_matrix(const ContactSet& contacts) { return grasp_matrix_of<3>(contacts); }
GraspMatrix4 grasp_matrix(const ContactSet4& contacts) { return grasp_matrix_of<4>(contacts); }
void validate_contacts(const ContactSet& contacts) { validate_contacts_of<3>(contacts); }
void validate_contacts(const ContactSet4& contacts) { validate_contacts_of<4>(contacts); }
GraspSvd decompose(const GraspMatrix& G) { return decompose_of<3>(G); }
GraspSvd4 decompose(const GraspMatrix4& G) { return decompose_of<4>(G); }

}  // namespace fingerforge::grasp
