// fingerforge design end to end: reuse when a part is added, resume after kill -9,
// identical results on 1 and 2 threads, the demo job, and a job over corpus parts.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/store/store.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string results_of(const fs::path& out) { return test::run_results(out); }

void write_parts(const fs::path& dir) {
  fs::create_directories(dir);
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(40, 25, 200), 0, 20), dir / "ellipse.stl");
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15), dir / "rect.stl");
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(30, 30, 300), 0, 12), dir / "disc.stl");
}

std::string job_text(const std::vector<std::string>& names, const std::string& extra = "") {
  std::string s = extra + "finger: {d_f: [5, 11, 17, 25]}\nparts:\n";
  for (const std::string& n : names) s += "  - {name: " + n + ", file: parts/" + n + ".stl, mass: 100}\n";
  return s;
}

TEST(DesignRun, AddingAPartComputesOnlyThatPart) {
  test::TempDir dir("ff-design");
  write_parts(dir.path() / "parts");
  test::write_text(dir / "two.yaml", job_text({"ellipse", "rect"}));
  test::write_text(dir / "three.yaml", job_text({"ellipse", "rect", "disc"}));
  DesignRunOptions opt;
  opt.out_dir = dir / "out2";
  opt.db = dir / "shared.db";
  const DesignRun a = run_design(read_job(dir / "two.yaml"), opt);
  const std::uint64_t per_part = 4 * 63 * 21;
  EXPECT_EQ(a.computed_rows, 2 * per_part);
  EXPECT_EQ(a.reused_rows, 0u);
  opt.out_dir = dir / "out3";
  const DesignRun b = run_design(read_job(dir / "three.yaml"), opt);
  EXPECT_EQ(b.computed_rows, per_part);
  EXPECT_EQ(b.reused_rows, 2 * per_part);
  // The reused parts' results are those computed before: their feasible outcomes, and every
  // pose's check (the design runs keep these in the store only) is the in-memory search's.
  const SearchResult mem = run_search(a.parts, a.job);
  for (std::size_t p = 0; p < 2; ++p) {
    for (std::size_t d = 0; d < 4; ++d) {
      const std::vector<Check> checks = pose_checks(b, p, d);
      for (std::size_t k = 0; k < a.result.grid.size(); ++k) {
        ASSERT_EQ(checks[k], mem.outcomes.check(p, d, k));
        ASSERT_EQ(a.result.outcomes.feasible(p, d, k), checks[k] == Check::feasible);
        ASSERT_EQ(b.result.outcomes.feasible(p, d, k), checks[k] == Check::feasible);
        if (checks[k] != Check::feasible) continue;
        ASSERT_EQ(a.result.outcomes.at(p, d, k).m.q_net, b.result.outcomes.at(p, d, k).m.q_net);
        ASSERT_EQ(mem.outcomes.at(p, d, k).m.q_net, b.result.outcomes.at(p, d, k).m.q_net);
      }
    }
  }
  // A changed setting that rows depend on is not reused.
  test::write_text(dir / "seed.yaml", job_text({"ellipse"}, "quality: {seed: 7}\n"));
  opt.out_dir = dir / "outs";
  const DesignRun c = run_design(read_job(dir / "seed.yaml"), opt);
  EXPECT_EQ(c.computed_rows, per_part);
}

// A design run's outcome table keeps no byte per pose (issue 16): pose_checks() reads each pose's
// check from the store, and gives what a run that kept them in memory (keep_pose_checks, the
// Python package's temporary store) holds. Without its store it is an error naming the store.
TEST(DesignRun, PoseChecksFromTheStoreAreThoseKeptInMemory) {
  test::TempDir dir("ff-design");
  write_parts(dir.path() / "parts");
  test::write_text(dir / "job.yaml", job_text({"ellipse", "rect"}));
  DesignRunOptions opt;
  opt.out_dir = dir / "lean";
  const DesignRun lean = run_design(read_job(dir / "job.yaml"), opt);
  opt.out_dir = dir / "kept";
  opt.keep_pose_checks = true;
  const DesignRun kept = run_design(read_job(dir / "job.yaml"), opt);
  EXPECT_FALSE(lean.result.outcomes.has_pose_checks());
  ASSERT_TRUE(kept.result.outcomes.has_pose_checks());
  std::size_t rejected = 0;
  for (std::size_t p = 0; p < 2; ++p) {
    for (std::size_t d = 0; d < 4; ++d) {
      const std::vector<Check> a = pose_checks(lean, p, d), b = pose_checks(kept, p, d);
      ASSERT_EQ(a, b) << p << " " << d;
      RejectionCounts tally{};
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(b[k], kept.result.outcomes.check(p, d, k));
        if (a[k] != Check::feasible) ++at(tally, a[k]);
      }
      EXPECT_EQ(lean.result.outcomes.rejected(p, d), tally);
      EXPECT_EQ(kept.result.outcomes.rejected(p, d), tally);
      for (const std::size_t n : tally) rejected += n;
    }
  }
  EXPECT_GT(rejected, 0u);
  fs::remove(lean.db_path);
  try {
    (void)pose_checks(lean, 0, 0);
    FAIL() << "no store, no checks";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(lean.db_path.string()), std::string::npos) << e.what();
  }
}

