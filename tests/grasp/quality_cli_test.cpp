// `fingerforge quality FILE|-` (issue 3 item 5): the two Table 1 examples print the paper's
// values; the output keys; malformed input names the field and exits 2.
#include <gtest/gtest.h>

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
      {R"({"mu": 0.6, "contacts": [{"p": [-3, 5, 0], "n": [0, -1, 0]}]})", "contacts: expected an array of 3 contacts"},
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
