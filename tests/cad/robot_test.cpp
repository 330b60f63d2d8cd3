// The hand with the new fingers as a robot model (issue 18 §3, docs/robot-export.md): the URDF passes
// check_urdf and carries the published Franka values and the finger solids' masses and
// inertias; the flat mount's hand follows its job keys; the files are byte-identical; a grasp's
// hand pose puts the tips on the contacts; `fingerforge finger --robot` writes the files.
#include "fingerforge/cad/robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

FingerDesign design(double d_f, FingerMount mount = FingerMount::franka) {
  FingerDesign d;
  d.shape.mount = mount;
  d.shape = with_three_contacts(d.shape, d_f);
  return d;
}

// The text of the element `<tag name="name" …>…</tag>` in a URDF.
std::string element(const std::string& urdf, const std::string& tag, const std::string& name) {
  const std::string open = "<" + tag + " name=\"" + name + "\"";
  const auto a = urdf.find(open);
  if (a == std::string::npos) return "";
  const auto b = urdf.find("</" + tag + ">", a);
  return urdf.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

// The number of attribute `attr` in the first `<tag …>` of `text`.
double attr(const std::string& text, const std::string& tag, const std::string& attr_name) {
  const std::regex re("<" + tag + "[^>]*\\s" + attr_name + "=\"([^\"]+)\"");
  std::smatch m;
  if (!std::regex_search(text, m, re)) return std::nan("");
  return std::stod(m[1]);
}

struct Written {
  FingerDesign design;
  RobotModel model;
  RobotFiles files;
};

Written write(const fs::path& dir, const FingerDesign& d, const GripperSettings& g = {}) {
  FingerWriteOptions opt;
  opt.preview = false;
  const FingerFiles fingers = write_fingers(d, dir, opt);
  Written w{d, robot_model(d, g, Method::physical), {}};
  w.files = write_robot(w.model, fingers, dir / kRobotDirName);
  return w;
}

// check_urdf's output, or nullopt when it is not installed.
std::optional<test::CommandResult> check_urdf(const fs::path& urdf) {
  if (!fs::exists("/usr/bin/check_urdf")) return std::nullopt;
  return test::run_command("/usr/bin/check_urdf '" + urdf.string() + "'");
}

TEST(Robot, FrankaUrdfPassesCheckUrdfWithThePublishedValuesAndTheSolidsMasses) {
  test::TempDir dir("ff-robot-franka");
  const Written w = write(dir / "f", design(33));
  const std::string urdf = test::read_text(w.files.urdf);
  const auto check = check_urdf(w.files.urdf);
  if (!check) GTEST_SKIP() << "/usr/bin/check_urdf is not installed (Debian liburdfdom-tools)";
  ASSERT_EQ(check->exit_code, 0) << check->out << check->err;
  EXPECT_NE(check->out.find("root Link: hand has 3 child(ren)"), std::string::npos) << check->out;
  for (const char* child : {"finger1", "finger2", "tcp"}) EXPECT_NE(check->out.find(child), std::string::npos) << child;

  // franka_description's finger joints: prismatic, 0 … 0.04 m, 100 N, 0.2 m/s, finger 2 mimics.
  for (const char* j : {"finger1_joint", "finger2_joint"}) {
    const std::string joint = element(urdf, "joint", j);
    ASSERT_FALSE(joint.empty()) << j;
    EXPECT_NE(joint.find("type=\"prismatic\""), std::string::npos) << joint;
    EXPECT_EQ(attr(joint, "limit", "lower"), 0.0);
    EXPECT_EQ(attr(joint, "limit", "upper"), 0.04);
    EXPECT_EQ(attr(joint, "limit", "effort"), 100.0);
    EXPECT_EQ(attr(joint, "limit", "velocity"), 0.2);
    EXPECT_EQ(attr(joint, "dynamics", "damping"), 0.3);
    // The finger frame F on the contact plane: the datum (the Franka finger joints, 0.0584 m) plus
    // the datum height (45 mm): the stock TCP, 0.1034 m.
    EXPECT_NE(joint.find("<origin xyz=\"0 0 0.1034\""), std::string::npos) << joint;
  }
  EXPECT_NE(element(urdf, "joint", "finger2_joint").find("<mimic joint=\"finger1_joint\""), std::string::npos);
  EXPECT_NE(element(urdf, "joint", "tcp_joint").find("<origin xyz=\"0 0 0.1034\""), std::string::npos);
  const std::string hand = element(urdf, "link", "hand");
  EXPECT_EQ(attr(hand, "mass", "value"), 0.73);
  EXPECT_EQ(attr(hand, "inertia", "iyy"), 0.0025);

  // Each finger's mass is its exact solid's volume × 1.24 g/cm³, in kg; its COM the solid's.
  for (int f = 1; f <= 2; ++f) {
    const FingerSolidInfo solid = finger_solid_info(w.design, f);
    const std::string link = element(urdf, "link", "finger" + std::to_string(f));
    const double mass = attr(link, "mass", "value");
    EXPECT_NEAR(mass, solid.volume_mm3 * 1.24e-6, 1e-10) << f;
    EXPECT_NEAR(mass, f == 1 ? 19158.236 * 1.24e-6 : 19180.519 * 1.24e-6, 1e-8) << f;  // docs/fingers.md's volumes
    EXPECT_NEAR(w.model.fingers[f - 1].com.x(), solid.com_mm.x() * 1e-3, 1e-12);
    EXPECT_NEAR(w.model.fingers[f - 1].com.z(), solid.com_mm.z() * 1e-3, 1e-12);
    EXPECT_NE(link.find("<mesh filename=\"meshes/finger" + std::to_string(f) + ".stl\" scale=\"0.001 0.001 0.001\"/>"),
              std::string::npos);
    // The inertia of the exact solid against the one of its exported mesh (an independent
    // integral over the triangles, part/mass_properties): within the tessellation's 0.01 %.
    const MassProperties mesh = mass_properties(read_geometry(w.files.meshes[f - 1]).mesh);
    const Mat3 I_mesh = mesh.inertia_per_density * 1.24e-3 * 1e-3 * 1e-6;  // mm⁵ → kg·m² at 1.24 g/cm³
    const Mat3& I = w.model.fingers[f - 1].inertia;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(I(i, i), I_mesh(i, i), 2e-4 * I_mesh(i, i)) << f << " " << i;
    EXPECT_NEAR(I(0, 2), I_mesh(0, 2), 1e-3 * std::abs(I_mesh(0, 2))) << f;
    EXPECT_NEAR(attr(link, "inertia", "ixx"), I(0, 0), 1e-8 * I(0, 0));
    EXPECT_NEAR(attr(link, "inertia", "ixz"), I(0, 2), 1e-8 * std::abs(I(0, 2)));
    // The copied mesh is the finger's STL.
    EXPECT_TRUE(test::read_text(w.files.meshes[f - 1]) == test::read_text(dir / "f" / ("finger" + std::to_string(f) + ".stl")));
  }
}

TEST(Robot, FlatHandFollowsItsJobKeys) {
  test::TempDir dir("ff-robot-flat");
  GripperSettings g;
  g.force = 40;
  g.opening_min = 10;
  g.opening_max = 60;
  g.hand.mass = 800;
  g.hand.height = 75;
  g.hand.finger_speed = 50;
  g.hand.finger_density = 2.0;
  const Written w = write(dir / "f", design(11, FingerMount::flat), g);
  const std::string urdf = test::read_text(w.files.urdf);
  if (const auto check = check_urdf(w.files.urdf)) {
    EXPECT_EQ(check->exit_code, 0) << check->out << check->err;
  }
  const std::string joint = element(urdf, "joint", "finger1_joint");
  EXPECT_EQ(attr(joint, "limit", "lower"), 0.005);  // opening.min / 2
  EXPECT_EQ(attr(joint, "limit", "upper"), 0.03);   // opening.max / 2
  EXPECT_EQ(attr(joint, "limit", "effort"), 40.0);
  EXPECT_EQ(attr(joint, "limit", "velocity"), 0.05);
  // Flange to datum 75 mm, datum to the contact plane 45 mm.
  EXPECT_NE(joint.find("<origin xyz=\"0 0 0.12\""), std::string::npos) << joint;
  const std::string hand = element(urdf, "link", "hand");
  EXPECT_EQ(attr(hand, "mass", "value"), 0.8);
  // A solid box 60 (x) × 140 (y) × 75 (z) mm of 0.8 kg: ixx = m/12·(b² + c²).
  // (9 significant digits in the file.)
  EXPECT_NEAR(attr(hand, "inertia", "ixx"), 0.8 / 12 * (0.14 * 0.14 + 0.075 * 0.075), 1e-11);
  EXPECT_NEAR(attr(hand, "inertia", "izz"), 0.8 / 12 * (0.06 * 0.06 + 0.14 * 0.14), 1e-11);
  EXPECT_NE(hand.find("<box size=\"0.06 0.14 0.075\"/>"), std::string::npos) << hand;
  EXPECT_NEAR(w.model.fingers[1].mass, finger_solid_info(w.design, 2).volume_mm3 * 2.0e-6, 1e-12);

  // Bad keys are errors naming the field.
  auto error = [&](const GripperSettings& bad) -> std::string {
    try {
      (void)robot_model(w.design, bad, Method::physical);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  GripperSettings b = g;
  b.hand.mass = -1;
  EXPECT_EQ(error(b), "gripper.hand.mass: expected a mass in g > 0, found -1");
  b = g;
  b.hand.finger_density = 0;
  EXPECT_NE(error(b).find("gripper.hand.finger_density"), std::string::npos) << error(b);
  b = g;
  b.hand.length = 50;
  EXPECT_EQ(error(b), "gripper.hand.length: 50 mm is shorter than the jaw's opening (gripper.opening.max 60 mm): the "
                      "fingers would slide off the hand; expected at least 60 mm");
}

TEST(Robot, FilesAreByteIdentical) {
  test::TempDir dir("ff-robot-same");
  const Written a = write(dir / "a", design(20));
  const Written b = write(dir / "b", design(20));
  EXPECT_TRUE(test::read_text(a.files.urdf) == test::read_text(b.files.urdf));
  EXPECT_TRUE(test::read_text(a.files.mjcf) == test::read_text(b.files.mjcf));
  EXPECT_EQ(robot_urdf(a.model), test::read_text(a.files.urdf));
}

// Hand-derived: θ = 0.7, y_o = 3 mm, z_c = −2 mm, finger 1's contact at s = −20 mm and finger 2's
// foremost at s = 25 mm. The TCP is at the jaw's middle, s = 2.5 mm; the opening is 45 mm; each
// tip's apex, given in the hand frame at joint value 22.5 mm, lands on its contact in O.
TEST(Robot, HandGraspPutsTheTipsOnTheContacts) {
  RobotModel m;
  m.hand = franka_hand();
  m.shape = with_three_contacts(FingerShape{}, 33);
  const GraspPose pose{0.7, 3.0};
  const HandGrasp g = hand_grasp(m, pose, -2.0, -20.0, 25.0);
  EXPECT_NEAR(g.opening_m, 0.045, 1e-15);
  EXPECT_NEAR(g.joint_m, 0.0225, 1e-15);
  EXPECT_TRUE(g.within_stroke);
  const Vec3 xg(std::cos(0.7), std::sin(0.7), 0), yg(-std::sin(0.7), std::cos(0.7), 0);
  const Mat3 R = g.T_O_hand.block<3, 3>(0, 0);
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
  EXPECT_LT((R.col(2) - Vec3(0, 0, -1)).norm(), 1e-15);  // the approach is down, along −z of O
  const Vec3 tcp_O = (3.0 * yg + 2.5 * xg + Vec3(0, 0, -2.0)) * 1e-3;
  EXPECT_LT((g.T_O_tcp.block<3, 1>(0, 3) - tcp_O).norm(), 1e-15);
  EXPECT_LT((g.T_O_hand.block<3, 1>(0, 3) - (tcp_O + Vec3(0, 0, 0.1034))).norm(), 1e-15);
  // CP1 (finger 1, lateral 0) at s = −20; CP2, CP3 (finger 2, lateral ±16.5) at s = 25.
  const double q = g.joint_m;
  const struct {
    Vec3 p_H;
    Vec3 p_O;
  } tips[] = {{Vec3(0, -q, 0.1034), (3.0 * yg - 20.0 * xg + Vec3(0, 0, -2)) * 1e-3},
              {Vec3(0.0165, q, 0.1034), ((3.0 + 16.5) * yg + 25.0 * xg + Vec3(0, 0, -2)) * 1e-3},
              {Vec3(-0.0165, q, 0.1034), ((3.0 - 16.5) * yg + 25.0 * xg + Vec3(0, 0, -2)) * 1e-3}};
  for (const auto& t : tips) {
    const Vec3 p = R * t.p_H + g.T_O_hand.block<3, 1>(0, 3);
    EXPECT_LT((p - t.p_O).norm(), 1e-15) << p.transpose() << " vs " << t.p_O.transpose();
  }
  // An opening beyond the Franka Hand's 80 mm is outside the stroke.
  EXPECT_FALSE(hand_grasp(m, pose, -2.0, -45.0, 40.0).within_stroke);
}

TEST(RobotCli, FingerRobotWritesTheFiles) {
  test::TempDir dir("ff-robot-cli");
  const fs::path out = dir / "f";
  const auto r = test::run_fingerforge("finger --d-f 33 --robot --no-preview --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* n : {"robot/hand.urdf", "robot/hand.xml", "robot/meshes/finger1.stl", "robot/meshes/finger2.stl"}) {
    EXPECT_TRUE(fs::exists(out / n)) << n;
  }
  EXPECT_NE(r.out.find("robot: franka_hand with these fingers (finger masses 23.76 g and 23.78 g) as hand.urdf and "
                       "hand.xml in " + (out / "robot").string()),
            std::string::npos)
      << r.out;
  // The library's bytes.
  const Written lib = write(dir / "lib", design(33));
  EXPECT_TRUE(test::read_text(out / "robot" / "hand.urdf") == test::read_text(lib.files.urdf));
  EXPECT_TRUE(test::read_text(out / "robot" / "hand.xml") == test::read_text(lib.files.mjcf));
  // Without --robot, no robot folder.
  const auto plain = test::run_fingerforge("finger --d-f 33 --no-preview --out '" + (dir / "p").string() + "'");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_FALSE(fs::exists(dir / "p" / "robot"));
  // The flat mount's hand from the --hand-* options.
  const auto flat = test::run_fingerforge("finger --d-f 11 --mount flat --robot --hand-mass 800 --opening-max 60 "
                                          "--no-preview --out '" + (dir / "flat").string() + "'");
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  const std::string urdf = test::read_text(dir / "flat" / "robot" / "hand.urdf");
  EXPECT_EQ(attr(element(urdf, "link", "hand"), "mass", "value"), 0.8);
  EXPECT_EQ(attr(element(urdf, "joint", "finger2_joint"), "limit", "upper"), 0.03);
  const auto bad = test::run_fingerforge("finger --d-f 11 --robot --hand-finger-density 0 --no-preview --out '" +
                                         (dir / "bad").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("gripper.hand.finger_density: expected a density in g/cm3 > 0, found 0"), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace fingerforge
