#pragma once
// All grasp measures of one contact set from one SVD of G (issue 3): rank, force closure and
// Q_fc (SPEC §6, the LP), Q_com, v and Q_v, and optionally the Ferrari–Canny ε (SPEC §8).
// Immutable model (settings, standard grasp) shared by threads + one workspace per thread
// (CONVENTIONS habit 3); request in, result out (habit 4).
#include <memory>
#include <optional>

#include "fingerforge/core/types.hpp"
#include "fingerforge/grasp/epsilon.hpp"
#include "fingerforge/grasp/grasp_matrix.hpp"
#include "fingerforge/grasp/lp.hpp"
#include "fingerforge/grasp/measures.hpp"

namespace fingerforge::grasp {

struct QualityModelSettings {
  double mu = 0.6;                      // Coulomb friction, > 0
  std::optional<Vec2> bbox;             // [L_x, L_y] (mm): the part's horizontal box extents in O
  std::optional<double> d_f_max;        // largest contact spacing of the gripper (mm)
  int cone_edges = 8;                   // m, for ε
  std::optional<double> torque_scale;   // ρ (mm) for ε; defaults to the standard-grasp R
  // Throws InputError naming the field: mu, bbox, d_f_max, cone_edges, torque_scale.
  void validate() const;
};

class QualityModel {
 public:
  explicit QualityModel(const QualityModelSettings& settings);  // validates
  [[nodiscard]] const QualityModelSettings& settings() const { return settings_; }
  [[nodiscard]] double mu() const { return settings_.mu; }
  // Present when bbox and d_f_max are: Q_v and v_std are reported.
  [[nodiscard]] const std::optional<StandardGrasp>& standard_grasp() const { return standard_; }
  // Present when torque_scale or bbox is: ε can be computed (ρ = torque_scale, else R).
  [[nodiscard]] const std::optional<EpsilonOptions>& epsilon_options() const { return epsilon_; }

 private:
  QualityModelSettings settings_;
  std::optional<StandardGrasp> standard_;
  std::optional<EpsilonOptions> epsilon_;
};

class QualityWorkspace {
 public:
  explicit QualityWorkspace(LpBackend backend = LpBackend::in_house);
  // Around a given solver (tests force its statuses with one of their own).
  explicit QualityWorkspace(std::unique_ptr<LpSolver> lp) : lp_(std::move(lp)) {}
  [[nodiscard]] LpSolver& lp() { return *lp_; }

 private:
  std::unique_ptr<LpSolver> lp_;
};

// Three contacts (SPEC §2's grasp) or four (a 2 + 2 finger, issue 17 §1): the same measures,
// Q_v against the three-contact standard grasp either way.
template <int N>
struct QualityRequestOf {
  ContactSetOf<N> contacts{};
  bool with_epsilon = false;  // ε costs milliseconds; computed only when asked and possible
};
using QualityRequest = QualityRequestOf<kNumContacts>;
using QualityRequest4 = QualityRequestOf<4>;

template <int N>
struct QualityResultOf {
  GraspSvdOf<N> svd;                   // rank(G), σ_1…σ_6, G⁺, null-space basis
  LpResultOf<N> lp;                    // d*, verdict, status
  double q_fc = 0.0;
  double q_com = 0.0;
  double v = 0.0;                      // Π σ_i
  std::optional<double> q_v;           // with a standard grasp
  std::optional<double> v_std;
  std::optional<EpsilonResult> epsilon;
  [[nodiscard]] int rank() const { return svd.rank; }
  [[nodiscard]] bool force_closure() const { return lp.force_closure; }
};
using QualityResult = QualityResultOf<kNumContacts>;
using QualityResult4 = QualityResultOf<4>;

// Throws InputError for non-finite positions or zero-length normals (validate_contacts);
// returns the LP status (also in result.lp.status).
[[nodiscard]] LpStatus evaluate(const QualityModel& model, QualityWorkspace& workspace, const QualityRequest& request,
                                QualityResult& result);
[[nodiscard]] LpStatus evaluate(const QualityModel& model, QualityWorkspace& workspace, const QualityRequest4& request,
                                QualityResult4& result);

}  // namespace fingerforge::grasp
