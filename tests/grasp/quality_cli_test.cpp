// `fingerforge quality FILE|-` (issue 3 item 5): the two Table 1 examples print the paper's
// values; the output keys; malformed input names the field and exits 2; the optional "hold"
// object adds F_req and Q_hold (SPEC §11.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/support.hpp"

namespace fingerforge::grasp {
namespace {

using json = nlohmann::ordered_json;
using fingerforge::test::run_fingerforge;
using fingerforge::test::TempDir;
using fingerforge::test::write_text;

const char* kObject1 = R"({"mu": 0.6, "contacts": [
  {"p": [-3, 5, 0], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]}, {"p": [0, -5, 0], "n": [0, 1, 0]}]})";

// Object 2 with the normals given at length 2 (they are normalised) and a box for Q_v and ε.
const char* kObject2 = R"({"mu": 0.6, "contacts": [
  {"p": [8.660254037844386, 5, 0], "n": [-1.7320508075688772, -1, 0]},
  {"p": [-8.660254037844386, 5, 0], "n": [1.7320508075688772, -1, 0]},
  {"p": [0, -10, 0], "n": [0, 2, 0]}],
  "bbox": [20, 20], "d_f_max": 33, "cone_edges": 8})";

struct CliRun {
  fingerforge::test::CommandResult result;
  json out;
};

CliRun quality(const std::string& input, const std::string& flags = "") {
  TempDir tmp("ff-quality");
  const auto path = tmp / "in.json";
  write_text(path, input);
  CliRun r;
  r.result = run_fingerforge("quality " + flags + " '" + path.string() + "'");
  if (r.result.exit_code == 0) r.out = json::parse(r.result.out);
  return r;
}

std::vector<std::string> keys(const json& j) {
  std::vector<std::string> k;
  for (const auto& item : j.items()) k.push_back(item.key());
  return k;
}

TEST(QualityCli, Table1Object1PrintsThePapersValues) {
  for (const char* flags : {"", "--lp clp", "--lp in-house"}) {
    const CliRun r = quality(kObject1, flags);
    ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
    EXPECT_EQ(r.result.err, "");
    const json& o = r.out;
    EXPECT_EQ(o["rank"], 6);
    EXPECT_EQ(o["force_closure"], true);
    EXPECT_NEAR(o["q_fc"].get<double>(), 0.75, 1e-12) << flags;
    EXPECT_NEAR(o["q_com"].get<double>(), 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(o["d"].get<double>(), 0.75 * 0.6 / std::sqrt(2.0), 1e-12);
    EXPECT_EQ(o["lp_status"], "optimal");
    // No box, no ρ: no Q_v, v_std or ε.
    EXPECT_EQ(keys(o), (std::vector<std::string>{"rank", "force_closure", "d", "q_fc", "q_com", "v", "lp_status"}));
  }
  // The printed text shows the paper's numbers as such.
  const CliRun r = quality(kObject1);
  EXPECT_NE(r.result.out.find("\"q_fc\": 0.75,"), std::string::npos) << r.result.out;
}

TEST(QualityCli, Table1Object2PrintsThePapersValuesAndAllKeys) {
  for (const char* flags : {"", "--lp clp"}) {
    const CliRun r = quality(kObject2, flags);
    ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
    const json& o = r.out;
    EXPECT_EQ(keys(o), (std::vector<std::string>{"rank", "force_closure", "d", "q_fc", "q_com", "q_v", "v", "v_std",
                                                 "epsilon", "lp_status"}));
    EXPECT_EQ(o["rank"], 6);
    EXPECT_EQ(o["force_closure"], true);
    EXPECT_NEAR(o["q_fc"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(o["q_com"].get<double>(), 1.0, 1e-12);
    EXPECT_GT(o["v"].get<double>(), 0.0);
    EXPECT_GT(o["v_std"].get<double>(), 0.0);
    EXPECT_NEAR(o["q_v"].get<double>(), std::min(1.0, o["v"].get<double>() / o["v_std"].get<double>()), 1e-12);
    EXPECT_GT(o["epsilon"].get<double>(), 0.0);
  }
}

TEST(QualityCli, OptionalKeysFollowTheInput) {
  // torque_scale alone: ε but no Q_v.
  const CliRun a = quality(R"({"mu": 0.6, "torque_scale": 10, "contacts": [
    {"p": [-3, 5, 0], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]}, {"p": [0, -5, 0], "n": [0, 1, 0]}]})");
  ASSERT_EQ(a.result.exit_code, 0) << a.result.err;
  EXPECT_TRUE(a.out.contains("epsilon"));
  EXPECT_FALSE(a.out.contains("q_v"));
  EXPECT_FALSE(a.out.contains("v_std"));
  // bbox without d_f_max: ε with ρ = R, still no Q_v.
  const CliRun b = quality(R"({"mu": 0.6, "bbox": [20, 20], "contacts": [
    {"p": [-3, 5, 0], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]}, {"p": [0, -5, 0], "n": [0, 1, 0]}]})");
  ASSERT_EQ(b.result.exit_code, 0) << b.result.err;
  EXPECT_TRUE(b.out.contains("epsilon"));
  EXPECT_FALSE(b.out.contains("q_v"));
  EXPECT_NEAR(b.out["epsilon"].get<double>(), a.out["epsilon"].get<double>(), 1e-12);  // ρ = 10 both
  // A rank-deficient set: reported, not an error.
  const CliRun c = quality(R"({"mu": 0.6, "bbox": [20, 20], "d_f_max": 33, "contacts": [
    {"p": [3, 5, 0], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]}, {"p": [0, -5, 0], "n": [0, 1, 0]}]})");
  ASSERT_EQ(c.result.exit_code, 0) << c.result.err;
  EXPECT_EQ(c.out["rank"], 5);
  EXPECT_EQ(c.out["force_closure"], false);
  EXPECT_EQ(c.out["epsilon"], 0.0);
  EXPECT_EQ(c.result.err, "");
}

