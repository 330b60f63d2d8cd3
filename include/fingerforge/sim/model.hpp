#pragma once
// The MuJoCo model of one part in one fingertip design (issue 8 item 1, docs/validation.md):
// built in code as MJCF text and compiled through MuJoCo's virtual file system (nothing is
// written to disk unless asked). World frame W: z up, the table is the plane z = 0; the
// part starts on it with its frame O (SPEC §1) at (0, 0, −z_min) and O's axes.
//
// - part: a free body with the job's mass and the inertia of its mesh (uniform density);
//   collision geometry from decompose_band over the fingers' band, and its convex hull
//   for the table;
// - hand: a free body welded to a mocap target (fingers that are children of a mocap body
//   cannot lift a part by friction in MuJoCo 2.2). Its frame H is the gripper frame of
//   SPEC §2 (x_H = x_g) with the origin on the gripping axis, at the middle of the jaw;
// - fingers 1 and 2: children of the hand on prismatic joints along x_g, each driven by a
//   position servo whose force is limited to the grip force, so a closed finger pushes
//   with exactly that force. Their geometry is the printable finger of docs/fingers.md in
//   its frame F: a half-cylinder tip for each tip of the FingerShape's list (at its lateral
//   offset, its apex tip.depth in front of the base face, centred on the contact plane), the
//   base face h_t behind the foremost apex and the base plate.
//
// MuJoCo types stay out of this header. Units here are fingerforge's (mm, g, N, s); the
// model is in SI.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/contact/section.hpp"
#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/types.hpp"
#include "fingerforge/part/mesh.hpp"
#include "fingerforge/sim/decomposition.hpp"