TEST(DesignRun, SameResultsOnOneAndTwoThreads) {
  test::TempDir dir("ff-design");
  write_parts(dir.path() / "parts");
  test::write_text(dir / "job.yaml", job_text({"ellipse", "rect", "disc"}));
  const auto r1 = test::run_fingerforge("design '" + (dir / "job.yaml").string() + "' --threads 1 --out '" +
                                        (dir / "o1").string() + "'");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const auto r2 = test::run_fingerforge("design '" + (dir / "job.yaml").string() + "' --threads 2 --out '" +
                                        (dir / "o2").string() + "'");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(results_of(dir / "o1"), results_of(dir / "o2"));
  EXPECT_NE(r1.out.find("chosen design: d_f = "), std::string::npos) << r1.out;
}

TEST(DesignRun, ResumesAfterKill9WithIdenticalResults) {
  test::TempDir dir("ff-design");
  write_parts(dir.path() / "parts");
  // A finer grid, so that the run lasts long enough to be killed in the middle.
  test::write_text(dir / "job.yaml",
                   job_text({"ellipse", "rect", "disc"}, "grasp_space: {theta: {from: 0, to: 6.28, step: 0.005}}\n"));
  const std::string exe = std::getenv("FINGERFORGE_EXE") ? std::getenv("FINGERFORGE_EXE") : FINGERFORGE_EXE_DEFAULT;
  const fs::path killed = dir / "killed";
  bool killed_mid_run = false;
  for (int attempt = 0; attempt < 3 && !killed_mid_run; ++attempt) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      freopen("/dev/null", "w", stdout);
      freopen("/dev/null", "w", stderr);
      execl(exe.c_str(), exe.c_str(), "design", (dir / "job.yaml").c_str(), "--out", killed.c_str(), "--threads", "2",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    // Kill once some rows are stored but not all.
    const auto t0 = std::chrono::steady_clock::now();
    bool stored_some = false;
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (fs::exists(killed / "fingerforge.db")) {
        try {
          auto db = store::ResultsStore::open(killed / "fingerforge.db");
          std::size_t rows = 0;
          for (std::int64_t id = 1; id <= 3; ++id) rows += db->row_count(id);
          if (rows > 0) {
            stored_some = true;
            break;
          }
        } catch (...) {
        }
      }
      int st = 0;
      if (waitpid(pid, &st, WNOHANG) == pid) break;  // finished before we could kill it
    }
    kill(pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
    killed_mid_run = stored_some && WIFSIGNALED(st) && !fs::exists(killed / "result.json");
  }
  ASSERT_TRUE(killed_mid_run) << "could not kill the run in the middle";
  {
    auto db = store::ResultsStore::open(killed / "fingerforge.db");
    EXPECT_TRUE(db->integrity_ok());
  }
  const auto resumed = test::run_fingerforge("design '" + (dir / "job.yaml").string() + "' --out '" +
                                             killed.string() + "'");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("reused"), std::string::npos);
  const auto fresh = test::run_fingerforge("design '" + (dir / "job.yaml").string() + "' --out '" +
                                           (dir / "fresh").string() + "'");
  ASSERT_EQ(fresh.exit_code, 0) << fresh.err;
  EXPECT_EQ(results_of(killed), results_of(dir / "fresh"));
}

