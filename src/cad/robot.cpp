// The hand with the new fingers as URDF and MJCF (docs/robot-export.md).
#include "fingerforge/cad/robot.hpp"

#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <gp_Mat.hxx>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <system_error>

#include "cad/finger_shape.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

namespace {

constexpr double kM = 1e-3;   // m per mm
constexpr double kKg = 1e-3;  // kg per g

// Fixed formatting, so that the same model gives the same bytes: 9 significant digits (well
// below the solids' and the formats' precision), |v| < 1e-15 written as "0".
std::string num(double v) {
  if (std::abs(v) < 1e-15) v = 0.0;  // the solids' round-off (a symmetric finger's ixy), and "-0"
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// The finger frames F in H at q = 0 (robot.hpp): finger 1 x_F = y_H, y_F = x_H, z_F = −z_H;
// finger 2 x_F = −y_H, y_F = −x_H, z_F = −z_H.
Mat3 R_HF(int finger) {
  Mat3 R;
  if (finger == 1) {
    R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  } else {
    R << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  }
  return R;
}

// URDF's rpy (R = Rz(yaw)·Ry(pitch)·Rx(roll)).
Vec3 rpy(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0)));
}

// A finger's collision primitives in F (m): each tip a vertical cylinder whose front line is its
// apex line, the base plate and the mount as boxes.
struct FingerBox {
  std::string name;
  Vec3 centre, size;  // full sizes
};
struct FingerTipCylinder {
  Vec3 centre;
  double radius, height;
};

std::vector<FingerTipCylinder> tip_cylinders(const FingerShape& s, int finger) {
  std::vector<FingerTipCylinder> out;
  const std::vector<Tip>& tips = s.finger_tips(finger);
  const std::vector<double> y = s.tip_offsets_F(finger);
  for (std::size_t t = 0; t < tips.size(); ++t) {
    const double apex = tips[t].depth - s.tip_depth;  // the foremost apex is at x_F = 0
    out.push_back({Vec3(apex - s.tip_radius, y[t], 0) * kM, s.tip_radius * kM, s.tip_height * kM});
  }
  return out;
}

FingerBox box_between(const std::string& name, const Vec3& lo_mm, const Vec3& hi_mm) {
  return {name, (lo_mm + hi_mm) / 2 * kM, (hi_mm - lo_mm) * kM};
}

std::vector<FingerBox> finger_boxes(const FingerShape& s, int finger) {
  const double datum = s.datum_height(), face = -s.tip_depth, back = face - s.base_width;
  const std::string n = std::to_string(finger);
  std::vector<FingerBox> out;
  out.push_back(box_between("base" + n, Vec3(back, -s.base_length / 2, -s.tip_height / 2),
                            Vec3(face, s.base_length / 2, datum)));
  if (s.mount == FingerMount::franka) {
    using namespace detail;
    out.push_back(box_between("mount" + n, Vec3(-kFrankaBlockBack, -kFrankaBlockWidth / 2, datum - kFrankaBlockHeight),
                              Vec3(std::max(-kFrankaBlockFront, back), kFrankaBlockWidth / 2, datum)));
  } else {
    out.push_back(box_between("mount" + n, Vec3(back - s.flat.plate_depth, -s.base_length / 2, datum - s.flat.plate_thickness),
                              Vec3(face, s.base_length / 2, datum)));
  }
  return out;
}

std::string inertia_attrs_urdf(const Mat3& I) {
  return "ixx=\"" + num(I(0, 0)) + "\" ixy=\"" + num(I(0, 1)) + "\" ixz=\"" + num(I(0, 2)) + "\" iyy=\"" +
         num(I(1, 1)) + "\" iyz=\"" + num(I(1, 2)) + "\" izz=\"" + num(I(2, 2)) + "\"";
}

void require_positive(double v, const std::string& field, const char* unit) {
  if (!(std::isfinite(v) && v > 0)) throw InputError(field + ": expected a value > 0 (" + unit + "), found " + num(v));
}

}  // namespace

