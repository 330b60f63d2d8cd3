// `fingerforge design` writes the hand with the chosen fingers and grasps.json into
// fingers/robot/ (issue 18 §3, docs/robot-export.md): each part's chosen and next best grasp, whose
// T_O_hand puts the tips, given in the hand frame, on the grasp's contacts in O (those of
// chosen_grasps.csv, written by another writer), and whose T_file_hand is T_file_O · T_O_hand
// and puts the contacts on the part file's own faces. --no-robot and --no-fingers leave no
// robot folder, and an earlier run's is removed.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Mat4 = Eigen::Matrix4d;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

Mat4 mat(const json& j) {
  Mat4 T;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) T(i, k) = j.at(i).at(k).get<double>();
  return T;
}
Vec3 apply(const Mat4& T, const Vec3& p) { return T.block<3, 3>(0, 0) * p + T.block<3, 1>(0, 3); }

// chosen_grasps.csv's rows: part → its cells.
std::map<std::string, std::vector<std::string>> chosen_rows(const fs::path& csv, std::vector<std::string>& header) {
  std::ifstream f(csv);
  std::string line;
  std::map<std::string, std::vector<std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string c;
    while (std::getline(ss, c, ',')) out.push_back(c);
    return out;
  };
  std::getline(f, line);
  header = split(line);
  while (std::getline(f, line)) {
    const auto cells = split(line);
    rows[cells.at(0)] = cells;
  }
  return rows;
}

class RobotGrasps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("ff-robot-grasps");
    const fs::path& d = dir_->path();
    fs::create_directories(d / "parts");
    // In the file: a 40 × 30 × 20 mm box from (10, −5, 0), standing on its file-y axis (up: +y)
    // and turned by 30° about the new z: the file frame is far from O.
    write_stl_binary(test::box_mesh(40, 30, 20, Vec3(10, -5, 0)), d / "parts" / "box.stl");
    write_stl_binary(test::extrude_polygon(test::ellipse_polygon(40, 25, 200), 0, 20), d / "parts" / "ellipse.stl");
    test::write_text(d / "job.yaml",
                     "grasp_space: {theta: {from: 0, to: 3.1, step: 0.3}, y_o: {from: -4, to: 4, step: 2}}\n"
                     "finger: {d_f: [9, 17]}\n"
                     "parts:\n"
                     "  - {name: box, file: parts/box.stl, mass: 100, up: +y, rotate_deg: [0, 0, 30]}\n"
                     "  - {name: ellipse, file: parts/ellipse.stl, mass: 100}\n");
    run_ = new test::CommandResult(test::run_fingerforge("design " + q(d / "job.yaml") + " --no-report --threads 2 --out " +
                                                         q(d / "o")));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete dir_;
  }
  void SetUp() override {
    // The fingers (and so the robot folder) need OpenCASCADE.
    if ((run_->out + run_->err).find("built without OpenCASCADE") != std::string::npos) GTEST_SKIP() << "built without OpenCASCADE";
  }
  static inline test::TempDir* dir_ = nullptr;
  static inline test::CommandResult* run_ = nullptr;
};

