#pragma once
// Contact frames, the grasp matrix and its one SVD (SPEC §5, paper §3.2.1).
// Frame O (object frame, origin at the COM); positions in mm, forces in N, torques in N·mm.
#include <array>

#include <Eigen/Core>

#include "fingerforge/core/types.hpp"

namespace fingerforge::grasp {

inline constexpr int kNumContacts = 3;  // n_c of SPEC §6: one tip on finger 1, two on finger 2
using ContactSet = std::array<Contact, kNumContacts>;
// λ = (λ_n,1, λ_t,1, λ_o,1, λ_n,2, …, λ_o,3): each contact force in its own frame (SPEC §5).
using ContactForces = Eigen::Matrix<double, 9, 1>;

// rank(G) counts σ_i > kRankTolerance·σ_1 (SPEC §4, numerical slack).
inline constexpr double kRankTolerance = 1e-9;
// The tangent falls back from e_z × n to e_x × n when |e_z × n| < this (SPEC §5).
inline constexpr double kTangentFallback = 1e-6;

// Contact frame R = [n, t, o] (columns) for a normal n of any non-zero length (SPEC §5):
// n is normalised, t = normalize(e_z × n) (or normalize(e_x × n) when |e_z × n| < 1e-6),
// o = n × t. The tangent convention fixes the friction pyramid, so Q_fc and ε depend on it.
[[nodiscard]] Mat3 contact_frame(const Vec3& n_O);

// G = [[R_1, R_2, R_3], [S(r_1)R_1, S(r_2)R_2, S(r_3)R_3]] (6×9, SPEC §5), r_i = p_O of contact
// i. Normals need not be unit length (they are normalised); they must be finite and non-zero
// (validate_contacts checks user input; here it is an assertion).
[[nodiscard]] GraspMatrix grasp_matrix(const ContactSet& contacts);

// Throws InputError naming `contacts[i].p` or `contacts[i].n` when a position is not finite or
// a normal is not finite or has zero length.
void validate_contacts(const ContactSet& contacts);

// Everything one SVD of G gives (issue 3 item 2): computed once per contact set.
struct GraspSvd {
  int rank = 0;                                       // #σ_i > 1e-9·σ_1
  Wrench sigma = Wrench::Zero();                      // the six singular values, descending
  Eigen::Matrix<double, 9, 6> pinv = Eigen::Matrix<double, 9, 6>::Zero();  // G⁺ (σ ≤ tol dropped)
  Eigen::Matrix<double, 9, 9> V = Eigen::Matrix<double, 9, 9>::Zero();     // right singular vectors

  [[nodiscard]] int nullity() const { return 9 - rank; }
  // Orthonormal basis N of null(G), 9×(9 − rank); 9×3 when rank(G) = 6, so that Gλ = 0 ⇔ λ = N·z.
  [[nodiscard]] auto null_space() const { return V.rightCols(9 - rank); }
  // v = Π σ_i (SPEC §6, Q_v).
  [[nodiscard]] double volume() const { return sigma.prod(); }
};

// One fixed-size JacobiSVD of G (no heap allocation).
[[nodiscard]] GraspSvd decompose(const GraspMatrix& G);

}  // namespace fingerforge::grasp