RobotHand franka_hand() {
  RobotHand h;
  h.name = "franka_hand";
  // franka_ros franka_description/robots/common/franka_hand.xacro (Apache-2.0): the finger
  // joints' origin, axis and limits, the TCP; robots/common/inertial.yaml: the hand's inertial.
  h.datum_z = 0.0584;
  h.joint_lower = 0.0;
  h.joint_upper = 0.04;
  h.effort = 100.0;
  h.velocity = 0.2;
  h.damping = 0.3;
  h.mass = 0.73;
  h.com = Vec3(-0.01, 0, 0.03);
  h.inertia = Vec3(0.001, 0.0025, 0.0017);
  // The hand body's self-collision capsule of franka_hand.xacro (its second capsule, around the
  // stock fingers, is replaced by the new fingers).
  h.body.push_back({"body", HandPrimitive::Kind::capsule, Vec3(0, 0, 0.04), Vec3(0.04, 0.1, 0)});
  h.source = "Franka Hand: franka_ros franka_description (Apache-2.0), robots/common/franka_hand.xacro and "
             "robots/common/inertial.yaml; body drawn as the xacro's self-collision capsule, no Franka mesh";
  return h;
}

RobotHand flat_hand(const GripperSettings& gripper, Method method) {
  const GripperSettings::Hand& g = gripper.hand;
  g.validate("gripper.hand");
  RobotHand h;
  h.name = "flat_hand";
  h.datum_z = g.height * kM;
  const double lo = gripper.effective_opening_min(method).value_or(GripperSettings::kPhysicalOpeningMin);
  const double hi = gripper.effective_opening_max(method).value_or(GripperSettings::kPhysicalOpeningMax);
  if (hi / 2 > g.length / 2) {
    throw InputError("gripper.hand.length: " + num(g.length) + " mm is shorter than the jaw's opening (gripper.opening.max " +
                     num(hi) + " mm): the fingers would slide off the hand; expected at least " + num(hi) + " mm");
  }
  h.joint_lower = lo / 2 * kM;
  h.joint_upper = hi / 2 * kM;
  h.effort = gripper.force;
  h.velocity = g.finger_speed * kM;
  h.damping = 0.0;
  h.mass = g.mass * kKg;
  h.com = Vec3(0, 0, g.height / 2 * kM);
  const double a = g.width * kM, b = g.length * kM, c = g.height * kM;  // along x_H, y_H, z_H
  h.inertia = Vec3(h.mass / 12 * (b * b + c * c), h.mass / 12 * (a * a + c * c), h.mass / 12 * (a * a + b * b));
  h.body.push_back({"body", HandPrimitive::Kind::box, h.com, Vec3(a, b, c)});
  h.source = "generic two-finger hand of the job's gripper.hand keys (finger.mount flat)";
  return h;
}

RobotHand robot_hand(const FingerShape& shape, const GripperSettings& gripper, Method method) {
  return shape.mount == FingerMount::franka ? franka_hand() : flat_hand(gripper, method);
}

FingerInertial finger_inertial(const FingerDesign& design, int finger, double density) {
  require_positive(density, "gripper.hand.finger_density", "g/cm3");
  design.validate("finger");
  const TopoDS_Shape shape = detail::make_finger_shape(design, finger);
  GProp_GProps props;
  try {
    BRepGProp::VolumeProperties(shape, props);
  } catch (const Standard_Failure& e) {
    throw InputError("finger " + std::to_string(finger) + ": OpenCASCADE failed measuring the solid (" +
                     e.GetMessageString() + ")");
  }
  // Unit density: the volume (mm³) and the inertia tensor about the centre of mass (mm⁵; OCCT's
  // off-diagonals are the tensor's, −∫xy dV).
  const double rho = density * 1e-3;  // g/mm³
  FingerInertial f;
  f.volume_mm3 = props.Mass();
  f.mass = f.volume_mm3 * rho * kKg;
  const gp_Pnt c = props.CentreOfMass();
  f.com = Vec3(c.X(), c.Y(), c.Z()) * kM;
  const gp_Mat I = props.MatrixOfInertia();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.inertia(i, j) = I(i + 1, j + 1) * rho * kKg * kM * kM;
  f.inertia = (f.inertia + f.inertia.transpose()) / 2;
  return f;
}

RobotModel robot_model(const FingerDesign& design, const GripperSettings& gripper, Method method) {
  RobotModel m;
  m.shape = design.shape;
  m.hand = robot_hand(design.shape, gripper, method);
  m.finger_density = gripper.hand.finger_density;
  for (int f = 1; f <= kFingerCount; ++f) m.fingers[f - 1] = finger_inertial(design, f, m.finger_density);
  return m;
}