struct BadInput {
  std::string json;
  std::string message;
};

TEST(QualityCli, MalformedInputNamesTheField) {
  const std::string ok_contacts =
      R"([{"p": [-3, 5, 0], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]}, {"p": [0, -5, 0], "n": [0, 1, 0]}])";
  const std::vector<BadInput> cases = {
      {R"({"mu": 0.6, "contacts": [{"p": [-3, 5, 0], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": "abc"},
           {"p": [0, -5, 0], "n": [0, 1, 0]}]})",
       R"(contacts[1].n: expected an array of 3 numbers, found "abc")"},
      {R"({"mu": 0.6, "contacts": [{"p": [-3, 5, 0], "n": [0, 0, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]},
           {"p": [0, -5, 0], "n": [0, 1, 0]}]})",
       "contacts[0].n: zero-length normal"},
      {R"({"mu": 0.6, "contacts": [{"p": [-3, 5], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]},
           {"p": [0, -5, 0], "n": [0, 1, 0]}]})",
       "contacts[0].p: expected an array of 3 numbers, found [-3,5]"},
      {R"({"mu": 0.6, "contacts": [{"p": [-3, 5, 0], "n": [0, -1, 0], "q": 1}, {"p": [3, 5, 0], "n": [0, -1, 0]},
           {"p": [0, -5, 0], "n": [0, 1, 0]}]})",
       "contacts[0]: unknown key \"q\""},
      {R"({"mu": 0.6, "contacts": [{"p": [-3, 5, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]},
           {"p": [0, -5, 0], "n": [0, 1, 0]}]})",
       "contacts[0].n: missing"},
      {R"({"mu": 0, "contacts": )" + ok_contacts + "}", "mu: expected a friction coefficient > 0, found 0"},
      {R"({"mu": -0.6, "contacts": )" + ok_contacts + "}", "mu: expected a friction coefficient > 0, found -0.6"},
      {R"({"mu": "high", "contacts": )" + ok_contacts + "}", "mu: expected a friction coefficient > 0, found \"high\""},
      {R"({"contacts": )" + ok_contacts + "}", "mu: missing"},
      {R"({"mu": 0.6, "contact": )" + ok_contacts + "}", "unknown key \"contact\""},
      {R"({"mu": 0.6, "contacts": [{"p": [-3, 5, 0], "n": [0, -1, 0]}]})", "contacts: expected an array of 3 or 4 contacts"},
      {R"({"mu": 0.6, "bbox": [20, -1], "contacts": )" + ok_contacts + "}", "bbox: expected an array of 2 positive numbers"},
      {R"({"mu": 0.6, "bbox": [20], "contacts": )" + ok_contacts + "}", "bbox: expected an array of 2 positive numbers"},
      {R"({"mu": 0.6, "d_f_max": 0, "contacts": )" + ok_contacts + "}", "d_f_max: expected a positive length"},
      {R"({"mu": 0.6, "cone_edges": 2.5, "contacts": )" + ok_contacts + "}", "cone_edges: expected an integer >= 3"},
      {R"({"mu": 0.6, "cone_edges": 2, "contacts": )" + ok_contacts + "}", "cone_edges: expected an integer >= 3"},
      {R"({"mu": 0.6, "torque_scale": null, "contacts": )" + ok_contacts + "}", "torque_scale: expected a positive length"},
      {R"([1, 2, 3])", "expected a JSON object"},
      {R"({"mu": 0.6, "contacts": [)", "invalid JSON"},
  };
  for (const auto& c : cases) {
    const CliRun r = quality(c.json);
    EXPECT_EQ(r.result.exit_code, 2) << c.json;
    EXPECT_EQ(r.result.out, "") << c.json;
    EXPECT_NE(r.result.err.find("fingerforge: error: "), std::string::npos) << r.result.err;
    EXPECT_NE(r.result.err.find(c.message), std::string::npos) << "expected: " << c.message << "\n got: " << r.result.err;
  }
}

