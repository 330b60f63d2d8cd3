#pragma once
// The hold check of SPEC §11.3: the least grip force F_req at which a parallel jaw holds a
// part against an external wrench (its weight plus the test load at the load point), as a
// small LP over the friction cones' edges:
//   variables λ_ij ≥ 0 (contact i, edge j of m) and F ≥ 0; minimise F subject to
//   Σ_i f_i + f_ext = 0,  Σ_i p_i × f_i + τ_ext = 0       (torques about the COM, frame O)
//   Σ_{i on finger 1} x_g·f_i = F,  Σ_{i on finger 2} (−x_g)·f_i = F
// with f_i = Σ_j λ_ij e_ij and e_ij = n_i + µ(cos φ_j t_i + sin φ_j o_i), φ_j = 2πj/m (SPEC §8's
// edges, the contact frame of SPEC §5).
// A contact may carry torsional friction (a soft finger: |τ_n,i| ≤ torsion_i · f_n,i, MuJoCo's
// condim 4 with friction[1] = torsion_i); SPEC §11.3's contacts have none (torsion 0). The
// generators then also span the torsion (documented in docs/quality.md "Hold").
// Two solvers, as for force closure (lp.hpp): the in-house dense simplex (default) and Clp
// (the reference, cross-checked on 10,000 seeded grasps in tests/grasp).
#include <array>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "fingerforge/core/types.hpp"
#include "fingerforge/grasp/lp.hpp"

