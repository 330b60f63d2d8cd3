// Issue 13: `method: paper` keeps SPEC §§1–9 exactly — the result tables fingerforge gave
// before the key existed — and `method: physical` (the default) runs the demo and corpus jobs
// with the finger collision of SPEC §11.2.
//
// The checksums below were taken with the fingerforge of 69237a6 (before `method`) on the
// same jobs: FNV-1a 64 of each CSV table, and of result.json's tables (designs, chosen,
// comparison, sensitivity, grid) dumped compactly. Three things are left out of the JSON on
// purpose: the provenance and settings blocks (the settings now name the method), the
// `why_infeasible` / `why_none` texts, which name the decisive check since issue 13 (they
// used to name the most common rejection), and the best and worst grasps' `q_r_variants`
// (issue 15: Q_r with and without SPEC §11.4's contact check; their `q_r` is kept).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fingerforge/core/random_stream.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string hex(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

// The checksums of a run's tables, as "name=hex" lines.
std::string table_checksums(const fs::path& out) {
  json j = json::parse(test::read_text(out / "result.json"));
  json t;
  for (const char* k : {"designs", "chosen", "comparison", "sensitivity", "grid"}) t[k] = j[k];
  for (auto& d : t["designs"]) {
    d.erase("why_infeasible");
    for (auto& p : d["parts"]) {
      for (const char* g : {"best", "worst"}) {
        if (p[g].is_object()) p[g].erase("q_r_variants");
      }
    }
  }
  std::string s = "result.json=" + hex(fnv1a64(t.dump())) + "\n";
  for (const char* csv : {"feasible_counts.csv", "best_worst.csv", "fingertip_scores.csv", "chosen_grasps.csv",
                          "epsilon_comparison.csv"}) {
    s += std::string(csv) + "=" + hex(fnv1a64(test::read_text(out / csv))) + "\n";
  }
  return s;
}

std::size_t rejections(const json& result, const char* check) {
  std::size_t n = 0;
  for (const auto& d : result["designs"]) {
    for (const auto& p : d["parts"]) n += p["rejected"].value(check, std::size_t{0});
  }
  return n;
}

const char* kDemoPaperTables = R"(result.json=191cd6e4e5885026
feasible_counts.csv=387845913efe2934
best_worst.csv=a2db086c83276059
fingertip_scores.csv=33c05542e07115ef
chosen_grasps.csv=609b58d8d2d22eef
epsilon_comparison.csv=9a1f213411f4f30a
)";

const char* kCorpusPaperTables = R"(result.json=8469d5e2532456b0
feasible_counts.csv=756dd31149bab765
best_worst.csv=b5ed661a56d6ebbc
fingertip_scores.csv=29c38a1875a01277
chosen_grasps.csv=af59a8b280383500
epsilon_comparison.csv=039e3954b0e84625
)";

// The demo under the default method, then its job under `method: paper`.
TEST(Method, DemoJobPaperTablesAreTheOldOnesAndPhysicalRejectsByFingerCollision) {
  test::TempDir dir("ff-method");
  auto r = test::run_fingerforge("demo --out '" + dir.path().string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json physical = json::parse(test::read_text(dir / "result.json"));
  EXPECT_EQ(physical["settings"]["method"], "physical");
  EXPECT_GT(rejections(physical, "finger_collision"), 0u);
  EXPECT_EQ(physical["designs"][0]["parts"][0]["rejected"].count("base_collision"), 0u);
  // The report marks the poses this check rejected.
  const std::string html = test::read_text(dir / "report.html");
  EXPECT_NE(html.find("finger collision"), std::string::npos);

  // The demo job as the paper ran it: no gripper (so no stroke check), method paper.
  std::string demo = test::read_text(dir / "demo.yaml");
  const std::size_t g = demo.find("\ngripper:");
  ASSERT_NE(g, std::string::npos) << demo;
  demo.erase(g + 1, demo.find('\n', g + 1) - g);
  test::write_text(dir / "paper.yaml", "method: paper\n" + demo);
  r = test::run_fingerforge("design '" + (dir / "paper.yaml").string() + "' --out '" + (dir / "paper").string() +
                            "' --no-report --no-fingers");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json paper = json::parse(test::read_text(dir / "paper" / "result.json"));
  EXPECT_EQ(paper["settings"]["method"], "paper");
  EXPECT_EQ(rejections(paper, "finger_collision"), 0u);
  EXPECT_EQ(table_checksums(dir / "paper"), kDemoPaperTables) << test::read_text(dir / "paper" / "feasible_counts.csv");
}

TEST(Method, CorpusJobPaperTablesAreTheOldOnes) {
  const auto corpus = test::corpus_dir();
  if (!corpus) GTEST_SKIP() << "../shared/data/objects is not present: corpus job skipped";
  test::TempDir dir("ff-method-corpus");
  std::ostringstream job;
  job << "finger: {d_f: [7, 15, 25]}\n"
      << test::corpus_parts_yaml(*corpus, {{"block", "ycb-kwonathan-ycb_urdfs/036_wood_block.stl", "units: m, mass: 400"},
                                           {"crank", "debian-occt-misc/CrankArm.step", "mass: 420"},
                                           {"nut", "debian-occt-misc/Pump_Nut.step", "up: +y, mass: 190"}});
  for (const char* method : {"paper", "physical"}) {
    test::write_text(dir / (std::string(method) + ".yaml"), "method: " + std::string(method) + "\n" + job.str());
    const fs::path out = dir / method;
    const auto r = test::run_fingerforge("design '" + (dir / (std::string(method) + ".yaml")).string() + "' --out '" +
                                         out.string() + "' --no-report --no-fingers");
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << method << "\n" << r.err;
    const json j = json::parse(test::read_text(out / "result.json"));
    EXPECT_EQ(j["settings"]["method"], method);
    if (std::string(method) == "paper") {
      EXPECT_EQ(table_checksums(out), kCorpusPaperTables) << test::read_text(out / "feasible_counts.csv");
    } else {
      EXPECT_GT(rejections(j, "finger_collision"), 0u);
    }
  }
}

}  // namespace
}  // namespace fingerforge