TEST_F(RobotGrasps, HandPosesPutTheTipsOnTheContacts) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  const fs::path robot = dir_->path() / "o" / "fingers" / "robot";
  for (const char* n : {"hand.urdf", "hand.xml", "grasps.json", "meshes/finger1.stl", "meshes/finger2.stl"}) {
    EXPECT_TRUE(fs::exists(robot / n)) << n;
  }
  EXPECT_NE(run_->out.find("robot: the franka_hand with these fingers (hand.urdf, hand.xml) and grasps.json in " +
                           robot.string()),
            std::string::npos)
      << run_->out;
  if (fs::exists("/usr/bin/check_urdf")) {
    const auto check = test::run_command("/usr/bin/check_urdf " + q(robot / "hand.urdf"));
    EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  }
  const json result = json::parse(test::read_text(dir_->path() / "o" / "result.json"));
  const json g = json::parse(test::read_text(robot / "grasps.json"));
  const double d_f = result["chosen"]["d_f"].get<double>();
  EXPECT_EQ(g["design"]["d_f_mm"].get<double>(), d_f);
  const Mat4 T_hand_tcp = mat(g["hand"]["T_hand_tcp"]);
  EXPECT_NEAR(T_hand_tcp(2, 3), 0.1034, 1e-15);  // the Franka Hand's TCP with the 45 mm datum height
  std::vector<std::string> header;
  const auto rows = chosen_rows(dir_->path() / "o" / "chosen_grasps.csv", header);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_EQ(g["parts"].size(), 2u);
  for (const json& part : g["parts"]) {
    const std::string name = part["name"];
    SCOPED_TRACE(name);
    ASSERT_EQ(part["grasps"].size(), 2u);
    EXPECT_EQ(part["grasps"][0]["rank"], "chosen");
    EXPECT_EQ(part["grasps"][1]["rank"], "next_best");
    const auto& row = rows.at(name);
    EXPECT_NEAR(part["grasps"][0]["theta_rad"].get<double>(), std::stod(row[col("theta")]), 1e-9);
    EXPECT_NEAR(part["grasps"][0]["y_o_mm"].get<double>(), std::stod(row[col("y_o")]), 1e-9);
    EXPECT_GE(part["grasps"][0]["q_net"].get<double>(), part["grasps"][1]["q_net"].get<double>());
    const Mat4 T_file_O = mat(part["T_file_O"]);
    for (const json& grasp : part["grasps"]) {
      const Mat4 T_O_hand = mat(grasp["T_O_hand"]);
      const Mat4 T_file_hand = mat(grasp["T_file_hand"]);
      EXPECT_LT((T_file_hand - T_file_O * T_O_hand).norm(), 1e-12);
      EXPECT_LT((mat(grasp["T_O_tcp"]) - T_O_hand * T_hand_tcp).norm(), 1e-12);
      const double opening = grasp["opening_m"].get<double>();
      const double joint = grasp["finger_joints_m"][0].get<double>();
      EXPECT_NEAR(joint, opening / 2, 1e-15);
      EXPECT_TRUE(grasp["within_stroke"].get<bool>());
      // The tips' apexes in the hand frame at the grasp's joint value (docs/robot-export.md): finger 1's
      // (lateral 0) at y = −q, finger 2's (lateral ±d_f/2 along x) at y = +q, all on the TCP plane.
      const double z = T_hand_tcp(2, 3);
      const Vec3 tips_H[3] = {Vec3(0, -joint, z), Vec3(d_f / 2e3, joint, z), Vec3(-d_f / 2e3, joint, z)};
      const json& contacts = grasp["contacts_O_m"];
      ASSERT_EQ(contacts.size(), 3u);
      for (int i = 0; i < 3; ++i) {
        const Vec3 p_O(contacts[i][0].get<double>(), contacts[i][1].get<double>(), contacts[i][2].get<double>());
        // Finger 1's contact exactly; finger 2's two within the contact tolerance τ = 0.1 mm (the
        // rigid finger stops at the foremost, and the other may lie up to τ behind it).
        EXPECT_LT((apply(T_O_hand, tips_H[i]) - p_O).norm(), i == 0 ? 1e-12 : 1e-4 + 1e-12) << i;
        // In the part's file: on one of the box's side faces (x = 10 or 50, z = 0 or 20; file y is up).
        if (name == "box") {
          const Vec3 p_file = apply(T_file_O, p_O) * 1e3;
          const double face = std::min({std::abs(p_file.x() - 10), std::abs(p_file.x() - 50), std::abs(p_file.z()),
                                        std::abs(p_file.z() - 20)});
          EXPECT_LT(face, 1e-6) << p_file.transpose();
          EXPECT_GT(p_file.y(), -5);
          EXPECT_LT(p_file.y(), 25);
        }
      }
      // The chosen grasp's contacts are chosen_grasps.csv's (mm there).
      if (grasp["rank"] == "chosen") {
        for (int i = 0; i < 3; ++i) {
          for (int k = 0; k < 3; ++k) {
            const std::string c = "p" + std::to_string(i + 1) + "_" + "xyz"[k];
            EXPECT_NEAR(contacts[i][k].get<double>() * 1e3, std::stod(row[col(c)]), 1e-6) << c;
          }
        }
      }
    }
  }
}

