// mpirun -n N fingerforge design (issue 19, docs/scaling.md): results, the store's rows and the
// tables byte for byte those of one process on 1, 2 and 3 ranks, for a grid and an optimiser;
// a rank killed with SIGKILL stops the run with an error instead of a hang, and the rerun on
// any number of ranks finishes with the same results, computing only what is missing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "fingerforge/part/readers.hpp"
#ifdef FINGERFORGE_HAVE_SIM
#include "fingerforge/cluster/trials.hpp"
#endif
#include "fingerforge/store/store.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

// Open MPI as root (CI) and with more ranks than cores; shared memory only; the sanitizers'
// leak check off inside the ranks (Open MPI's runtime keeps its allocations to the end; the
// same code is leak-checked in every single-process test).
std::string mpirun(int ranks) {
  return std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=\"${ASAN_OPTIONS}:detect_leaks=0\" "
                     "timeout 300 ") +
         FINGERFORGE_MPIRUN + " -n " + std::to_string(ranks) +
         " --oversubscribe --bind-to none --mca btl self,vader --mca plm_rsh_agent false '" + test::fingerforge_exe() + "' ";
}

// The store's rows in key order, as text (every field the outputs read).
std::string store_rows(const fs::path& db_path) {
  auto db = store::ResultsStore::open(db_path);
  std::ostringstream s;
  s.precision(17);
  for (std::int64_t id = 1;; ++id) {
    const auto part = db->part(id);
    if (!part) break;
    auto rows = db->rows(id);
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      return std::tie(a.design, a.d_q, a.theta_q, a.y_q) < std::tie(b.design, b.d_q, b.theta_q, b.y_q);
    });
    s << part->cache_key << " " << rows.size() << "\n";
    for (const auto& r : rows) {
      s << r.design << " " << r.d_q << " " << r.theta_q << " " << r.y_q << " " << int(r.check) << " " << r.m.q_net << " "
        << r.m.q_r << " " << r.m.f_req << " " << r.s[0] << " " << r.s[1] << " " << r.s[2] << " " << r.h << " "
        << r.solved_theta.value_or(-1.0) << " " << r.contacts[0].p_O.transpose() << "\n";
    }
  }
  return s.str();
}

class ClusterRun : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_.path() / "parts");
    write_stl_binary(test::extrude_polygon(test::ellipse_polygon(40, 25, 240), 0, 20), dir_ / "parts/a.stl");
    write_stl_binary(test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15), dir_ / "parts/b.stl");
    write_stl_binary(test::extrude_polygon(test::ellipse_polygon(18, 30, 120), 0, 25), dir_ / "parts/c.stl");
    const std::string parts =
        "parts:\n  - {name: a, file: parts/a.stl, mass: 100}\n  - {name: b, file: parts/b.stl, mass: 80}\n"
        "  - {name: c, file: parts/c.stl, mass: 60}\n";
    test::write_text(dir_ / "grid.yaml", "grasp_space: {theta: {from: 0, to: 6.28, step: 0.1}}\n"
                                         "finger: {d_f: [7, 13, 19, 25, 31]}\n" + parts);
    test::write_text(dir_ / "optimiser.yaml",
                     "grasp_space: {theta: {from: 0, to: 6.28, step: 0.2}}\n"
                     "finger: {d_f: {from: 5, to: 33, step: 2}, offset: {from: -4, to: 4, step: 2}}\n"
                     "optimiser: {method: nlopt, max_evaluations: 24}\n" + parts);
    test::write_text(dir_ / "long.yaml", "grasp_space: {theta: {from: 0, to: 6.28, step: 0.01}}\n"
                                         "finger: {d_f: [7, 13, 19, 25, 31]}\n" + parts);
  }
  std::string job(const char* name) const { return (dir_ / name).string(); }
  test::TempDir dir_{"ff-cluster"};
};

constexpr const char* kQuick = " --no-report --no-fingers --quiet";

