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
#include <fstream>
#include <sstream>
#include <thread>

#include "fingerforge/part/readers.hpp"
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

// Runs the long job on 3 ranks in the background, kills `victim` with SIGKILL once the run has
// stored rows (so that the rerun has something to reuse), and returns mpirun's exit status.
int kill_rank_during_run(const fs::path& dir, const std::string& job, const fs::path& out, int victim) {
  const std::string tag = out.filename().string();
  const std::string cmd = mpirun(3) + "design '" + job + "' --out '" + out.string() + "' --threads 1" + kQuick +
                          " > '" + (dir / (tag + ".log")).string() + "' 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once the store has rows (the run is under way), find the victim among the ranks.
  const auto t0 = std::chrono::steady_clock::now();
  bool killed = false;
  while (!killed && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (stored_blocks(out / "fingerforge.db") == 0) continue;
    const auto ps = test::run_command("pgrep -f -- '--out " + out.string() + " '");
    std::istringstream pids(ps.out);
    for (pid_t p; pids >> p;) {
      if (rank_of(p) == victim) {
        ::kill(p, SIGKILL);
        killed = true;
        break;
      }
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(killed) << "rank " << victim << " was not found running";
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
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

}  // namespace
}  // namespace fingerforge
