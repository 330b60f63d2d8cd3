// The robot model's MJCF (issue 18 §3, docs/robot-export.md) compiles with MuJoCo, and, with a part
// placed in a grasp pose by T_O_hand, closing the fingers makes each of the three tips touch it.
#ifdef FINGERFORGE_HAVE_OCCT
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include "fingerforge/cad/robot.hpp"
#include "sim_fixtures.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

std::string nums(const Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.x() << " " << v.y() << " " << v.z();
  return s.str();
}

// Where the line p(s) = q + s·d (d a unit vector in the xy-plane) enters and leaves the box
// |x| ≤ a, |y| ≤ b: the slab method, by hand.
std::pair<double, double> box_hits(const Vec2& q, const Vec2& d, double a, double b) {
  double lo = -1e300, hi = 1e300;
  for (int i = 0; i < 2; ++i) {
    const double half = i == 0 ? a : b;
    if (std::abs(d[i]) < 1e-15) continue;
    double s0 = (-half - q[i]) / d[i], s1 = (half - q[i]) / d[i];
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
  }
  return {lo, hi};
}

struct Closed {
  std::set<std::string> touching;  // the hand's geoms in contact with the part
  double q1 = 0, q2 = 0;
  std::vector<double> contact_z_O;  // the tip contacts' heights in O (mm)
};

// A box part 2a × 2b × 2c (mm) centred at c_O, turned by θ about z in O (so that its faces are
// square to the grasp's closing axis), gripped at (θ, y_o) with the contact plane δ = 5 mm below
// its top. The scene is the written hand.xml with the part added, fixed, at T_W_O = T_O_hand⁻¹
// (the hand is at the world origin).
Closed close_on_box(const FingerDesign& d, const GripperSettings& g, const fs::path& dir, double a, double b, double c,
                    const Vec3& c_O, const GraspPose& pose, HandGrasp* grasp_out = nullptr) {
  FingerWriteOptions opt;
  opt.preview = false;
  const FingerFiles fingers = write_fingers(d, dir, opt);
  const RobotModel model = robot_model(d, g, Method::physical);
  const RobotFiles files = write_robot(model, fingers, dir / kRobotDirName);

  // The contacts by hand: in the box's frame B the closing axis x_g is B's x axis.
  const double z_c = c_O.z() + c - 5.0;
  const Vec2 xg(std::cos(pose.theta), std::sin(pose.theta)), yg(-xg.y(), xg.x());
  auto line_hits = [&](double u) {
    const Vec2 q = (pose.y_o + u) * yg - c_O.head<2>();
    const Vec2 q_B(q.dot(xg), q.dot(yg));  // B's axes are x_g, y_g
    return box_hits(q_B, Vec2(1, 0), a, b);
  };
  const double s1 = line_hits(0).first;
  const double s2 = std::max(line_hits(d.shape.d_f / 2).second, line_hits(-d.shape.d_f / 2).second);
  const HandGrasp grasp = hand_grasp(model, pose, z_c, s1, s2);
  if (grasp_out) *grasp_out = grasp;

  Mat4 T_O_B = Mat4::Identity();
  T_O_B.block<2, 1>(0, 0) << xg;
  T_O_B.block<2, 1>(0, 1) << yg;
  T_O_B.block<3, 1>(0, 3) = c_O * 1e-3;
  const Mat4 T_W_B = grasp.T_O_hand.inverse() * T_O_B;
  const Mat3 R = T_W_B.block<3, 3>(0, 0);
  std::string scene = test::read_text(files.mjcf);
  const std::string part = "    <body name=\"part\" pos=\"" + nums(T_W_B.block<3, 1>(0, 3)) + "\" xyaxes=\"" +
                           nums(R.col(0)) + " " + nums(R.col(1)) + "\">\n      <geom name=\"part\" type=\"box\" size=\"" +
                           nums(Vec3(a, b, c) * 1e-3) + "\"/>\n    </body>\n  </worldbody>";
  scene.replace(scene.find("  </worldbody>"), std::string("  </worldbody>").size(), part);
  const fs::path scene_path = dir / kRobotDirName / "scene.xml";
  std::ofstream(scene_path) << scene;

  char error[1024] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(mj_loadXML(scene_path.c_str(), nullptr, error, sizeof error),
                                                  mj_deleteModel);
  if (!m) {
    ADD_FAILURE() << "MuJoCo refused the scene: " << error;
    return {};
  }
  std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(m.get()), mj_deleteData);
  const int j1 = mj_name2id(m.get(), mjOBJ_JOINT, "finger1_joint"), j2 = mj_name2id(m.get(), mjOBJ_JOINT, "finger2_joint");
  // Open, then close: the position servo's target is the closed jaw.
  data->qpos[m->jnt_qposadr[j1]] = model.hand.joint_upper;
  data->qpos[m->jnt_qposadr[j2]] = model.hand.joint_upper;
  data->ctrl[0] = data->ctrl[1] = model.hand.joint_lower;
  for (int i = 0; i < 1000; ++i) mj_step(m.get(), data.get());  // 0.5 s
  Closed out;
  out.q1 = data->qpos[m->jnt_qposadr[j1]];
  out.q2 = data->qpos[m->jnt_qposadr[j2]];
  const int part_geom = mj_name2id(m.get(), mjOBJ_GEOM, "part");
  for (int i = 0; i < data->ncon; ++i) {
    const mjContact& k = data->contact[i];
    const int other = k.geom1 == part_geom ? k.geom2 : k.geom2 == part_geom ? k.geom1 : -1;
    if (other < 0) continue;
    const std::string name = mj_id2name(m.get(), mjOBJ_GEOM, other);
    out.touching.insert(name);
    if (name.rfind("tip", 0) == 0) {
      const Vec3 p_W(k.pos[0], k.pos[1], k.pos[2]);
      const Mat4 T_O_W = grasp.T_O_hand;
      out.contact_z_O.push_back((T_O_W.block<3, 3>(0, 0) * p_W + T_O_W.block<3, 1>(0, 3)).z() * 1e3);
    }
  }
  return out;
}

