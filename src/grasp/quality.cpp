#include "fingerforge/grasp/quality.hpp"

#include <cmath>
#include <sstream>

#include "fingerforge/core/error.hpp"

namespace fingerforge::grasp {

void QualityModelSettings::validate() const {
  if (!(std::isfinite(mu) && mu > 0.0)) {
    std::ostringstream m;
    m << "mu: expected a friction coefficient > 0, found " << mu;
    throw InputError(m.str());
  }
  if (bbox && !(bbox->allFinite() && (*bbox)(0) > 0.0 && (*bbox)(1) > 0.0)) {
    std::ostringstream m;
    m << "bbox: expected two positive box extents [L_x, L_y] in mm, found [" << (*bbox)(0) << ", " << (*bbox)(1)
      << "]";
    throw InputError(m.str());
  }
  if (d_f_max && !(std::isfinite(*d_f_max) && *d_f_max > 0.0)) {
    std::ostringstream m;
    m << "d_f_max: expected a positive contact spacing in mm, found " << *d_f_max;
    throw InputError(m.str());
  }
  EpsilonOptions eo;
  eo.cone_edges = cone_edges;
  eo.torque_scale = torque_scale.value_or(1.0);
  eo.validate();
}

QualityModel::QualityModel(const QualityModelSettings& settings) : settings_(settings) {
  settings_.validate();
  if (settings_.bbox && settings_.d_f_max) {
    standard_ = grasp::standard_grasp((*settings_.bbox)(0), (*settings_.bbox)(1), *settings_.d_f_max);
  }
  if (settings_.torque_scale || settings_.bbox) {
    EpsilonOptions eo;
    eo.cone_edges = settings_.cone_edges;
    // ρ defaults to the standard-grasp radius R = (L_x + L_y)/4 (SPEC §8), which needs only the box.
    eo.torque_scale =
        settings_.torque_scale ? *settings_.torque_scale : ((*settings_.bbox)(0) + (*settings_.bbox)(1)) / 4.0;
    epsilon_ = eo;
  }
}

QualityWorkspace::QualityWorkspace(LpBackend backend) : lp_(make_lp_solver(backend)) {}

namespace {

template <int N>
LpStatus evaluate_of(const QualityModel& model, QualityWorkspace& workspace, const QualityRequestOf<N>& request,
                     QualityResultOf<N>& result) {
  validate_contacts(request.contacts);
  const GraspMatrixOf<N> G = grasp_matrix(request.contacts);
  result.svd = decompose(G);
  const LpStatus status = workspace.lp().solve(ForceClosureLpOf<N>{G, result.svd, model.mu()}, result.lp);
  result.q_fc = q_fc(result.lp, model.mu());
  result.q_com = q_com(result.svd);
  result.v = result.svd.volume();
  if (const auto& sg = model.standard_grasp()) {
    result.v_std = sg->v_std;
    result.q_v = q_v(result.v, sg->v_std);
  } else {
    result.v_std.reset();
    result.q_v.reset();
  }
  result.epsilon.reset();
  if (request.with_epsilon && model.epsilon_options()) {
    EpsilonResult eps;
    (void)ferrari_canny(request.contacts, model.mu(), *model.epsilon_options(), eps);  // status kept in eps
    result.epsilon = std::move(eps);
  }
  return status;
}

}  // namespace

LpStatus evaluate(const QualityModel& model, QualityWorkspace& workspace, const QualityRequest& request,
                  QualityResult& result) {
  return evaluate_of<3>(model, workspace, request, result);
}

LpStatus evaluate(const QualityModel& model, QualityWorkspace& workspace, const QualityRequest4& request,
                  QualityResult4& result) {
  return evaluate_of<4>(model, workspace, request, result);
}

}  // namespace fingerforge::grasp
