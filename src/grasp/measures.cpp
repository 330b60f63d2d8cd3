#include "fingerforge/grasp/measures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fingerforge/core/error.hpp"

namespace fingerforge::grasp {

namespace {

template <int N>
double q_fc_of(const LpResultOf<N>& lp, double mu) {
  if (lp.status != LpStatus::optimal || !(mu > 0.0)) return 0.0;
  return std::clamp(lp.d * std::sqrt(2.0) / mu, 0.0, 1.0);
}

template <int N>
double q_com_of(const GraspSvdOf<N>& svd) {
  // w = (0, 0, −1, 0, 0, 0): λ = −G⁺w = G⁺·e_3.
  const double inf_norm = svd.pinv.col(2).cwiseAbs().maxCoeff();
  if (!(inf_norm > 0.0)) return 0.0;  // G⁺ always has rank ≥ 3 here; guard against NaN all the same
  return std::clamp(1.0 / (N * inf_norm), 0.0, 1.0);
}

}  // namespace

double q_fc(const LpResult& lp, double mu) { return q_fc_of<3>(lp, mu); }
double q_fc(const LpResult4& lp, double mu) { return q_fc_of<4>(lp, mu); }
ContactForces com_forces(const GraspSvd& svd) { return svd.pinv.col(2); }
ContactForces4 com_forces(const GraspSvd4& svd) { return svd.pinv.col(2); }
double q_com(const GraspSvd& svd) { return q_com_of<3>(svd); }
double q_com(const GraspSvd4& svd) { return q_com_of<4>(svd); }

StandardGrasp standard_grasp(double L_x, double L_y, double d_f_max) {
  if (!(std::isfinite(L_x) && std::isfinite(L_y) && L_x > 0.0 && L_y > 0.0)) {
    std::ostringstream m;
    m << "bbox: expected two positive box extents [L_x, L_y] in mm, found [" << L_x << ", " << L_y << "]";
    throw InputError(m.str());
  }
  if (!(std::isfinite(d_f_max) && d_f_max > 0.0)) {
    std::ostringstream m;
    m << "d_f_max: expected a positive contact spacing in mm, found " << d_f_max;
    throw InputError(m.str());
  }
  StandardGrasp sg;
  sg.radius = (L_x + L_y) / 4.0;
  sg.spacing = std::min(d_f_max, 1.9 * sg.radius);
  const double R = sg.radius;
  const double h = sg.spacing / 2.0;
  const double x = std::sqrt(R * R - h * h);
  sg.contacts[0].p_O = Vec3(-R, 0.0, 0.0);
  sg.contacts[1].p_O = Vec3(x, h, 0.0);
  sg.contacts[2].p_O = Vec3(x, -h, 0.0);
  for (auto& c : sg.contacts) c.n_O = -c.p_O / R;  // all on the circle: towards the centre
  sg.v_std = decompose(grasp_matrix(sg.contacts)).volume();
  return sg;
}

double q_v(double v, double v_std) {
  if (!(v_std > 0.0) || !std::isfinite(v)) return 0.0;
  return std::min(1.0, v / v_std);
}

double weight_moment(double mass_g, double y_o_mm, double g) { return (mass_g / 1000.0) * g * std::abs(y_o_mm); }

}  // namespace fingerforge::grasp
