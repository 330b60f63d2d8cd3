#pragma once
// Contact frames, the grasp matrix and its one SVD (SPEC §5, paper §3.2.1).
// Frame O (object frame, origin at the COM); positions in mm, forces in N, torques in N·mm.
#include <array>

#include <Eigen/Core>

#include "fingerforge/core/types.hpp"

namespace fingerforge::grasp {

inline constexpr int kNumContacts = 3;  // n_c of SPEC §6: one tip on finger 1, two on finger 2
// Issue 17 §1: a 2 + 2 finger makes four contacts. Every type below comes for n_c = 3 (the
// names without a count, SPEC §§3–6 as written) and n_c = 4 (SPEC §§3–6 read with n_c
// contacts: G is 6 × 3n_c, the LP's Σλ_n ≤ n_c, Q_com = 1/(n_c·‖λ‖∞)).
template <int N>
using ContactSetOf = std::array<Contact, N>;
using ContactSet = ContactSetOf<kNumContacts>;
using ContactSet4 = ContactSetOf<4>;
template <int N>
using GraspMatrixOf = Eigen::Matrix<double, 6, 3 * N>;
using GraspMatrix4 = GraspMatrixOf<4>;
// λ = (λ_n,1, λ_t,1, λ_o,1, λ_n,2, …, λ_o,n): each contact force in its own frame (SPEC §5).
template <int N>
using ContactForcesOf = Eigen::Matrix<double, 3 * N, 1>;
using ContactForces = ContactForcesOf<kNumContacts>;
using ContactForces4 = ContactForcesOf<4>;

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
[[nodiscard]] GraspMatrix4 grasp_matrix(const ContactSet4& contacts);  // 6×12

// Throws InputError naming `contacts[i].p` or `contacts[i].n` when a position is not finite or
// a normal is not finite or has zero length.
void validate_contacts(const ContactSet& contacts);
void validate_contacts(const ContactSet4& contacts);

// Everything one SVD of G gives (issue 3 item 2): computed once per contact set.
template <int N>
struct GraspSvdOf {
  static constexpr int kForces = 3 * N;               // the columns of G
  int rank = 0;                                       // #σ_i > 1e-9·σ_1
  Wrench sigma = Wrench::Zero();                      // the six singular values, descending
  Eigen::Matrix<double, kForces, 6> pinv = Eigen::Matrix<double, kForces, 6>::Zero();  // G⁺ (σ ≤ tol dropped)
  Eigen::Matrix<double, kForces, kForces> V = Eigen::Matrix<double, kForces, kForces>::Zero();  // right singular vectors

  [[nodiscard]] int nullity() const { return kForces - rank; }
  // Orthonormal basis N of null(G), 3n×(3n − rank); 9×3 when n = 3 and rank(G) = 6, so that
  // Gλ = 0 ⇔ λ = N·z.
  [[nodiscard]] auto null_space() const { return V.rightCols(kForces - rank); }
  // v = Π σ_i (SPEC §6, Q_v).
  [[nodiscard]] double volume() const { return sigma.prod(); }
};
using GraspSvd = GraspSvdOf<kNumContacts>;
using GraspSvd4 = GraspSvdOf<4>;

// One fixed-size JacobiSVD of G (no heap allocation).
[[nodiscard]] GraspSvd decompose(const GraspMatrix& G);
[[nodiscard]] GraspSvd4 decompose(const GraspMatrix4& G);

}  // namespace fingerforge::grasp
