#pragma once
// The hold LP of SPEC §11.3 in standard form, shared by the two HoldSolvers (private to the grasp
// module; docs/quality.md "Hold"). Both solvers take the same rows, so the cross-check tests
// the solvers; the rows themselves are tested by hand-derived cases (tests/grasp/hold_test.cpp).
//
//   columns: λ_k ≥ 0 for every generator k of every contact, then F ≥ 0 (the last column);
//   rows (8): Σ_k λ_k g_k = −f_ext                                 (force, N)
//             Σ_k λ_k (p_i(k) × g_k + τ_k n_i(k)) / L = −τ_ext / L   (torque about the COM, N)
//             Σ_{k on finger 1} λ_k x_g·g_k − F = 0,
//             Σ_{k on finger 2} λ_k (−x_g)·g_k − F = 0               (the jaw, N)
//   objective: minimise F.
// g_k is a generator's force per unit normal force (frame O) and τ_k its moment about the
// contact normal (N·mm per N). L (mm) = the largest |p_i|, or 1 when every contact is at the
// COM: the torque rows divided by it are forces, of the size of the other rows, so that the
// simplex's absolute tolerances mean the same on every row.
#include <span>
#include <vector>

#include "fingerforge/grasp/hold.hpp"

namespace fingerforge::grasp::detail {

inline constexpr int kHoldRows = 8;

// The soft-finger generators' latitudes ψ (rad) on the elliptic cone
// (f_t² + f_o²)/µ² + τ_n²/torsion² ≤ f_n²: rings at ψ = ±π/4 (m generators each) and the poles
// ψ = ±π/2 (one each), besides SPEC §8's ring ψ = 0. Every generator lies on the cone's boundary.
inline constexpr int kTorsionRings = 2;  // ψ = ±π/4
inline constexpr int kTorsionPoles = 2;  // ψ = ±π/2

// Generators of one contact: m for a point contact, 3m + 2 with torsion.
[[nodiscard]] inline int generators_per_contact(int m, double torsion) {
  return torsion > 0.0 ? (1 + kTorsionRings) * m + kTorsionPoles : m;
}

// Throws InputError naming the field ("hold: contacts[1].finger: expected 1 or 2, found 3").
void validate_hold_request(const HoldRequest& request);

// True when both fingers have a contact; otherwise F_req = ∞ without an LP (a jaw that
// touches with one finger only cannot squeeze).
[[nodiscard]] bool both_fingers_touch(const HoldRequest& request);

struct HoldLp {
  int rows = kHoldRows;
  int cols = 0;
  double torque_scale = 1.0;       // L (mm)
  std::vector<double> A;           // rows × cols, row-major
  std::vector<double> b;           // rows
  std::vector<double> c;           // cols: e_F
  std::vector<int> contact;        // per column but F: its contact
  std::vector<Vec3> force;         // per column but F: g_k (frame O)
  std::vector<double> moment;      // per column but F: τ_k (N·mm per N of normal force)
  std::vector<double> cos_, sin_;  // cos φ_j, sin φ_j for the last m built

  // Fills the LP from a validated request; reuses the vectors' storage.
  void build(const HoldRequest& request);
  // result.forces / torsion_moments / f_req from an optimal x (cols entries).
  void extract(std::span<const double> x, std::size_t contacts, HoldResult& result) const;
};

// Resets result for a request of `contacts` contacts (status numerical_trouble, f_req = ∞,
// forces and moments zero) without freeing its vectors' storage.
void reset_hold_result(std::size_t contacts, HoldResult& result);

// What both solvers do first: validate the request, reset the result, and build the LP into
// `lp`. False, with result.status infeasible, when a finger has no contact (no LP is needed).
[[nodiscard]] bool begin_hold_solve(const HoldRequest& request, HoldLp& lp, HoldResult& result);

[[nodiscard]] std::unique_ptr<HoldSolver> make_clp_hold_solver();

}  // namespace fingerforge::grasp::detail
