#pragma once
// The grasp quality measures of SPEC §6 (paper §4) and the moment of the weight of SPEC §8.
// Q_r needs new contacts per perturbed pose, so it lives with the design search, not here.
#include "fingerforge/core/types.hpp"
#include "fingerforge/grasp/grasp_matrix.hpp"
#include "fingerforge/grasp/lp.hpp"

namespace fingerforge::grasp {

// Q_fc = clamp(d*·√2/µ, 0, 1) (SPEC §6); 0 unless the LP was solved to optimality.
[[nodiscard]] double q_fc(const LpResult& lp, double mu);
[[nodiscard]] double q_fc(const LpResult4& lp, double mu);

// λ = −G⁺w with w = (0, 0, −1, 0, 0, 0), the 1 N weight at the COM (SPEC §6; G⁺, not the Gᵀ of
// the paper's eq. 12). Q_com = clamp(1/(n_c·‖λ‖∞), 0, 1), n_c = 3 or 4.
[[nodiscard]] ContactForces com_forces(const GraspSvd& svd);
[[nodiscard]] ContactForces4 com_forces(const GraspSvd4& svd);
[[nodiscard]] double q_com(const GraspSvd& svd);
[[nodiscard]] double q_com(const GraspSvd4& svd);

// The standard grasp of SPEC §6 (paper Fig. 8): circle of radius R = (L_x + L_y)/4 in z = 0,
// CP1 at (−R, 0, 0), CP2/CP3 at (√(R² − (d/2)²), ±d/2, 0), d = min(d_f,max, 1.9·R), normals
// towards the centre.
struct StandardGrasp {
  double radius = 0.0;   // R (mm)
  double spacing = 0.0;  // d (mm)
  ContactSet contacts{};
  double v_std = 0.0;    // Π σ_i(G) of this grasp
};
// Throws InputError naming `bbox` or `d_f_max` unless L_x, L_y, d_f,max are finite and > 0.
[[nodiscard]] StandardGrasp standard_grasp(double L_x, double L_y, double d_f_max);

// Q_v = min(1, v / v_std), v = Π σ_i (SPEC §6).
[[nodiscard]] double q_v(double v, double v_std);

// Q_net (paper eq. 20) is core/rules.hpp `q_net`, with the job's QualityWeights (core/settings.hpp).

// M_G = m·g·|y_o| in N·mm, m in kg (mass_g / 1000), g in m/s², y_o in mm (SPEC §8).
inline constexpr double kStandardGravity = 9.81;
[[nodiscard]] double weight_moment(double mass_g, double y_o_mm, double g = kStandardGravity);

}  // namespace fingerforge::grasp