FingerDesign design(double d_f, FingerMount mount) {
  FingerDesign d;
  d.shape.mount = mount;
  d.shape = with_three_contacts(d.shape, d_f);
  return d;
}

void expect_three_tips(const Closed& c, double opening_m, double z_c) {
  // The three tips, and nothing else of the hand (the base plates stand h_t behind them).
  EXPECT_EQ(c.touching, (std::set<std::string>{"tip1_0", "tip2_0", "tip2_1"}));
  // Each finger stops at the part, within a contact's sinking (measured: at most 0.11 mm, the
  // Franka Hand's single tip on finger 1 under its 100 N).
  EXPECT_NEAR(c.q1, opening_m / 2, 3e-4);
  EXPECT_NEAR(c.q2, opening_m / 2, 3e-4);
  // On the contact plane, within the tips' height.
  for (double z : c.contact_z_O) EXPECT_NEAR(z, z_c, 2.0 + 1e-6);
}

TEST(RobotMjcf, FrankaHandClosesWithEachTipOnThePart) {
  test::TempDir dir("ff-robot-mjcf");
  HandGrasp g;
  // A 40 × 50 × 30 mm box, off O's origin and turned by 0.4 rad; d_f = 33 mm, y_o = 2 mm.
  const Vec3 c_O(1.5, -2.0, -3.0);
  const Closed c = close_on_box(design(33, FingerMount::franka), GripperSettings{}, dir / "f", 20, 25, 15, c_O,
                                GraspPose{0.4, 2.0}, &g);
  EXPECT_NEAR(g.opening_m, 0.040, 1e-12);
  expect_three_tips(c, g.opening_m, c_O.z() + 15 - 5);
}

TEST(RobotMjcf, FlatHandClosesWithEachTipOnThePart) {
  test::TempDir dir("ff-robot-mjcf-flat");
  HandGrasp g;
  GripperSettings gs;
  gs.force = 30;
  const Vec3 c_O(0, 0, 0);
  const Closed c = close_on_box(design(11, FingerMount::flat), gs, dir / "f", 12, 10, 10, c_O, GraspPose{2.5, -1.0}, &g);
  EXPECT_NEAR(g.opening_m, 0.024, 1e-12);
  expect_three_tips(c, g.opening_m, c_O.z() + 10 - 5);
}

}  // namespace
}  // namespace fingerforge
#endif