TEST_F(RobotGrasps, SameJobSameBytesAndTheFlatMountsHand) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  const fs::path& d = dir_->path();
  const auto again = test::run_fingerforge("design " + q(d / "job.yaml") + " --no-report --threads 2 --out " + q(d / "o2"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* n : {"grasps.json", "hand.urdf", "hand.xml"}) {
    EXPECT_TRUE(test::read_text(d / "o" / "fingers" / "robot" / n) == test::read_text(d / "o2" / "fingers" / "robot" / n))
        << n;
  }
  // The flat mount: the job's generic hand, its datum 75 mm below the flange.
  std::string job = test::read_text(d / "job.yaml");
  job.replace(job.find("finger: {d_f: [9, 17]}"), std::string("finger: {d_f: [9, 17]}").size(),
              "finger: {d_f: [9, 17], mount: flat}\ngripper: {hand: {height: 75, mass: 800}}");
  test::write_text(d / "flat.yaml", job);
  const auto flat = test::run_fingerforge("design " + q(d / "flat.yaml") + " --no-report --threads 2 --out " + q(d / "f"));
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  const json g = json::parse(test::read_text(d / "f" / "fingers" / "robot" / "grasps.json"));
  EXPECT_EQ(g["hand"]["name"], "flat_hand");
  EXPECT_NEAR(mat(g["hand"]["T_hand_tcp"])(2, 3), 0.075 + 0.045, 1e-15);
  EXPECT_EQ(g["hand"]["joint_upper_m"].get<double>(), 0.04);  // physical's 80 mm stroke, halved
  EXPECT_NE(test::read_text(d / "f" / "fingers" / "robot" / "hand.urdf").find("<mass value=\"0.8\"/>"), std::string::npos);
  // result.json's settings carry the hand keys that are away from their defaults.
  const json result = json::parse(test::read_text(d / "f" / "result.json"));
  EXPECT_EQ(result["settings"]["gripper"]["hand"]["height"].get<double>(), 75.0);
  EXPECT_FALSE(json::parse(test::read_text(d / "o" / "result.json"))["settings"]["gripper"].contains("hand"));
}

TEST_F(RobotGrasps, NoRobotAndNoFingersLeaveNoRobotFolder) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  const fs::path& d = dir_->path();
  fs::copy(d / "o", d / "again", fs::copy_options::recursive);
  const auto none = test::run_fingerforge("design " + q(d / "job.yaml") + " --no-report --threads 2 --no-robot --out " +
                                          q(d / "again"));
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_FALSE(fs::exists(d / "again" / "fingers" / "robot"));
  EXPECT_TRUE(fs::exists(d / "again" / "fingers" / "finger1.stl"));
  EXPECT_NE(none.err.find("removed the previous run's fingers/robot/ (this run does not write it)"), std::string::npos)
      << none.err;
  EXPECT_EQ(none.out.find("robot:"), std::string::npos) << none.out;
  fs::copy(d / "o", d / "nofingers", fs::copy_options::recursive);
  const auto nf = test::run_fingerforge("design " + q(d / "job.yaml") + " --no-report --threads 2 --no-fingers --out " +
                                        q(d / "nofingers"));
  ASSERT_EQ(nf.exit_code, 0) << nf.err;
  EXPECT_FALSE(fs::exists(d / "nofingers" / "fingers"));
  EXPECT_NE(nf.err.find("removed the previous run's fingers/ (this run does not write it)"), std::string::npos)
      << nf.err;
}

}  // namespace
}  // namespace fingerforge