void expect_same_as_one_process(const fs::path& dir, const std::string& job, const std::string& name) {
  const fs::path one = dir / (name + "-process");
  const auto r = test::run_fingerforge("design '" + job + "' --out '" + one.string() + "'" + kQuick);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string results = test::run_results(one);
  const std::string rows = store_rows(one / "fingerforge.db");
  for (int n : {1, 2, 3}) {
    const fs::path out = dir / (name + "-" + std::to_string(n) + "-ranks");
    const auto m = test::run_command(mpirun(n) + "design '" + job + "' --out '" + out.string() + "' --threads 1" + kQuick);
    ASSERT_EQ(m.exit_code, 0) << n << " ranks:\n" << m.out << m.err;
    EXPECT_EQ(m.out, r.out) << n << " ranks: the summary";
    EXPECT_EQ(test::run_results(out), results) << n << " ranks: result.json and the tables";
    EXPECT_EQ(store_rows(out / "fingerforge.db"), rows) << n << " ranks: the store's rows";
  }
}

TEST_F(ClusterRun, AGridIsTheSameOnOneTwoAndThreeRanks) {
  expect_same_as_one_process(dir_.path(), job("grid.yaml"), "grid");
}

// The demo job (5 parts, 15 designs, 99,225 poses; fingerforge demo --job-only writes it).
TEST_F(ClusterRun, TheDemoJobIsTheSameOnOneTwoAndThreeRanks) {
  const fs::path demo = dir_ / "demo";
  const auto w = test::run_fingerforge("demo --job-only --out '" + demo.string() + "'");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  ASSERT_TRUE(fs::exists(demo / "demo.yaml")) << w.out;
  ASSERT_FALSE(fs::exists(demo / "result.json")) << "--job-only runs nothing";
  expect_same_as_one_process(dir_.path(), (demo / "demo.yaml").string(), "demo");
}

// report.html (its provenance line aside: times, the store's path) and every figure file.
std::string report_of(const fs::path& out) {
  std::string page = test::read_text(out / "report.html");
  const auto at = page.find("<p class=\"provenance\">");
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) page.erase(at, page.find("</p>", at) - at);
  std::vector<fs::path> figures;
  for (const auto& e : fs::recursive_directory_iterator(out / "figures")) {
    if (e.is_regular_file()) figures.push_back(fs::relative(e.path(), out));
  }
  std::sort(figures.begin(), figures.end());
  for (const fs::path& f : figures) page += "\n--" + f.string() + "\n" + test::read_text(out / f);
  return page;
}

TEST_F(ClusterRun, TheReportIsTheSameOnThreeRanks) {
  const fs::path one = dir_ / "report-process", three = dir_ / "report-3-ranks";
  const auto r = test::run_fingerforge("design '" + job("grid.yaml") + "' --out '" + one.string() + "' --no-fingers --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = test::run_command(mpirun(3) + "design '" + job("grid.yaml") + "' --out '" + three.string() +
                                   "' --threads 1 --no-fingers --quiet");
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  const std::string page = report_of(one);
  EXPECT_GT(page.size(), 10000u);
  EXPECT_EQ(report_of(three), page);
}

TEST_F(ClusterRun, AnOptimiserRunIsTheSameOnOneTwoAndThreeRanks) {
  expect_same_as_one_process(dir_.path(), job("optimiser.yaml"), "optimiser");
}

// The rank of an mpirun child, from its environment (Open MPI sets OMPI_COMM_WORLD_RANK).
int rank_of(pid_t pid) {
  std::ifstream env("/proc/" + std::to_string(pid) + "/environ", std::ios::binary);
  std::string var;
  while (std::getline(env, var, '\0')) {
    if (var.rfind("OMPI_COMM_WORLD_RANK=", 0) == 0) return std::stoi(var.substr(21));
  }
  return -1;
}

// The pose blocks the store at `db` holds now (0 while it is not there or not readable), read
// beside the run's writer (the store is in WAL mode: a reader never blocks it).
long stored_blocks(const fs::path& db) {
  if (!fs::exists(db)) return 0;
  sqlite3* h = nullptr;
  long n = 0;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 100);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT count(*) FROM pose_blocks", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      n = sqlite3_column_int64(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return n;
}

