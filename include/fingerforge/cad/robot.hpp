#pragma once
// The hand with the new fingers as a robot model (issue 18 §3, docs/robot-export.md): URDF (links, the
// prismatic finger joints with their stroke limits, visual and collision meshes, masses and
// inertias from the finger solids) and MJCF, and the pose of the hand for a grasp.
//
// Units: metres, kilograms, kg·m², seconds, newtons — the robot tools' units, not fingerforge's
// mm and g.
//
// Hand frame H (the URDF's root link `hand`, the Franka Hand's `panda_hand`): the origin at the
// flange, z_H along the approach (from the flange towards the fingers and the part), the fingers
// slide along ±y_H. In a grasp's gripper frame (SPEC §2) y_H = x_g, z_H = −z and x_H = y_g:
// finger 2 (two tips, on the +x_g side) is on +y_H, finger 1 on −y_H. Each finger link's frame
// is its finger frame F (fingerforge/cad/finger.hpp) in metres, so the finger STLs go in as
// they are (scale 0.001). The TCP frame `tcp` has H's axes, on the contact plane in the middle
// of the jaw: tcp_z() below the flange. Each finger joint q ≥ 0 (m) opens its finger: at q = 0
// its tips' foremost apex is on the jaw's middle plane (y_H = 0), so the jaw opening at the
// apexes is 2q (the Franka Hand's convention: its stock fingers' pads meet at q = 0).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fingerforge/cad/finger.hpp"
#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/grasp_pose.hpp"
#include "fingerforge/core/settings.hpp"
#include "fingerforge/core/types.hpp"