// A box 40 mm wide squeezed across x by finger 1 at (−20, 0, 0) and finger 2's tips at
// (20, ±12.5, 0) (tests/grasp/hold_test.cpp derives F_req = W/(2µ) for it at m = 8).
const char* kBoxContacts = R"("contacts": [{"p": [-20, 0, 0], "n": [1, 0, 0]},
  {"p": [20, 12.5, 0], "n": [-1, 0, 0]}, {"p": [20, -12.5, 0], "n": [-1, 0, 0]}])";

TEST(QualityCli, HoldReportsTheLeastGripForce) {
  for (const char* flags : {"", "--lp clp"}) {
    // 200 g, no load, µ = 0.5: F_req = 1.962 / (2 · 0.5) · … = 1.962 N; Q_hold = 1 − 1.962/70.
    const CliRun r = quality(std::string(R"({"mu": 0.5, )") + kBoxContacts + R"(, "hold": {"mass": 200, "load": 0}})", flags);
    ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
    EXPECT_EQ(keys(r.out), (std::vector<std::string>{"rank", "force_closure", "d", "q_fc", "q_com", "v", "lp_status", "hold"}));
    const json& h = r.out["hold"];
    EXPECT_EQ(keys(h), (std::vector<std::string>{"status", "f_req", "q_hold", "forces", "load_point"}));
    EXPECT_EQ(h["status"], "optimal");
    EXPECT_NEAR(h["f_req"].get<double>(), 1.962, 1e-12) << flags;
    EXPECT_NEAR(h["q_hold"].get<double>(), 1 - 1.962 / 70, 1e-12);
    ASSERT_EQ(h["forces"].size(), 3u);
    EXPECT_NEAR(h["forces"][0][0].get<double>(), 1.962, 1e-9);  // finger 1 pushes with F along +x
    EXPECT_NEAR(h["forces"][0][2].get<double>(), 0.981, 1e-9);  // and carries half the weight
    EXPECT_EQ(h["load_point"], json::parse("[0.0, 0.0, 0.0]"));
  }
  // The load at the farthest of the given points (here (0, 40, 0), 27.5 mm beside the triangle),
  // a grip force of 20 N, m = 4: its moment about the gripping axis needs more than the
  // moment-free (W + L)/(2µ).
  const CliRun r = quality(std::string(R"({"mu": 0.6, "cone_edges": 4, )") + kBoxContacts +
                           R"(, "hold": {"mass": 200, "load": 1, "grip_force": 20, "fingers": [1, 2, 2], "x_g": [2, 0, 0],
                                 "points": [[0, 0, 5], [10, 10, 0], [0, 40, 0], [0, -39, 0]]}})");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  const json& h = r.out["hold"];
  EXPECT_EQ(h["load_point"], json::parse("[0.0, 40.0, 0.0]"));
  EXPECT_EQ(h["status"], "optimal");
  const double f = h["f_req"].get<double>();
  EXPECT_GT(f, (1.962 + 1) / 2 / 0.6);
  EXPECT_NEAR(h["q_hold"].get<double>(), std::clamp(1 - f / 20, 0.0, 1.0), 1e-12);
  // An explicit load point wins over the points; torsion lowers F_req.
  const CliRun t = quality(std::string(R"({"mu": 0.6, "cone_edges": 4, )") + kBoxContacts +
                           R"(, "hold": {"mass": 200, "load": 1, "load_point": [0, 40, 0], "torsion": 2, "points": [[0, 0, 0]]}})");
  ASSERT_EQ(t.result.exit_code, 0) << t.result.err;
  EXPECT_EQ(t.out["hold"]["load_point"], json::parse("[0.0, 40.0, 0.0]"));
  EXPECT_LT(t.out["hold"]["f_req"].get<double>(), f);
  // One finger touches everything: infeasible, f_req null.
  const CliRun one = quality(std::string(R"({"mu": 0.6, )") + kBoxContacts + R"(, "hold": {"mass": 100, "fingers": [1, 1, 1]}})");
  ASSERT_EQ(one.result.exit_code, 0) << one.result.err;
  EXPECT_EQ(one.out["hold"]["status"], "infeasible");
  EXPECT_TRUE(one.out["hold"]["f_req"].is_null());
  EXPECT_EQ(one.out["hold"]["q_hold"], 0.0);
}

