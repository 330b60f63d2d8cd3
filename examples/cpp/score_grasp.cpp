// The measures of one three-contact grasp through fingerforge::grasp (docs/quality.md): the
// paper's Table 1 object 2, three contacts 120° apart on a circle of radius 10 mm, normals to
// the centre, µ = 0.6. Prints rank, force closure, Q_fc, Q_com, Q_v and ε, one per line.
#include <cmath>
#include <cstdio>
#include <string>

#include "fingerforge/grasp/quality.hpp"

int main() {
  using namespace fingerforge;
  grasp::QualityModelSettings settings;
  settings.mu = 0.6;
  settings.bbox = Vec2(20.0, 20.0);  // the part's horizontal box (mm): Q_v's standard grasp and ε's ρ
  settings.d_f_max = 33.0;           // the gripper's largest contact spacing (mm)
  const grasp::QualityModel model(settings);
  grasp::QualityWorkspace workspace;

  grasp::QualityRequest request;
  const double s3 = std::sqrt(3.0);
  const Vec3 points[3] = {{5.0 * s3, 5.0, 0.0}, {-5.0 * s3, 5.0, 0.0}, {0.0, -10.0, 0.0}};
  for (int i = 0; i < 3; ++i) request.contacts[i] = Contact{points[i], -points[i].normalized()};
  request.with_epsilon = true;

  grasp::QualityResult result;
  const grasp::LpStatus status = grasp::evaluate(model, workspace, request, result);
  std::printf("lp %s\n", std::string(grasp::to_string(status)).c_str());
  std::printf("rank %d\n", result.rank());
  std::printf("force_closure %d\n", result.force_closure() ? 1 : 0);
  std::printf("q_fc %.12g\n", result.q_fc);
  std::printf("q_com %.12g\n", result.q_com);
  std::printf("q_v %.12g\n", result.q_v.value_or(-1.0));
  std::printf("epsilon %.12g\n", result.epsilon ? result.epsilon->epsilon : -1.0);
  return 0;
}