namespace fingerforge::sim {

// Physics settings (docs/validation.md "Settings"; validate() names the field and value).
struct PhysicsSettings {
  // N per finger (finger 2's two tips share it): the Franka Hand of the paper's §6.6 holds 70 N
  // continuously, SPEC §11.1's gripper.force default. validate_run takes the run's gripper.force.
  double grip_force = 70.0;
  double finger_mass = 50.0;         // g per finger
  // mm/s: the fingers close at this speed whatever the grip force, as a gripper's grasp command
  // takes a speed and a force: each finger joint's damping is grip_force / closing_speed
  // (1400 N·s/m at 70 N). A damping fixed in N·s/m made a 70 N grip close 3.5 times faster and
  // knock the part about on the table before it was held (docs/validation.md "Grip force").
  double closing_speed = 50.0;
  std::optional<double> finger_damping;  // N·s/m on each finger joint; set, it overrides closing_speed
  [[nodiscard]] double damping() const { return finger_damping.value_or(grip_force / (closing_speed * 1e-3)); }
  [[nodiscard]] double approach_speed() const { return grip_force / damping(); }  // m/s, before contact
  double finger_servo_gain = 1e5;    // N/m, the position servo (its force is limited to grip_force)
  double hand_mass = 730.0;          // g (the Franka Hand)
  // s. At 1 ms the light fingers' settling under a 70 N grip turned a box 0.6° in the grip; at
  // 0.5 ms 0.0004° (docs/validation.md "Grip force"). At 0.5 ms and 70 N the demo rosette's chosen
  // grasp gripped with two tips and failed, and the skew plate's turned 1.5° (4° without torsion),
  // where at 0.25 and 0.125 ms both hold with 0.002°: 0.25 ms is the longest step whose halving
  // changes no verdict on the demo's chosen grasps (issue 15 §1).
  double timestep = 2.5e-4;
  // While the part is held and carried (the trial's lift, carry, place and load phases; the
  // grips close and settle, and the part is released, at `timestep`) the step is this many
  // times longer, but at most half the contacts' time constant: what the short step is needed
  // for is the fingers striking and settling on the part (docs/validation.md "Time step"). 1:
  // every phase at `timestep`. 4 (1 ms, half the time constant): the demo's 121 trials at the
  // defaults gave the verdicts of 2 (0.5 ms) one by one, for 0.68 × the time.
  int held_step_factor = 4;
  [[nodiscard]] double held_timestep() const {
    return std::max(timestep, std::min(held_step_factor * timestep, contact_time_constant / 2));
  }
  // s, MuJoCo solref[0] (≥ 2 timesteps). The contacts' softness stands for the tips' anti-slip
  // tape: at 20 N a tip sinks 0.07 mm into a 100 g part, of the order of SPEC's τ = 0.1 mm by
  // which finger 2's two tips may differ, so that both touch (1 ms: 0.02 mm, and one of them
  // stood off). MuJoCo's soft contacts are mass-normalised, so the sink falls with the part's
  // mass (0.15 mm at 30 g, 0.044 mm at 400 g; docs/validation.md "The tips' sink and the part's
  // mass"): scaling this constant per part to even it out was measured and not taken.
  double contact_time_constant = 2e-3;
  double contact_damping_ratio = 1.0;   // MuJoCo solref[1]
  double contact_dmin = 0.95, contact_dmax = 0.99;  // MuJoCo solimp[0..1]
  double contact_width = 0.5;        // mm, MuJoCo solimp[2]
  // MuJoCo's friction is soft: under a static load a contact creeps at a speed that grows with
  // the friction constraints' impedance. impratio (elliptic cones) stiffens them relative to
  // the normal ones: at 1000 a gripped part creeps by ~0.1 mm in 4 s (docs/validation.md).
  double friction_impedance_ratio = 1000.0;  // MuJoCo impratio
  int noslip_iterations = 10;        // MuJoCo's no-slip pass
  int solver_iterations = 100;       // MuJoCo's main solver (iterations; its default)
  double table_friction = 0.5;       // µ of the table (MuJoCo takes the larger of a pair)
  std::optional<double> friction;    // µ at the tips; default: the part's µ from the job
  // mm: torsional friction at the tips, the largest moment about the contact normal per newton
  // of normal force (MuJoCo condim 4 with elliptic cones, friction = [µ, torsion, 0]). Default:
  // from the tip's contact patch, µ·L/4 for a line of length L = the tip's height on the part's
  // wall under uniform pressure (tip_torsion_mm; docs/validation.md "Torsional friction").
  // 0: point contacts (condim 3), the model before issue 15, bit for bit.
  std::optional<double> tip_torsion;
  double gravity = 9.81;             // m/s²
  // Each trial collides a finger geom with a band piece only while their boxes are within 1 mm
  // (docs/validation.md "Pair pruning"): the same trial bit for bit, at a fraction of the
  // collision cost. false: every pair at every step, as MuJoCo alone does (for the tests).
  bool pair_pruning = true;
  void validate(const std::string& field) const;
};

// What the simulator needs of a part (frame O, mm, g).
struct SimPart {
  std::string name;
  TriangleMesh mesh_O;
  double mass_g = 0.0;
  Mat3 inertia_g_mm2 = Mat3::Zero();  // about the COM, O axes
  double friction = 0.6;
  double z_c = 0.0;                    // contact plane
  Box3 bbox_O;
  Section section;                     // at z_c: the tip lines' contacts (jaw centre, load point)
  Decomposition collision;
  std::vector<Vec3> hull_points;       // the table's view of the part: support_points of the mesh
};

// The band the fingers can touch: from band_margin below the tips' bottom (z_c − tip_height/2)
// to the part's top, clipped to the part. With tip_slab, the band's first slab reaches
// band_margin above the tips' top and is the section at z_c (ContactSlab): the tips meet the
// contact plane's section whatever the mesh's vertex rows (a scanned part has one every
// ~0.27 mm, and slab boundaries across the tips made contacts with vertical normals;
// docs/validation.md "Collision geometry"). false: slabs at the vertex levels there too.
struct CollisionSettings {
  DecompositionSettings decomposition;
  double band_margin = 1.0;  // mm
  bool tip_slab = true;
  int hull_directions = 256; // support directions of the part's hull for the table
  void validate(const std::string& field) const;
};

// Builds the part's simulator view: section at z_c and the convex pieces of the band.
// `inertia_per_density` (mm⁵) and `volume` (mm³) from the part's mass properties.
[[nodiscard]] SimPart make_sim_part(std::string name, TriangleMesh mesh_O, double mass_g, double friction,
                                    const Mat3& inertia_per_density, double volume_mm3, double z_c,
                                    const FingerShape& fingers, const CollisionSettings& collision = {});

// The tips' torsional friction on `part` (mm): physics.tip_torsion when set, else µ·L/4 with
// L the length of the tip's line contact on the part's wall, the tip's height clipped to the
// part's height range (its bounding box), µ the tips' friction.
[[nodiscard]] double tip_torsion_mm(const SimPart& part, const FingerShape& fingers, const PhysicsSettings& physics);
// The tips' contact stiffness along the grip (N/mm) on a part of `part_mass_g`: the form of
// MuJoCo's soft contact at rest, force = κ·m_eff·d²/((1 − d)·dmax²·τ²·ζ²) × sink (solref τ, ζ;
// solimp's d at dmin), with m_eff the part's mass in series with the two fingers' (m·M/(m + M),
// M = 2 × finger_mass) and κ = 1.215: M and κ fitted to the sinks measured at 20 N on a box of
// 30 g to 1 kg (within 4 %; docs/validation.md "The close's split"). 280 N/mm on 100 g at the
// defaults. What hold_after_close takes for the close's split of finger 2's squeeze.
[[nodiscard]] double tip_stiffness_n_per_mm(const PhysicsSettings& physics, double part_mass_g);
// That line's length L (mm): tip_height where the part's wall is at least as tall.
[[nodiscard]] double tip_contact_length_mm(const SimPart& part, const FingerShape& fingers);

// The MJCF text of the model (SI units). Exposed for tests and `validate --write-mjcf`.
[[nodiscard]] std::string model_mjcf(const SimPart& part, const FingerShape& fingers, const PhysicsSettings& physics);

// MuJoCo reports a fatal error through the process-global mju_user_error, which by default
// prints the message and exits the process. This makes such an error a C++ exception
// (std::runtime_error "MuJoCo: …"), thrown from inside MuJoCo's C code: the handler belongs
// to the whole process and unwinds through C frames, so the library never installs it; an
// application that wants it calls this once before it builds a SimModel (fingerforge's main
// does; so do the sim tests). The library only quiets MuJoCo's warnings when the application
// has set no handler of its own (the trials read MuJoCo's warning counters).
void install_mujoco_error_handler();

// A compiled model: immutable, shared by every trial (each trial has its own MuJoCo data).
class SimModel {
 public:
  // InputError naming the part when MuJoCo refuses the model (its message included).
  SimModel(const SimPart& part, const FingerShape& fingers, const PhysicsSettings& physics);
  ~SimModel();
  SimModel(const SimModel&) = delete;
  SimModel& operator=(const SimModel&) = delete;

  [[nodiscard]] const SimPart& part() const { return part_; }
  [[nodiscard]] const FingerShape& fingers() const { return fingers_; }
  [[nodiscard]] const PhysicsSettings& physics() const { return physics_; }
  [[nodiscard]] std::size_t geoms() const;
  [[nodiscard]] const std::string& mjcf() const { return mjcf_; }

  struct Impl;
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  SimPart part_;
  FingerShape fingers_;
  PhysicsSettings physics_;
  std::string mjcf_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fingerforge::sim