// "tip_stiffness" adds the close's split (hold_after_close). Finger 2's near tip at x = 20.05,
// its far tip at 20 (δ = 0.05 mm). The balances about x and y give finger 2's tips Z = W/4.0025
// upwards each and finger 1's 2.0025 Z, so the free split needs F = 2.0025 Z/µ (finger 1's
// friction), and the far tip, bearing (F − kδ)/2 ≥ Z/µ, needs F = 2Z/µ + kδ: at k = 10 N/mm
// and at 1000 N/mm alike, since the near tip alone cannot balance the weight's moment about x.
TEST(QualityCli, HoldWithATipStiffnessReportsTheClosesSplit) {
  const double w = 0.2 * 9.81, z = w / 4.0025, mu = 0.5;
  const char* contacts = R"("contacts": [{"p": [-20, 0, 0], "n": [1, 0, 0]},
    {"p": [20.05, 12.5, 0], "n": [-1, 0, 0]}, {"p": [20, -12.5, 0], "n": [-1, 0, 0]}])";
  for (const char* flags : {"", "--lp clp"}) {
    for (const double k : {10.0, 1000.0}) {
      const double expect = 2 * z / mu + k * 0.05;
      const CliRun r = quality(std::string(R"({"mu": 0.5, )") + contacts +
                                   R"(, "hold": {"mass": 200, "load": 0, "tip_stiffness": )" + std::to_string(k) + "}}",
                               flags);
      ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
      const json& c = r.out["hold"]["close"];
      EXPECT_EQ(keys(c), (std::vector<std::string>{"status", "f_req", "q_hold", "forces", "tip_gap_mm", "far_tip_bears"}));
      EXPECT_EQ(c["status"], "optimal");
      EXPECT_NEAR(c["f_req"].get<double>(), expect, 1e-9 * expect) << k << " " << flags;
      EXPECT_NEAR(c["tip_gap_mm"][1].get<double>(), 0.05, 1e-12);
      EXPECT_EQ(c["tip_gap_mm"][0].get<double>(), 0.0);
      EXPECT_EQ(c["far_tip_bears"], json::parse("[true, true]"));
      EXPECT_NEAR(r.out["hold"]["f_req"].get<double>(), 2.0025 * z / mu, 1e-9);  // the free split, as before
    }
  }
  const CliRun none = quality(std::string(R"({"mu": 0.5, )") + contacts + R"(, "hold": {"mass": 200}})");
  EXPECT_FALSE(none.out["hold"].contains("close"));
}