std::string robot_urdf(const RobotModel& m) {
  const RobotHand& h = m.hand;
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n"
    << "<!-- fingerforge: the " << h.name << " with the fingers for d_f = " << num(m.shape.d_f) << " mm, h_t = "
    << num(m.shape.tip_depth) << " mm (docs/robot-export.md). Units: m, kg, kg*m^2. " << h.source << ". -->\n"
    << "<robot name=\"fingerforge_" << h.name << "\">\n"
    << "  <material name=\"hand\"><color rgba=\"0.85 0.85 0.85 1\"/></material>\n"
    << "  <material name=\"finger\"><color rgba=\"0.2 0.45 0.8 1\"/></material>\n"
    << "  <link name=\"hand\">\n"
    << "    <inertial>\n"
    << "      <origin xyz=\"" << vec(h.com) << "\" rpy=\"0 0 0\"/>\n"
    << "      <mass value=\"" << num(h.mass) << "\"/>\n"
    << "      <inertia ixx=\"" << num(h.inertia.x()) << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << num(h.inertia.y())
    << "\" iyz=\"0\" izz=\"" << num(h.inertia.z()) << "\"/>\n"
    << "    </inertial>\n";
  // A capsule is a cylinder along y_H and a sphere at each end (URDF has no capsule).
  for (const char* kind : {"visual", "collision"}) {
    for (const HandPrimitive& p : h.body) {
      if (p.kind == HandPrimitive::Kind::box) {
        x << "    <" << kind << " name=\"" << p.name << "\">\n"
          << "      <origin xyz=\"" << vec(p.pos) << "\" rpy=\"0 0 0\"/>\n"
          << "      <geometry><box size=\"" << vec(p.size) << "\"/></geometry>\n";
        if (std::string(kind) == "visual") x << "      <material name=\"hand\"/>\n";
        x << "    </" << kind << ">\n";
      } else {
        const double r = p.size.x(), len = p.size.y();
        x << "    <" << kind << " name=\"" << p.name << "\">\n"
          << "      <origin xyz=\"" << vec(p.pos) << "\" rpy=\"" << num(M_PI / 2) << " 0 0\"/>\n"
          << "      <geometry><cylinder radius=\"" << num(r) << "\" length=\"" << num(len) << "\"/></geometry>\n";
        if (std::string(kind) == "visual") x << "      <material name=\"hand\"/>\n";
        x << "    </" << kind << ">\n";
        for (int e : {-1, 1}) {
          x << "    <" << kind << " name=\"" << p.name << (e < 0 ? "_end1" : "_end2") << "\">\n"
            << "      <origin xyz=\"" << vec(p.pos + Vec3(0, e * len / 2, 0)) << "\" rpy=\"0 0 0\"/>\n"
            << "      <geometry><sphere radius=\"" << num(r) << "\"/></geometry>\n";
          if (std::string(kind) == "visual") x << "      <material name=\"hand\"/>\n";
          x << "    </" << kind << ">\n";
        }
      }
    }
  }
  x << "  </link>\n"
    << "  <link name=\"tcp\"/>\n"
    << "  <joint name=\"tcp_joint\" type=\"fixed\">\n"
    << "    <parent link=\"hand\"/>\n"
    << "    <child link=\"tcp\"/>\n"
    << "    <origin xyz=\"0 0 " << num(m.tcp_z()) << "\" rpy=\"0 0 0\"/>\n"
    << "  </joint>\n";
  for (int f = 1; f <= kFingerCount; ++f) {
    const FingerInertial& fi = m.fingers[f - 1];
    const std::string n = std::to_string(f);
    const std::string mesh = "<mesh filename=\"meshes/finger" + n + ".stl\" scale=\"0.001 0.001 0.001\"/>";
    x << "  <link name=\"finger" << n << "\">\n"
      << "    <inertial>\n"
      << "      <origin xyz=\"" << vec(fi.com) << "\" rpy=\"0 0 0\"/>\n"
      << "      <mass value=\"" << num(fi.mass) << "\"/>\n"
      << "      <inertia " << inertia_attrs_urdf(fi.inertia) << "/>\n"
      << "    </inertial>\n"
      << "    <visual>\n"
      << "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
      << "      <geometry>" << mesh << "</geometry>\n"
      << "      <material name=\"finger\"/>\n"
      << "    </visual>\n"
      << "    <collision>\n"
      << "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
      << "      <geometry>" << mesh << "</geometry>\n"
      << "    </collision>\n"
      << "  </link>\n"
      << "  <joint name=\"finger" << n << "_joint\" type=\"prismatic\">\n"
      << "    <parent link=\"hand\"/>\n"
      << "    <child link=\"finger" << n << "\"/>\n"
      << "    <origin xyz=\"0 0 " << num(m.tcp_z()) << "\" rpy=\"" << vec(rpy(R_HF(f))) << "\"/>\n"
      << "    <axis xyz=\"-1 0 0\"/>\n"
      << "    <limit lower=\"" << num(h.joint_lower) << "\" upper=\"" << num(h.joint_upper) << "\" effort=\""
      << num(h.effort) << "\" velocity=\"" << num(h.velocity) << "\"/>\n"
      << "    <dynamics damping=\"" << num(h.damping) << "\"/>\n";
    if (f == 2) x << "    <mimic joint=\"finger1_joint\" multiplier=\"1\" offset=\"0\"/>\n";
    x << "  </joint>\n";
  }
  x << "</robot>\n";
  return x.str();
}