// fingerforge bench (issue 16): every stage of the design run, the fingers and the report among
// them, timed; --no-report and --no-fingers leave theirs out (null). The stages lie inside the
// wall time (the fingers beside the report), and the search's poses are the job's.
TEST(BenchCli, TimesEveryStageWithTheFingersAndTheReport) {
  test::TempDir dir("ff-bench");
  write_parts(dir.path() / "parts");
  test::write_text(dir / "job.yaml", job_text({"rect"}));
  const auto r = test::run_fingerforge("bench '" + (dir / "job.yaml").string() + "' --json --threads 2 --work '" +
                                       (dir / "w").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json b = json::parse(r.out);
  for (const char* k : {"load_s", "search_s", "store_s", "store_writer_s", "output_s", "total_s", "fingers_s",
                        "report_s", "wall_s", "search_alone_1_s", "search_alone_s", "search_alone_speedup"}) {
    ASSERT_TRUE(b.at(k).is_number()) << k << ": " << r.out;
    EXPECT_GT(b.at(k).get<double>(), 0.0) << k;
  }
  // The fingers are written beside the report's figures (the report waits for them before
  // its page), so the wall holds the stages and the longer of the two.
  EXPECT_GE(b.at("wall_s").get<double>(),
            b.at("total_s").get<double>() + std::max(b.at("fingers_s").get<double>(), b.at("report_s").get<double>()));
  EXPECT_GE(b.at("report_s").get<double>(), b.at("fingers_s").get<double>());
  EXPECT_GT(b.at("poses").get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir / "w" / "base" / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "w" / "base" / "fingers"));
  const auto bare = test::run_fingerforge("bench '" + (dir / "job.yaml").string() + "' --json --no-report --no-fingers");
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  const json c = json::parse(bare.out);
  EXPECT_TRUE(c.at("fingers_s").is_null());
  EXPECT_TRUE(c.at("report_s").is_null());
  EXPECT_EQ(c.at("poses"), b.at("poses"));
}

// fingerforge bench --optimiser (issue 17 §4): the job's space as the grid and by NLopt, fresh:
// both choices, the designs each evaluated and the ratios. On a space the budget covers, NLopt
// evaluates designs of the grid only (on the steps) and cannot choose a better one.
TEST(BenchCli, TheOptimiserAgainstTheGridOnTheJobsSpace) {
  test::TempDir dir("ff-bench");
  write_parts(dir.path() / "parts");
  test::write_text(dir / "job.yaml", "finger: {d_f: {from: 5, to: 29, step: 2}, offset: [-2, 0, 2]}\n"
                                     "optimiser: {max_evaluations: 12}\nparts:\n"
                                     "  - {name: rect, file: parts/rect.stl, mass: 100}\n");
  const auto r = test::run_fingerforge("bench '" + (dir / "job.yaml").string() + "' --optimiser --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json o = json::parse(r.out).at("optimiser");
  EXPECT_EQ(o.at("grid_designs"), 39);
  EXPECT_EQ(o.at("max_evaluations"), 12);
  EXPECT_EQ(o.at("algorithm"), "direct_l");
  const auto n = o.at("nlopt_designs").get<std::size_t>();
  EXPECT_GT(n, 3u);
  EXPECT_LE(n, 12u);
  EXPECT_DOUBLE_EQ(o.at("evaluation_ratio").get<double>(), static_cast<double>(n) / 39.0);
  ASSERT_TRUE(o.at("grid_fs").is_number()) << r.out;
  if (o.at("nlopt_fs").is_number()) {
    EXPECT_LE(o.at("nlopt_fs").get<double>(), o.at("grid_fs").get<double>());
    EXPECT_DOUBLE_EQ(o.at("fs_ratio").get<double>(), o.at("nlopt_fs").get<double>() / o.at("grid_fs").get<double>());
  }
  EXPECT_GT(o.at("grid_wall_s").get<double>(), 0.0);
  EXPECT_GT(o.at("nlopt_wall_s").get<double>(), 0.0);
  // A job whose space has nothing to search is refused by name.
  test::write_text(dir / "one.yaml", "finger: {d_f: [21]}\nparts:\n  - {name: rect, file: parts/rect.stl, mass: 100}\n");
  const auto bad = test::run_fingerforge("bench '" + (dir / "one.yaml").string() + "' --optimiser");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("optimiser.method: nlopt searches the parameters"), std::string::npos) << bad.err;
}

TEST(DesignCli, PrintDefaultsIsAValidJob) {
  const auto r = test::run_fingerforge("design --print-defaults");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("contact_tolerance: 0.1"), std::string::npos);
  EXPECT_NO_THROW((void)parse_job(r.out, "defaults", "/"));
}