TEST(QualityCli, MalformedHoldNamesTheKey) {
  const std::string head = std::string(R"({"mu": 0.6, )") + kBoxContacts + R"(, "hold": )";
  const std::vector<BadInput> cases = {
      {head + "5}", "hold: expected an object"},
      {head + R"({"load": 5}})", "hold.mass: missing"},
      {head + R"({"mass": -1}})", "hold.mass: expected a mass >= 0 (g), found -1"},
      {head + R"({"mass": 100, "weight": 1}})", "hold: unknown key \"weight\""},
      {head + R"({"mass": 100, "gravity": "g"}})", "hold.gravity: expected an acceleration >= 0"},
      {head + R"({"mass": 100, "load": -5}})", "hold.load: expected a force >= 0 (N), found -5"},
      {head + R"({"mass": 100, "grip_force": 0}})", "hold.grip_force: expected a force > 0 (N), found 0"},
      {head + R"({"mass": 100, "torsion": -1}})", "hold.torsion: expected a torsional friction length >= 0"},
      {head + R"({"mass": 100, "tip_stiffness": 0}})", "hold.tip_stiffness: expected a tip stiffness > 0 (N/mm), found 0"},
      {head + R"({"mass": 100, "fingers": [1, 3, 2]}})", "hold.fingers: expected an array of 3 fingers (one per contact), each 1 or 2"},
      {head + R"({"mass": 100, "fingers": [1, 2]}})", "hold.fingers: expected an array of 3 fingers"},
      {head + R"({"mass": 100, "fingers": [2, 2, 2]}})", "hold.x_g: missing, and finger 1's contact normals give no direction"},
      {head + R"({"mass": 100, "x_g": [0, 0, 0]}})", "hold.x_g: zero-length vector"},
      {head + R"({"mass": 100, "x_g": [1, 0]}})", "hold.x_g: expected an array of 3 numbers"},
      {head + R"({"mass": 100, "load_point": "far"}})", "hold.load_point: expected an array of 3 numbers"},
      {head + R"({"mass": 100, "points": [[0, 0, 0], [1, 2]]}})", "hold.points[1]: expected an array of 3 numbers"},
      {head + R"({"mass": 100, "points": 3}})", "hold.points: expected an array of points"},
  };
  for (const auto& c : cases) {
    const CliRun r = quality(c.json);
    EXPECT_EQ(r.result.exit_code, 2) << c.json;
    EXPECT_EQ(r.result.out, "") << c.json;
    EXPECT_NE(r.result.err.find(c.message), std::string::npos) << "expected: " << c.message << "\n got: " << r.result.err;
  }
}