namespace fingerforge {

using Mat4 = Eigen::Matrix4d;

// A primitive of the hand body, in H (m).
struct HandPrimitive {
  enum class Kind { box, capsule };
  std::string name;
  Kind kind = Kind::box;
  Vec3 pos = Vec3::Zero();   // centre
  Vec3 size = Vec3::Zero();  // box: full edge lengths; capsule: (radius, cylinder length along y_H, 0)
};

// The hand the fingers mount on (docs/robot-export.md "The hands").
struct RobotHand {
  std::string name;                 // "franka_hand" | "flat_hand"
  double datum_z = 0.0;             // m below the flange: the fingers' mount datum (the finger joints' origin)
  double joint_lower = 0.0;         // m, each finger joint
  double joint_upper = 0.0;         // m
  double effort = 0.0;              // N, each finger joint
  double velocity = 0.0;            // m/s, each finger joint
  double damping = 0.0;             // N·s/m, each finger joint (URDF dynamics)
  double mass = 0.0;                // kg, the body without the fingers
  Vec3 com = Vec3::Zero();          // m, in H
  Vec3 inertia = Vec3::Zero();      // kg·m², principal moments about com along H's axes
  std::vector<HandPrimitive> body;  // visual and collision primitives
  std::string source;               // one line: where the values come from
};

// The Franka Hand: franka_ros' franka_description (Apache-2.0) values — finger joints 0.0584 m
// below the flange, 0 … 0.04 m each along ±y, effort 100 N, velocity 0.2 m/s, damping 0.3; mass
// 0.73 kg at (−0.01, 0, 0.03) m with inertia diag(0.001, 0.0025, 0.0017) kg·m²; the body as the
// capsule of its self-collision envelope (radius 0.04 m, 0.1 m long along y, 0.04 m below the
// flange). No Franka mesh is used.
[[nodiscard]] RobotHand franka_hand();
// The generic hand of the flat mount from gripper.hand.* (mm, g → m, kg): a box body `length`
// along y_H, `width` along x_H, from the flange down `height` to the finger datum, its mass at
// the box's centre with a solid box's inertia; each finger joint from opening.min/2 to
// opening.max/2 (the method's values in force; unset bounds: 0 and 80 mm), effort gripper.force,
// velocity hand.finger_speed. InputError naming the field for a bad value.
[[nodiscard]] RobotHand flat_hand(const GripperSettings& gripper, Method method);
// franka_hand() for a Franka mount, flat_hand() for a flat one.
[[nodiscard]] RobotHand robot_hand(const FingerShape& shape, const GripperSettings& gripper, Method method);

// A finger link's mass properties: the exact solid's (BRepGProp), frame F in metres.
struct FingerInertial {
  double mass = 0.0;               // kg: volume × finger density
  Vec3 com = Vec3::Zero();         // m, frame F
  Mat3 inertia = Mat3::Zero();     // kg·m², about com, F's axes (the tensor: off-diagonals −∫xy dm)
  double volume_mm3 = 0.0;         // of the exact solid
};
// InputError for an unbuildable design or a density ≤ 0.
[[nodiscard]] FingerInertial finger_inertial(const FingerDesign& design, int finger, double density_g_cm3);

struct RobotModel {
  RobotHand hand;
  FingerShape shape;
  std::array<FingerInertial, kFingerCount> fingers;
  double finger_density = 1.24;  // g/cm³
  // m below the flange: the contact plane, datum_height() below the finger datum (the Franka
  // Hand's stock TCP, 0.1034 m, with the default 45 mm datum height).
  [[nodiscard]] double tcp_z() const { return hand.datum_z + shape.datum_height() * 1e-3; }
};
// The hand for `design` (robot_hand) with the fingers' mass properties from their solids.
[[nodiscard]] RobotModel robot_model(const FingerDesign& design, const GripperSettings& gripper, Method method);

// The texts, byte-identical for the same model (fixed number formatting). Their meshes are
// "meshes/finger1.stl" and "meshes/finger2.stl", relative to the file, in mm (scaled by 0.001).
[[nodiscard]] std::string robot_urdf(const RobotModel& model);
// MJCF: the hand fixed in the world at the origin (attach it to an arm, or weld it), each finger
// a slide joint with the URDF's limits driven by its own position actuator (`finger1`,
// `finger2`; ctrl in m, force limited to the effort), commanded alike for the URDF's mimic.
// Collision: the hand body's primitives, each tip a vertical cylinder (tip<n>_<k>) at its apex
// line, the base plate and the mount as boxes; the finger meshes are visual only
// (MuJoCo collides a mesh's convex hull, which would fill the gap between finger 2's tips).
[[nodiscard]] std::string robot_mjcf(const RobotModel& model);

struct RobotFiles {
  std::filesystem::path dir;
  std::filesystem::path urdf;   // <dir>/hand.urdf
  std::filesystem::path mjcf;   // <dir>/hand.xml
  std::array<std::filesystem::path, kFingerCount> meshes;  // <dir>/meshes/finger<n>.stl
};
inline constexpr const char* kRobotDirName = "robot";
// Writes hand.urdf, hand.xml and copies the finger STLs `fingers` wrote into out_dir/meshes.
// InputError naming the path when a file cannot be written.
RobotFiles write_robot(const RobotModel& model, const FingerFiles& fingers, const std::filesystem::path& out_dir);

// ---------------------------------------------------------------------------------------
// A grasp for the robot (grasps.json, docs/robot-export.md)

// Where each finger's rigid tip row stops (SPEC §11.2): finger 1's foremost contact
// s_front1 = min over its tips' s, finger 2's s_front2 = max over its tips' s (mm along x_g).
struct HandGrasp {
  double opening_m = 0.0;   // s_front2 − s_front1, the jaw opening at the apexes
  double joint_m = 0.0;     // each finger joint's value: opening/2 − the closed position (0)
  bool within_stroke = false;  // joint_m inside [joint_lower, joint_upper]
  Mat4 T_O_tcp = Mat4::Identity();   // the TCP in the part's frame O (m)
  Mat4 T_O_hand = Mat4::Identity();  // the hand frame H in O (m)
};
// The TCP on the contact plane z_c (mm, O) at the middle of the jaw, on the gripping axis:
// p = y_o·y_g + z_c·z + (s_front1 + s_front2)/2·x_g, axes x = y_g, y = x_g, z = −z; the hand
// tcp_z() above it along +z.
[[nodiscard]] HandGrasp hand_grasp(const RobotModel& model, const GraspPose& pose, double z_c_mm, double s_front1_mm,
                                   double s_front2_mm);

}  // namespace fingerforge