// kg on each finger joint: the drive's reflected inertia, a guess (unpublished), large against
// the ~24 g fingers so that a contact does not sink far under the grip force.
constexpr double kArmature = 0.1;

std::string robot_mjcf(const RobotModel& m) {
  const RobotHand& h = m.hand;
  // A finger driven by its full effort closes at its velocity limit: damping = effort / velocity.
  const double damping = h.effort / h.velocity;
  // The full effort until 2 mm before the target.
  const double kp = h.effort / 2e-3;
  std::ostringstream x;
  x << "<!-- fingerforge: the " << h.name << " with the fingers for d_f = " << num(m.shape.d_f) << " mm, h_t = "
    << num(m.shape.tip_depth) << " mm (docs/robot-export.md). Units: m, kg, s. " << h.source << ". -->\n"
    << "<mujoco model=\"fingerforge_" << h.name << "\">\n"
    << "  <compiler angle=\"radian\" meshdir=\"meshes\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"0.0005\"/>\n"
    // Stiff contacts: MuJoCo's default (0.02 s) lets the light fingers sink centimetres into a
    // part under the grip force; at 4 ms (8 steps) the Franka Hand's 100 N sinks a tip 0.11 mm,
    // and at 2 ms finger 2 chattered on a box (tests/sim/robot_mjcf_test.cpp).
    << "  <default>\n"
    << "    <geom solref=\"0.004 1\" solimp=\"0.95 0.99 0.0005\"/>\n"
    << "  </default>\n"
    << "  <asset>\n";
  for (int f = 1; f <= kFingerCount; ++f) {
    x << "    <mesh name=\"finger" << f << "\" file=\"finger" << f << ".stl\" scale=\"0.001 0.001 0.001\"/>\n";
  }
  x << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <body name=\"hand\">\n"
    << "      <inertial pos=\"" << vec(h.com) << "\" mass=\"" << num(h.mass) << "\" diaginertia=\"" << vec(h.inertia)
    << "\"/>\n";
  for (const HandPrimitive& p : h.body) {
    if (p.kind == HandPrimitive::Kind::box) {
      x << "      <geom name=\"" << p.name << "\" type=\"box\" pos=\"" << vec(p.pos) << "\" size=\"" << vec(p.size / 2)
        << "\" rgba=\"0.85 0.85 0.85 1\"/>\n";
    } else {
      const double r = p.size.x(), len = p.size.y();
      x << "      <geom name=\"" << p.name << "\" type=\"capsule\" fromto=\"" << vec(p.pos - Vec3(0, len / 2, 0)) << " "
        << vec(p.pos + Vec3(0, len / 2, 0)) << "\" size=\"" << num(r) << "\" rgba=\"0.85 0.85 0.85 1\"/>\n";
    }
  }
  x << "      <site name=\"tcp\" pos=\"0 0 " << num(m.tcp_z()) << "\" size=\"0.002\"/>\n";
  for (int f = 1; f <= kFingerCount; ++f) {
    const FingerInertial& fi = m.fingers[f - 1];
    const Mat3 R = R_HF(f);
    const Mat3& I = fi.inertia;
    x << "      <body name=\"finger" << f << "\" pos=\"0 0 " << num(m.tcp_z()) << "\" xyaxes=\""
      << vec(R.col(0)) << " " << vec(R.col(1)) << "\">\n"
      << "        <joint name=\"finger" << f << "_joint\" type=\"slide\" axis=\"-1 0 0\" limited=\"true\" range=\""
      << num(h.joint_lower) << " " << num(h.joint_upper) << "\" damping=\"" << num(damping)
      << "\" armature=\"" << num(kArmature) << "\"/>\n"
      << "        <inertial pos=\"" << vec(fi.com) << "\" mass=\"" << num(fi.mass) << "\" fullinertia=\""
      << num(I(0, 0)) << " " << num(I(1, 1)) << " " << num(I(2, 2)) << " " << num(I(0, 1)) << " " << num(I(0, 2))
      << " " << num(I(1, 2)) << "\"/>\n"
      << "        <geom name=\"finger" << f << "_visual\" type=\"mesh\" mesh=\"finger" << f
      << "\" contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\"0.2 0.45 0.8 1\"/>\n";
    const std::vector<FingerTipCylinder> tips = tip_cylinders(m.shape, f);
    for (std::size_t t = 0; t < tips.size(); ++t) {
      // A capsule as tall as the tip (MuJoCo collides capsules with boxes in closed form, with up to
      // two contacts along the line, where a cylinder's single general-convex contact wanders along
      // it); a cylinder when the tip is too low for one.
      const double r = tips[t].radius, half = tips[t].height / 2 - r;
      x << "        <geom name=\"tip" << f << "_" << t << "\" type=\"" << (half > 0 ? "capsule" : "cylinder")
        << "\" pos=\"" << vec(tips[t].centre) << "\" size=\"" << num(r) << " "
        << num(half > 0 ? half : tips[t].height / 2) << "\" group=\"3\"/>\n";
    }
    for (const FingerBox& b : finger_boxes(m.shape, f)) {
      x << "        <geom name=\"" << b.name << "\" type=\"box\" pos=\"" << vec(b.centre) << "\" size=\""
        << vec(b.size / 2) << "\" group=\"3\"/>\n";
    }
    x << "      </body>\n";
  }
  x << "    </body>\n"
    << "  </worldbody>\n"
    // The fingers slide in the hand's body (the Franka Hand's capsule is an envelope around its
    // finger carriages); MuJoCo's parent filter does not apply to a hand welded to the world.
    << "  <contact>\n"
    << "    <exclude body1=\"hand\" body2=\"finger1\"/>\n"
    << "    <exclude body1=\"hand\" body2=\"finger2\"/>\n"
    << "  </contact>\n"
    << "  <actuator>\n";
  // One servo per finger, commanded alike (the URDF's mimic): a joint equality between the
  // fingers was too soft to make finger 2 follow under the grip force.
  for (int f = 1; f <= kFingerCount; ++f) {
    x << "    <position name=\"finger" << f << "\" joint=\"finger" << f << "_joint\" kp=\"" << num(kp)
      << "\" ctrllimited=\"true\" ctrlrange=\"" << num(h.joint_lower) << " " << num(h.joint_upper)
      << "\" forcelimited=\"true\" forcerange=\"" << num(-h.effort) << " " << num(h.effort) << "\"/>\n";
  }
  x << "  </actuator>\n"
    << "</mujoco>\n";
  return x.str();
}