TEST(QualityCli, FourContactsOfATwoPlusTwoFinger) {
  // Issue 17 §1: four contacts 90° apart on a circle of radius 10, normals to the centre: d* =
  // µ/√2, Q_fc = 1, Q_com = 1 (docs/quality.md "Four contacts"), on both solvers, with ε.
  const char* circle = R"({"mu": 0.6, "bbox": [20, 20], "d_f_max": 20, "contacts": [
    {"p": [10, 0, 0], "n": [-1, 0, 0]}, {"p": [0, 10, 0], "n": [0, -1, 0]},
    {"p": [-10, 0, 0], "n": [1, 0, 0]}, {"p": [0, -10, 0], "n": [0, 1, 0]}]})";
  for (const char* flags : {"", "--lp clp"}) {
    const CliRun r = quality(circle, flags);
    ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
    EXPECT_EQ(keys(r.out), (std::vector<std::string>{"rank", "force_closure", "d", "q_fc", "q_com", "q_v", "v", "v_std",
                                                     "epsilon", "lp_status"}));
    EXPECT_EQ(r.out["rank"], 6);
    EXPECT_EQ(r.out["force_closure"], true);
    EXPECT_NEAR(r.out["d"].get<double>(), 0.6 / std::sqrt(2.0), 1e-12) << flags;
    EXPECT_NEAR(r.out["q_fc"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(r.out["q_com"].get<double>(), 1.0, 1e-12);
    EXPECT_GT(r.out["epsilon"].get<double>(), 0.0);
  }
  // A 2 + 2 box grasp, 200 g, no load, µ = 0.5, fingers {1, 1, 2, 2} by default: the weight is
  // carried by friction at both fingers, F_req = W/(2µ) = 1.962 N, as with three contacts.
  const char* box = R"({"mu": 0.5, "contacts": [
    {"p": [-20, 5, 0], "n": [1, 0, 0]}, {"p": [-20, -5, 0], "n": [1, 0, 0]},
    {"p": [20, 5, 0], "n": [-1, 0, 0]}, {"p": [20, -5, 0], "n": [-1, 0, 0]}], "hold": {"mass": 200, "load": 0}})";
  for (const char* flags : {"", "--lp clp"}) {
    const CliRun r = quality(box, flags);
    ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
    EXPECT_EQ(r.out["force_closure"], true);
    EXPECT_NEAR(r.out["hold"]["f_req"].get<double>(), 1.962, 1e-9) << flags;
    EXPECT_EQ(r.out["hold"]["forces"].size(), 4u);
  }
  // The load point: the farthest of the points from the hull of the four contacts, (0, 30, 0)
  // (25 mm beyond the side y = 5; (22, 0) is 2 mm beyond x = 20).
  const CliRun p = quality(R"({"mu": 0.5, "contacts": [
    {"p": [-20, 5, 0], "n": [1, 0, 0]}, {"p": [-20, -5, 0], "n": [1, 0, 0]},
    {"p": [20, 5, 0], "n": [-1, 0, 0]}, {"p": [20, -5, 0], "n": [-1, 0, 0]}],
    "hold": {"mass": 200, "points": [[0, 0, 0], [22, 0, 0], [0, 30, 0]]}})");
  ASSERT_EQ(p.result.exit_code, 0) << p.result.err;
  EXPECT_EQ(p.out["hold"]["load_point"], json::parse("[0.0, 30.0, 0.0]"));
  const CliRun five = quality(R"({"mu": 0.5, "contacts": [{"p": [1, 0, 0], "n": [1, 0, 0]}, {"p": [2, 0, 0], "n": [1, 0, 0]},
    {"p": [3, 0, 0], "n": [1, 0, 0]}, {"p": [4, 0, 0], "n": [1, 0, 0]}, {"p": [5, 0, 0], "n": [1, 0, 0]}]})");
  EXPECT_EQ(five.result.exit_code, 2);
  EXPECT_NE(five.result.err.find("contacts: expected an array of 3 or 4 contacts"), std::string::npos);
}

TEST(QualityCli, FileErrorsAndStdin) {
  const auto missing = run_fingerforge("quality /nonexistent/in.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/in.json: no such file"), std::string::npos) << missing.err;
  // "-" reads standard input (empty here: run_fingerforge gives /dev/null).
  const auto empty = run_fingerforge("quality -");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("<stdin>: invalid JSON"), std::string::npos) << empty.err;
  // An unknown solver is refused by the command line.
  const auto bad_lp = run_fingerforge("quality --lp glpk -");
  EXPECT_NE(bad_lp.exit_code, 0);
}

}  // namespace
}  // namespace fingerforge::grasp