// Runs `cmd` in the background, kills with SIGKILL the rank `victim` among the processes
// whose command line matches `pattern` once `ready(pid)` says so, and returns the command's
// exit status.
int run_and_kill_rank(const std::string& cmd, const std::string& pattern, int victim,
                      const std::function<bool(pid_t)>& ready) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  bool killed = false;
  while (!killed && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto ps = test::run_command("pgrep -f -- '" + pattern + "'");
    std::istringstream pids(ps.out);
    for (pid_t p; pids >> p;) {
      if (rank_of(p) == victim && ready(p)) {
        ::kill(p, SIGKILL);
        killed = true;
        break;
      }
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(killed) << "rank " << victim << " was not found running (" << pattern << ")";
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Runs the long job on 3 ranks in the background, kills `victim` with SIGKILL once the run has
// stored rows (so that the rerun has something to reuse), and returns mpirun's exit status.
int kill_rank_during_run(const fs::path& dir, const std::string& job, const fs::path& out, int victim) {
  const std::string tag = out.filename().string();
  const std::string cmd = mpirun(3) + "design '" + job + "' --out '" + out.string() + "' --threads 1" + kQuick +
                          " > '" + (dir / (tag + ".log")).string() + "' 2>&1";
  return run_and_kill_rank(cmd, "--out " + out.string() + " ", victim,
                           [&](pid_t) { return stored_blocks(out / "fingerforge.db") > 0; });
}

TEST_F(ClusterRun, AKilledRankStopsTheRunAndARerunOnAnyRankCountFinishesIt) {
  const std::string long_job = job("long.yaml");
  const fs::path one = dir_ / "long-process";
  const auto r = test::run_fingerforge("design '" + long_job + "' --out '" + one.string() + "'" + kQuick);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string results = test::run_results(one);
  for (int victim : {1, 0}) {
    const fs::path out = dir_ / ("long-killed-" + std::to_string(victim));
    const int status = kill_rank_during_run(dir_.path(), long_job, out, victim);
    EXPECT_NE(status, 0) << "killing rank " << victim << " must fail the run";
    EXPECT_NE(status, 124) << "the run hung after rank " << victim << " was killed (timeout)";
    // The store is consistent; the rerun, on another number of ranks, finishes the run.
    const auto m = test::run_command(mpirun(victim == 1 ? 2 : 3) + "design '" + long_job + "' --out '" + out.string() +
                                     "' --threads 1 --no-report --no-fingers");
    ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
    EXPECT_EQ(test::run_results(out), results) << "after killing rank " << victim;
    // "…; 123,456 rows computed, 78901 reused)": only what the killed run had not stored.
    const auto at = m.out.find(" rows computed, ");
    ASSERT_NE(at, std::string::npos) << m.out;
    std::string computed = m.out.substr(m.out.rfind("; ", at) + 2, at - m.out.rfind("; ", at) - 2);
    std::erase(computed, ',');
    const auto reused = std::stoull(m.out.substr(at + 16));
    EXPECT_GT(reused, 0u) << "the rerun reused nothing: " << m.out;
    EXPECT_EQ(std::stoull(computed) + reused, 3u * 5u * 629u * 21u) << m.out;
  }
}

#ifdef FINGERFORGE_HAVE_SIM
// Rank 0's dispatch rule: the first unsent task, unless one within the window is on a model the
// rank already has.
TEST(TrialQueue, PrefersATaskOnAModelTheRankHasWithinTheWindow) {
  cluster::TrialQueue q({0, 0, 1, 1, 2}, 2);
  EXPECT_EQ(q.take({false, false, false}), 0u);  // nothing built: the first
  EXPECT_EQ(q.take({false, true, false}), 2u);   // unsent 1, 2: task 2 is on model 1
  EXPECT_EQ(q.take({false, false, true}), 1u);   // unsent 1, 3: neither on model 2
  EXPECT_EQ(q.take({false, false, true}), 4u);   // unsent 3, 4: task 4 is
  EXPECT_FALSE(q.empty());
  EXPECT_EQ(q.take({}), 3u);
  EXPECT_TRUE(q.empty());
}

// docs/scaling.md's model of the physics, on cases worked by hand: four 1 s trials on one
// model that takes 0.5 s to build, where its rank first needs it.
TEST(PredictTrials, SchedulesTheTrialsAndEachRanksBuildsAsTheExecutorDoes) {
  const std::vector<double> task_s(4, 1.0), build{0.5};
  const std::vector<std::size_t> model(4, 0);
  // One worker of 2 threads: lane 0 builds and runs task 0 (1.5 s), lane 1 runs task 1 (1.0),
  // then task 2 (2.0); lane 0 task 3 (2.5).
  EXPECT_DOUBLE_EQ(cluster::predict_trials(task_s, model, build, 2, 2), 2.5);
  // Two workers of one thread: each builds the model once: 1.5 + 1.0 on each.
  EXPECT_DOUBLE_EQ(cluster::predict_trials(task_s, model, build, 3, 1), 2.5);
  // Four workers: every trial in parallel, each after a build.
  EXPECT_DOUBLE_EQ(cluster::predict_trials(task_s, model, build, 5, 1), 1.5);
  EXPECT_DOUBLE_EQ(cluster::predict_trials(task_s, model, build, 1, 1), 0.0);  // no worker
}

// bench --cluster --physics: the model's inputs and its predictions, against what they must be.
TEST_F(ClusterRun, BenchMeasuresTheUnitsAndPredictsFromThem) {
  const auto r = test::run_fingerforge("bench '" + job("grid.yaml") + "' --cluster --physics 0 --threads 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json c = nlohmann::json::parse(r.out).at("cluster");
  EXPECT_EQ(c.at("units").get<int>(), 3 * 63);             // parts × θ
  EXPECT_EQ(c.at("poses_per_unit").get<int>(), 5 * 21);    // designs × y_o
  double last = 1e300;
  for (const auto& p : c.at("predictions")) {
    EXPECT_LE(p.at("search_s").get<double>(), last + 1e-12) << "more ranks, never slower";
    last = p.at("search_s").get<double>();
  }
  const nlohmann::json& ph = c.at("physics");
  // The chosen, best-ε and worst grasp of each part, each its nominal trial only (--physics 0);
  // a repeated pose is simulated once.
  EXPECT_GE(ph.at("trials").get<int>(), 3);
  EXPECT_LE(ph.at("trials").get<int>(), 9);
  EXPECT_EQ(ph.at("models").get<int>(), 3);
  EXPECT_GT(ph.at("result_bytes").at("min").get<double>(), 100.0);
  EXPECT_GT(ph.at("model_bytes").at("min").get<double>(), 12.0 * 50);  // a mesh's vertices at least
  const double work = ph.at("work_s").get<double>(), longest = ph.at("trial_s").at("max").get<double>();
  for (const auto& p : ph.at("predictions")) {
    const int n = p.at("ranks").get<int>();
    // One worker of one thread is one process of one thread; many are never faster than the
    // longest trial.
    if (n == 2) {
      EXPECT_NEAR(p.at("validation_speedup").get<double>(), 1.0, 1e-9);
      EXPECT_NEAR(p.at("verify_10000_speedup").get<double>(), 1.0, 1e-9);
    }
    EXPECT_GE(p.at("validation_s").get<double>(), longest);
    EXPECT_LE(p.at("validation_s").get<double>(), work + 1.0);
    EXPECT_GE(p.at("verify_10000_speedup").get<double>(), 1.0 - 1e-9);
    EXPECT_LE(p.at("verify_10000_speedup").get<double>(), n - 1 + 1e-9) << "at most the workers' count";
  }
}

// The physics on ranks (cluster/trials.hpp): trials and grip-force searches sent one per free
// thread to the workers, which build the models themselves, give validation.json byte for
// byte as one process does.
TEST_F(ClusterRun, AValidationIsTheSameOnOneTwoAndThreeRanks) {
  const fs::path out = dir_ / "validated";
  const auto d = test::run_fingerforge("design '" + job("grid.yaml") + "' --out '" + out.string() + "'" + kQuick);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::string args = " validate '" + out.string() + "' --chosen-only --samples 2 --cycles 1 --find-grip-force --no-report --quiet";
  const auto r = test::run_fingerforge(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string one = test::read_text(out / "validation.json");
  EXPECT_NE(one.find("\"least\""), std::string::npos) << "the grip-force searches ran";
  for (int n : {1, 2, 3}) {
    fs::remove(out / "validation.json");
    const auto m = test::run_command(mpirun(n) + args + " --threads " + (n == 2 ? "2" : "1"));
    ASSERT_EQ(m.exit_code, 0) << n << " ranks:\n" << m.out << m.err;
    EXPECT_EQ(m.out, r.out) << n << " ranks";
    EXPECT_EQ(test::read_text(out / "validation.json"), one) << n << " ranks: validation.json";
  }
}

// design --verify and --validate on 3 ranks: the verified choice, verify.json, validation.json
// and the outputs that follow them are one process's.
TEST_F(ClusterRun, VerifyAndValidateInADesignAreTheSameOnThreeRanks) {
  test::write_text(dir_ / "verify.yaml", test::read_text(dir_ / "grid.yaml") + "quality: {robustness: {samples: 1}}\n");
  const std::string tail = " --verify 2 --verify-designs 2 --verify-cycles 1 --validate" + std::string(kQuick);
  const fs::path one = dir_ / "verify-process", three = dir_ / "verify-3-ranks";
  const auto r = test::run_fingerforge("design '" + job("verify.yaml") + "' --out '" + one.string() + "'" + tail);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = test::run_command(mpirun(3) + "design '" + job("verify.yaml") + "' --out '" + three.string() +
                                   "' --threads 1" + tail);
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  EXPECT_EQ(m.out, r.out);
  EXPECT_EQ(test::run_results(three), test::run_results(one));
  for (const char* f : {"verify.json", "validation.json"}) {
    ASSERT_TRUE(fs::exists(one / f)) << f;
    EXPECT_EQ(test::read_text(three / f), test::read_text(one / f)) << f;
  }
}

// The CPU time a process has used (s), from /proc/PID/stat (0 when it is gone).
double cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return 0.0;
  std::istringstream fields(line.substr(line.rfind(')') + 2));
  std::string f;
  double ticks = 0.0;
  for (int i = 3; fields >> f && i <= 15; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(f);  // utime, stime
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// A worker killed while it runs trials stops the validation with an error (no hang, nothing
// written); the rerun on another number of ranks gives one process's validation.json.
TEST_F(ClusterRun, AKilledRankStopsAValidationAndARerunFinishesIt) {
  const fs::path out = dir_ / "validate-killed";
  const auto d = test::run_fingerforge("design '" + job("grid.yaml") + "' --out '" + out.string() + "'" + kQuick);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::string args = " validate '" + out.string() + "' --samples 1 --cycles 2 --no-report --quiet";
  ASSERT_EQ(test::run_fingerforge(args).exit_code, 0);
  const std::string one = test::read_text(out / "validation.json");
  fs::remove(out / "validation.json");
  const std::string cmd = mpirun(3) + args + " --threads 1 > '" + (dir_ / "validate-killed.log").string() + "' 2>&1";
  // Rank 1 is killed once it has run trials for half a second of CPU (a waiting worker sleeps
  // between its polls).
  const int code = run_and_kill_rank(cmd, "validate " + out.string() + " ", 1, [](pid_t p) { return cpu_seconds(p) > 0.5; });
  EXPECT_NE(code, 0) << "killing rank 1 must fail the validation";
  EXPECT_NE(code, 124) << "the validation hung after rank 1 was killed (timeout)";
  EXPECT_FALSE(fs::exists(out / "validation.json")) << "a failed validation wrote its file";
  const auto m = test::run_command(mpirun(2) + args + " --threads 2");
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  EXPECT_EQ(test::read_text(out / "validation.json"), one);
}
#endif

}  // namespace
}  // namespace fingerforge
