#pragma once
// The Ferrari–Canny ε (L1) baseline of SPEC §8 (paper §7.2): each friction cone as m edges
// f_ij = n_i + µ(cos φ_j·t_i + sin φ_j·o_i), φ_j = 2πj/m, in the contact frame of SPEC §5 with
// a unit normal component; primitive wrenches w_ij = [f_ij; (r_i × f_ij)/ρ]; ε = the distance
// from the origin to the nearest facet hyperplane of conv{w_ij} (Qhull, 6-D) when the origin
// is strictly inside it, else 0. ε is in N (per unit normal force), the torque rows in N·mm/ρ.
// It costs ~0.4–2.6 ms: compute it only where it is reported.
#include <string>

#include "fingerforge/grasp/grasp_matrix.hpp"

namespace fingerforge::grasp {

// The most cone edges ε is computed with: the hull of 3m wrenches in 6-D grows quickly with m
// (measured for Table 1 object 1: m = 64 1.4 s, 128 14 s, 160 51 s, 1000 over 2 min), while ε
// has converged to 4 digits by m = 32. The job file's baseline.cone_edges has the same range.
inline constexpr int kMaxConeEdges = 64;

struct EpsilonOptions {
  int cone_edges = 8;         // m, 3 … kMaxConeEdges
  double torque_scale = 1.0;  // ρ (mm) > 0; the quality command defaults it to the standard-grasp R
  // Throws InputError naming `cone_edges` or `torque_scale`.
  void validate() const;
};

// "Strictly inside": every facet hyperplane is farther than this from the origin, relative to
// the largest primitive wrench norm (so the test does not depend on units or ρ).
inline constexpr double kEpsilonInsideTolerance = 1e-12;

enum class [[nodiscard]] EpsilonStatus {
  ok,          // the hull was built; ε > 0 iff origin_inside
  degenerate,  // the wrenches span less than 6-D (e.g. rank(G) < 6): no full hull, ε = 0
  qhull_error  // Qhull failed otherwise (precision, memory): ε = 0, message says why
};
[[nodiscard]] std::string_view to_string(EpsilonStatus status);

struct EpsilonResult {
  EpsilonStatus status = EpsilonStatus::qhull_error;
  double epsilon = 0.0;
  bool origin_inside = false;
  int facets = 0;         // facets of the hull (0 when it was not built)
  std::string message;    // Qhull's own error text when status != ok (never printed)
};

// Normals need not be unit (they are normalised); µ > 0. Qhull prints nothing.
[[nodiscard]] EpsilonStatus ferrari_canny(const ContactSet& contacts, double mu, const EpsilonOptions& options,
                                          EpsilonResult& result);
// Four contacts (issue 17 §1): the hull of 4m wrenches.
[[nodiscard]] EpsilonStatus ferrari_canny(const ContactSet4& contacts, double mu, const EpsilonOptions& options,
                                          EpsilonResult& result);

}  // namespace fingerforge::grasp