namespace fingerforge::grasp {

struct HoldContact {
  Contact contact;      // frame O (origin at the COM), inward unit normal; mm
  int finger = 1;       // 1 or 2: which jaw presses it
  double torsion = 0.0; // mm: torsional friction length (|τ_n| ≤ torsion · f_n); 0: point contact
};

// The external wrench on the part (frame O: z up, origin at the COM).
struct ExternalWrench {
  Vec3 force = Vec3::Zero();   // N
  Vec3 torque = Vec3::Zero();  // N·mm about the COM
};
// Weight m·g along −z at the COM plus `load_n` N along −z at `load_point_O` (SPEC §11.3).
// mass in g, gravity in m/s².
[[nodiscard]] ExternalWrench weight_and_load(double mass_g, double gravity, double load_n, const Vec3& load_point_O);

// A fixed share of a finger's squeeze on one contact (the close's split, hold_after_close):
// the row  push_i − share·F = offset,  push_i the force on the part at contact i along its
// finger's push direction (+x_g for finger 1, −x_g for finger 2), N.
struct HoldPushShare {
  std::size_t contact = 0;
  double share = 0.0;
  double offset = 0.0;  // N
};

// The largest cone_edges a HoldRequest may ask for (the LP has one column per edge).
inline constexpr int kMaxHoldConeEdges = 1024;

struct HoldRequest {
  std::vector<HoldContact> contacts;   // at least one on each finger for a finite F_req
  Vec3 x_g = Vec3::UnitX();            // unit; finger 1 pushes along +x_g, finger 2 along −x_g
  double mu = 0.6;                     // > 0
  int cone_edges = 8;                  // m, 3 … kMaxHoldConeEdges
  ExternalWrench external;
  // Empty: SPEC §11.3, the split of a finger's squeeze between its contacts is free (the LP
  // chooses it). Each entry adds one row (above).
  std::vector<HoldPushShare> shares;
};

struct HoldResult {
  LpStatus status = LpStatus::numerical_trouble;
  // N: the least grip force per finger that holds; +∞ when no force does (status infeasible).
  double f_req = std::numeric_limits<double>::infinity();
  std::vector<Vec3> forces;            // an optimal force on the part at each contact (frame O, N)
  std::vector<double> torsion_moments; // N·mm about each contact's normal (0 without torsion)
  int iterations = 0;
  [[nodiscard]] bool holds_at(double grip_force) const { return status == LpStatus::optimal && f_req <= grip_force; }
};

// One solver per thread; not thread-safe. solve() throws InputError for a malformed request
// (non-finite values, zero normals, finger not 1 or 2, µ ≤ 0, m < 3, no contact) and returns the
// status otherwise (infeasible: no finite F holds, f_req = ∞).
class HoldSolver {
 public:
  virtual ~HoldSolver() = default;
  [[nodiscard]] virtual LpStatus solve(const HoldRequest& request, HoldResult& result) = 0;
  [[nodiscard]] virtual LpBackend backend() const = 0;
};
[[nodiscard]] std::unique_ptr<HoldSolver> make_hold_solver(LpBackend backend = LpBackend::in_house);

// The hold LP with the split of each two-contact finger's squeeze fixed by the close (issue 15;
// validate's f_req_close, docs/validation.md "The close's split"). The finger is pushed onto the
// part until its squeeze is F, its two tips as springs of `tip_stiffness` N/mm along the grip
// (the part held still): the tip whose contact is nearer the other finger along x_g touches
// first, and the other, δ mm behind it (the difference of the two contacts' positions along
// x_g), bears (F − k δ)/2 once F > k δ, nothing before. The result is the least F at which the
// LP holds with that split: the LP on the contacts without the far tip where its F is ≤ k δ,
// else the LP with the far tip's push fixed at (F − k δ)/2. A finger with one contact is as in
// SPEC §11.3. tip_stiffness = +∞ (rigid tips) never reaches a far tip behind a gap, and splits
// equally without one; the request's own `shares` must be empty. InputError for a malformed
// request or tip_stiffness ≤ 0. A regime's F ≥ kδ is checked, not imposed: it follows from the
// share row while every generator of the far contact pushes along the grip (its normal within
// 90° − atan µ of the push, 59° at µ = 0.6); a far contact more oblique than that could pull, and
// an optimum below kδ is then dropped rather than searched at F = kδ.
struct CloseHoldResult {
  HoldResult hold;                              // at F_req: every contact's force (0 for a tip off)
  std::array<double, 2> gap_mm{0.0, 0.0};       // δ per finger (0 with one contact)
  std::array<bool, 2> far_tip_bears{true, true}; // at F_req, per finger (true with one contact)
};
[[nodiscard]] LpStatus hold_after_close(HoldSolver& solver, const HoldRequest& request, double tip_stiffness,
                                        CloseHoldResult& result);

// Q_hold = clamp(1 − F_req / grip_force, 0, 1) (SPEC §11.3); 0 for F_req = ∞.
[[nodiscard]] double q_hold(double f_req, double grip_force);

// The load point of SPEC §11.3 and the physics validation: the point horizontally farthest from
// the triangle of the three contacts (its projection on z = const), among `points` (a mesh's
// vertices or a cloud's points); ties to the lower index. distance in mm.
struct LoadPoint {
  Vec3 p_O = Vec3::Zero();
  double distance = 0.0;
  std::size_t index = 0;
};
// The brute-force reference: every point.
[[nodiscard]] LoadPoint farthest_point(std::span<const Vec3> points, const std::array<Vec3, 3>& triangle_O);
// Four contacts (a 2 + 2 finger, issue 17 §1): the same from the convex hull of their
// horizontal projections (a quadrilateral, or a triangle, segment or point when they are not in
// convex position).
// (Named apart: a braced list of three contacts would otherwise match both.)
[[nodiscard]] LoadPoint farthest_point_of_four(std::span<const Vec3> points, const std::array<Vec3, 4>& contacts_O);
// The same answer, bit for bit, from the candidates that can be farthest (the points on or
// within 1e-8·(1 + the points' horizontal extent) of the boundary of their horizontal convex
// hull, duplicates and collinear ones kept, and point 0, the answer when every point is inside
// the triangle): built once per part, queried per grasp; immutable, shared by threads. A
// triangle ~10⁴ times farther out than the points falls back to every point (src/grasp/
// load_point.cpp says why). Throws InputError for a non-finite point. Cross-checked against
// farthest_point on many seeded inputs (tests/grasp/load_point_test.cpp).
class LoadPointIndex {
 public:
  explicit LoadPointIndex(std::span<const Vec3> points);
  [[nodiscard]] LoadPoint farthest(const std::array<Vec3, 3>& triangle_O) const;
  [[nodiscard]] LoadPoint farthest_of_four(const std::array<Vec3, 4>& contacts_O) const;
  [[nodiscard]] std::size_t candidates() const { return candidates_.size(); }
 private:
  template <std::size_t N, class Shape>
  LoadPoint farthest_of(const std::array<Vec3, N>& contacts_O, const Shape& shape) const;
  std::vector<Vec3> points_;             // the candidates' positions,
  std::vector<std::size_t> candidates_;  // and their indices in the input, increasing
  std::vector<Vec3> all_;                // every point, for the fallback
  double extent_ = 0.0;                  // the largest |x|, |y| of the points (mm)
};

}  // namespace fingerforge::grasp