RobotFiles write_robot(const RobotModel& m, const FingerFiles& fingers, const fs::path& out_dir) {
  RobotFiles files;
  files.dir = out_dir;
  std::error_code ec;
  fs::create_directories(out_dir / "meshes", ec);
  if (ec) throw InputError((out_dir / "meshes").string() + ": cannot create the output folder (" + ec.message() + ")");
  for (int f = 1; f <= kFingerCount; ++f) {
    files.meshes[f - 1] = out_dir / "meshes" / ("finger" + std::to_string(f) + ".stl");
    write_file(files.meshes[f - 1], read_file(fingers.fingers[f - 1].stl));
  }
  files.urdf = out_dir / "hand.urdf";
  write_file(files.urdf, robot_urdf(m));
  files.mjcf = out_dir / "hand.xml";
  write_file(files.mjcf, robot_mjcf(m));
  return files;
}

HandGrasp hand_grasp(const RobotModel& m, const GraspPose& pose, double z_c, double s_front1, double s_front2) {
  HandGrasp g;
  g.opening_m = (s_front2 - s_front1) * kM;
  g.joint_m = g.opening_m / 2;  // the closed position is 0 (robot.hpp)
  g.within_stroke = g.joint_m >= m.hand.joint_lower - 1e-12 && g.joint_m <= m.hand.joint_upper + 1e-12;
  const Vec3 xg = pose.x_g(), yg = pose.y_g();
  const Vec3 p = pose.point_at(pose.y_o, z_c, (s_front1 + s_front2) / 2) * kM;
  g.T_O_tcp.block<3, 1>(0, 0) = yg;
  g.T_O_tcp.block<3, 1>(0, 1) = xg;
  g.T_O_tcp.block<3, 1>(0, 2) = Vec3(0, 0, -1);
  g.T_O_tcp.block<3, 1>(0, 3) = p;
  g.T_O_hand = g.T_O_tcp;
  g.T_O_hand.block<3, 1>(0, 3) = p + Vec3(0, 0, m.tcp_z());
  return g;
}

}  // namespace fingerforge
