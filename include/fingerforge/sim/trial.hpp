#pragma once
// One trial after the paper's robot validation (Hota et al. 2024 §6.6; issue 8 item 3,
// docs/validation.md "Trials"): the hand approaches the part on the table at the grasp's
// height, closes, and runs `cycles` pick-and-place cycles (close, lift, carry, place,
// release); then it grasps once more, lifts, and an extra load along −z is applied at a
// given point of the part for a while. The trial succeeds when the part's pose relative
// to the hand never drifts more than the limits while it is held.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "fingerforge/core/grasp_pose.hpp"
#include "fingerforge/core/types.hpp"
#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/sim/model.hpp"

namespace fingerforge::sim {

struct TrialSettings {
  int cycles = 5;                   // pick-and-place cycles
  double lift = 100.0;              // mm
  double carry = 200.0;             // mm, along world x, alternating +x and −x
  double max_acceleration = 0.5;    // m/s², every hand motion (bang-bang profile)
  double approach_height = 30.0;    // mm, the hand starts this far above the grasp height
  double clearance = 5.0;           // mm, open fingers stand this far off the part's band
  double settle_time = 0.3;         // s after the fingers reach the part, before lifting
  double release_time = 0.3;        // s
  double load = 5.0;                // N along −z (0: no load phase)
  double load_time = 2.0;           // s, held
  double load_ramp = 0.1;           // s, the load rises linearly to its value
  double slip_limit = 2.0;          // mm: largest drift of the part's COM in the hand frame
  double rotation_limit = 2.0;      // degrees: largest rotation of the part in the hand frame
  double lost_factor = 10.0;        // a trial stops once a drift exceeds this × its limit
  // Whether the part came to rest under the load (TrialResult::at_rest): over the load's last
  // rest_window seconds it moved in the hand by at most rest_slip and turned by at most
  // rest_rotation. The hold LP's F_req is the least force at which the part *can* be in static
  // equilibrium; a part that turns 3° as the load comes on and is then held is at rest, though
  // past the 2° of rotation_limit (docs/validation.md "Least holding force").
  double rest_window = 0.5;         // s, at most load_time
  double rest_slip = 0.1;           // mm
  double rest_rotation = 0.1;       // degrees
  double settle_factor = 5.0;       // and the load's drift within this × slip_limit and rotation_limit
  void validate(const std::string& field) const;
};

struct Drift {
  double slip_mm = 0.0;       // largest COM displacement in the hand frame
  double rotation_deg = 0.0;  // largest rotation angle in the hand frame
};

// A finger–part contact as MuJoCo made it, in the part's frame O (mm).
struct TrialContact {
  Vec3 p_O = Vec3::Zero();
  Vec3 n_O = Vec3::UnitX();  // unit, into the part
  int finger = 1;            // 1 or 2
  bool plate = false;        // on a finger's base plate, not a tip
  double mu = 0.0;           // the contact's sliding friction
  double torsion = 0.0;      // mm: its torsional friction (condim 4), 0 for a point contact
  double depth_mm = 0.0;     // how far the geoms overlap
  int tip = -1;              // which of its finger's tips (FingerShape::finger_tips order); −1: the plate
  double normal_n = 0.0;     // N: the normal force MuJoCo's solver put on it (mj_contactForce)
};

// Contacts taken at one moment of a trial, with the hand's x_g and world up in frame O then.
struct ContactSet {
  std::vector<TrialContact> contacts;
  std::string at;  // the phase ("" when not taken)
  Vec3 x_g_O = Vec3::UnitX(), up_O = Vec3::UnitZ();
  std::array<int, 2> finger_tips{};  // how many tips each finger has (0: not taken)
};

// Which of each finger's tips bear on the part in `contacts` (at least one contact on that tip),
// finger 1's then finger 2's, each in its finger's tip order. The planned grasp (SPEC §2: CP1,
// CP2, CP3) is the one the trial made only when every tip bears: where the close squeezes the
// part onto fewer tips, the hold LP's F_req (which takes every tip) is not the grasp's
// (docs/validation.md "The study").
[[nodiscard]] std::array<std::vector<bool>, 2> tips_bearing(std::span<const TrialContact> contacts,
                                                            const std::array<int, 2>& finger_tips);
[[nodiscard]] bool every_tip_bears(std::span<const TrialContact> contacts, const std::array<int, 2>& finger_tips);
// The normal force each tip carries (N, the sum over its contacts), in tips_bearing's layout.
[[nodiscard]] std::array<std::vector<double>, 2> tip_normal_forces(std::span<const TrialContact> contacts,
                                                                   const std::array<int, 2>& finger_tips);

struct TrialResult {
  bool success = false;
  std::string failed_phase;      // "" on success, else e.g. "cycle 2 carry", "load"
  bool lost = false;             // stopped early: the part was lost (drift > lost_factor × limit)
  bool unstable = false;         // MuJoCo reported a bad acceleration (the state was reset)
  Drift max;                     // over every held phase
  std::vector<Drift> cycles;     // per pick-and-place cycle (lift, carry, place)
  Drift load;                    // the load sequence (lift, load)
  // The part's motion in the hand over the load's last rest_window (from the pose then to the
  // pose at the end), and whether it came to rest: the load ran to its end, the part not lost
  // and the trial stable, and that motion within rest_slip and rest_rotation. Without a load
  // phase (load 0) at_rest is success. A part that turned past settle_factor × the limits
  // before it stopped is not at rest: it has settled into another grasp.
  Drift rest_motion;
  bool at_rest = false;
  // The finger–part contacts at the load's end, the ones the part rested (or moved) on; "at"
  // is "load end", empty when the load did not run to its end.
  ContactSet rest_contacts;
  int tip_contacts = 0;          // finger–part contacts when the first grip settled
  std::array<double, 2> apex_s{};  // then: each finger's apex along x_g in the part's frame O (mm),
                                   // to compare with the planned s_1 and max(s_2, s_3)
  double grip_shift_mm = 0.0;    // how far the first close moved the part on the table (its COM,
  double grip_turn_deg = 0.0;    // horizontally) and turned it: the tips squeeze it into balance
  bool plate_contact = false;    // a finger's base plate touched the part while holding
  double penetration_mm = 0.0;   // deepest finger–part contact while holding (MuJoCo's soft
                                 // contacts let a tip sink in; it grows with the grip force)
  double simulated_s = 0.0;      // simulated time
  long steps = 0;
  // The finger–part contacts the load met: when the load phase began (the part lifted, the
  // load not yet on); in a trial stopped before it, when its last grip settled; with the
  // hand's x_g (finger 1 pushes along it) and world up, both in frame O at that moment.
  // The hold LP on these contacts is the analytic verdict on the grasp the trial made
  // (hold_request_of below).
  // held.at: the phase they were taken at ("" when no grip settled).
  ContactSet held;
  long pair_decisions = 0;       // how often the pair pruning chose the finger–piece pairs
  double pairs_enabled = 0.0;    // and how many it enabled, on average (of fingers' geoms × pieces)
};

// The jaw of a pose (a top grasp, SPEC §2, on the model's part with its finger shape): the tip
// lines' contacts in the section at z_c (SPEC §3), s along x_g; finger 1's tip, then finger 2's.
// With two tips on finger 1 (a 2 + 2 finger) s1 is its foremost, the smaller of their s.
struct Jaw {
  bool contacts = false;         // all the lines hit the part
  double s1 = 0.0, s2 = 0.0, s3 = 0.0;
  double centre = 0.0;           // (s1 + max(s2, s3)) / 2, or the band's middle without contacts
  double open1 = 0.0, open2 = 0.0;  // the open fingers' apex positions along x_g
};
[[nodiscard]] Jaw jaw_of(const SimModel& model, const GraspPose& pose, double clearance);

// Runs one trial. `load_point_O` is where the load acts (frame O, mm). Deterministic: the
// same model, pose and settings give the same result bit for bit.
[[nodiscard]] TrialResult run_trial(const SimModel& model, const GraspPose& pose, const Vec3& load_point_O,
                                    const TrialSettings& settings);

// SPEC §11.3's hold LP on the contacts a trial made (TrialResult::held, plates
// included, each with its torsion): the part's weight (mass_g g, m·g along −up) and `load_n` N along −up
// at `load_point_O`, x_g the hand's. Its F_req against the trial's grip force says whether the
// contacts the simulator made can hold (docs/validation.md "Trials against the hold LP").
// InputError when the trial has no contact on a finger.
[[nodiscard]] grasp::HoldRequest hold_request_of(const TrialResult& trial, double mass_g, double gravity,
                                                 double load_n, const Vec3& load_point_O, int cone_edges = 64);
// The same on any set of a trial's contacts (TrialResult::rest_contacts).
[[nodiscard]] grasp::HoldRequest hold_request_of(const ContactSet& contacts, double mass_g, double gravity,
                                                 double load_n, const Vec3& load_point_O, int cone_edges = 64);

// The point of the part horizontally farthest from the triangle of the grasp's contacts
// (among the mesh's vertices, so inside the part; ties to the lower vertex index), and
// that distance (mm). `triangle_O` are the three contacts. The grasp module's load point
// (SPEC §11.3, grasp/hold.hpp), so that the hold check and the validation load the same point.
using LoadPoint = grasp::LoadPoint;
[[nodiscard]] LoadPoint farthest_point(const TriangleMesh& mesh_O, const std::array<Vec3, 3>& triangle_O);
// The same for a grasp's three or four contacts (four: farthest from the hull of their
// horizontal projections, grasp::farthest_point_of_four).
[[nodiscard]] LoadPoint farthest_point(const TriangleMesh& mesh_O, std::span<const Contact> contacts_O);

}  // namespace fingerforge::sim