TEST(DesignCli, BadJobIsAClearErrorAndExit2) {
  test::TempDir dir("ff-design");
  test::write_text(dir / "job.yaml", "parts:\n  - {name: a, file: nope.stl, mass: heavy}\n");
  auto r = test::run_fingerforge("design '" + (dir / "job.yaml").string() + "' --out '" + (dir / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("job.yaml:2: parts[0].mass: expected a number (g), found 'heavy'"), std::string::npos) << r.err;
  test::write_text(dir / "job.yaml", "parts:\n  - {name: a, file: nope.stl, mass: 10}\n");
  r = test::run_fingerforge("design '" + (dir / "job.yaml").string() + "' --out '" + (dir / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.stl: no such file"), std::string::npos) << r.err;
  // An output path below a regular file.
  test::write_text(dir / "file", "x");
  write_parts(dir.path() / "parts");
  test::write_text(dir / "ok.yaml", job_text({"rect"}));
  r = test::run_fingerforge("design '" + (dir / "ok.yaml").string() + "' --out '" + (dir / "file" / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists and is not a folder"), std::string::npos) << r.err;
  // A contact depth outside the part's height.
  test::write_text(dir / "deep.yaml", "grasp_space: {depth: 40}\n" + job_text({"rect"}));
  r = test::run_fingerforge("design '" + (dir / "deep.yaml").string() + "' --out '" + (dir / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("grasp_space.depth: 40 mm is not inside part 'rect', which is 15 mm tall"), std::string::npos)
      << r.err;
}

TEST(DemoCli, DemoJobRunsEndToEnd) {
  test::TempDir dir("ff-demo");
  const auto r = test::run_fingerforge("demo --out '" + dir.path().string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("demo result: the fingertip with d_f = "), std::string::npos) << r.out;
  const json j = json::parse(test::read_text(dir / "result.json"));
  ASSERT_EQ(j["parts"].size(), 5u);
  ASSERT_EQ(j["designs"].size(), 15u);
  ASSERT_FALSE(j["chosen"].is_null());
  for (const auto& d : j["designs"]) {
    for (const auto& p : d["parts"]) {
      EXPECT_TRUE(p["feasible_count"].is_number_integer());
      std::size_t total = p["feasible_count"].get<std::size_t>();
      // The default method's checks: the finger collision in place of the paper's check 3, and
      // the hold check after force closure.
      ASSERT_EQ(p["rejected"].size(), 6u);
      for (const char* k : {"no_contact", "contact_feasibility", "finger_collision", "stroke", "force_closure", "hold"}) {
        total += p["rejected"][k].get<std::size_t>();
      }
      EXPECT_EQ(total, 63u * 21u);
      if (!p["best"].is_null()) {
        EXPECT_EQ(p["best"]["contacts"].size(), 3u);
        EXPECT_TRUE(p["best"]["epsilon"].is_number());
        const double n = std::hypot(p["best"]["contacts"][0]["n"][0].get<double>(),
                                    p["best"]["contacts"][0]["n"][1].get<double>(),
                                    p["best"]["contacts"][0]["n"][2].get<double>());
        EXPECT_NEAR(n, 1.0, 1e-12);
      }
    }
  }
  // The chosen design is the best FS among the feasible designs.
  double best = -1;
  for (const auto& d : j["designs"]) {
    if (d["feasible_for_set"].get<bool>()) best = std::max(best, d["fs"].get<double>());
  }
  EXPECT_DOUBLE_EQ(j["chosen"]["fs"].get<double>(), best);
  for (const char* csv : {"feasible_counts.csv", "best_worst.csv", "fingertip_scores.csv", "chosen_grasps.csv",
                          "epsilon_comparison.csv"}) {
    EXPECT_TRUE(fs::file_size(dir / csv) > 40) << csv;
  }
}

TEST(DesignCli, JobOverThreeCorpusParts) {
  const auto corpus = test::corpus_dir();
  if (!corpus) GTEST_SKIP() << "../shared/data/objects is not present: corpus job skipped";
  test::TempDir dir("ff-corpus");
  std::ostringstream job;
  job << "finger: {d_f: [7, 15, 25]}\n"
      << test::corpus_parts_yaml(*corpus, {{"block", "ycb-kwonathan-ycb_urdfs/036_wood_block.stl", "units: m, mass: 400"},
                                           {"can", "ycb-eleramp-pybullet-object-models/YcbTomatoSoupCan.obj",
                                            "units: m, mass: 350"},
                                           {"nut", "debian-occt-misc/Pump_Nut.step", "up: +y, mass: 190"}});
  test::write_text(dir / "job.yaml", job.str());
  const auto r = test::run_fingerforge("design '" + (dir / "job.yaml").string() + "' --out '" + dir.path().string() + "'");
  // Either a chosen design (status 0) or the reason there is none (status 3): the 104 mm
  // block is wider than the default Franka stroke.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  const json j = json::parse(test::read_text(dir / "result.json"));
  ASSERT_EQ(j["parts"].size(), 3u);
  EXPECT_NEAR(j["parts"][0]["bbox"]["extents"][2].get<double>(), 206, 2);
  EXPECT_EQ(j["chosen"].is_null(), r.exit_code == 3);
  EXPECT_TRUE(!j["chosen"].is_null() || j["why_none"].is_string());
}

}  // namespace
}  // namespace fingerforge
