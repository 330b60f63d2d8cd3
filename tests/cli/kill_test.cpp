// Interrupted and concurrent runs (issue 7 item 4): SIGKILL at 20 seeded moments, each
// rerun resuming, the store intact after every kill, and the final results byte-identical
// to an uninterrupted run; two runs on one store at once.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "fingerforge/part/readers.hpp"
#include "fingerforge/store/store.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string results_of(const fs::path& out) { return test::run_results(out); }

// The result rows of a store, in key order, as text.
std::string store_rows(const fs::path& db_path) {
  auto db = store::ResultsStore::open(db_path);
  std::ostringstream s;
  for (std::int64_t id = 1;; ++id) {
    const auto part = db->part(id);
    if (!part) break;
    auto rows = db->rows(id);
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      return std::tie(a.d_q, a.theta_q, a.y_q) < std::tie(b.d_q, b.theta_q, b.y_q);
    });
    s << part->cache_key << " " << rows.size() << "\n";
    for (const auto& r : rows) {
      s << r.d_q << " " << r.theta_q << " " << r.y_q << " " << int(r.check) << " " << r.m.q_net << " " << r.s[1] << "\n";
    }
  }
  return s.str();
}

pid_t spawn(const std::vector<std::string>& args) {
  const char* env = std::getenv("FINGERFORGE_EXE");
  const std::string exe = env ? env : FINGERFORGE_EXE_DEFAULT;
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

class Interrupted : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_.path() / "parts");
    write_stl_binary(test::extrude_polygon(test::ellipse_polygon(40, 25, 240), 0, 20), dir_ / "parts/a.stl");
    write_stl_binary(test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15), dir_ / "parts/b.stl");
    test::write_text(dir_ / "job.yaml",
                     "grasp_space: {theta: {from: 0, to: 6.28, step: 0.05}}\nfinger: {d_f: [5, 11, 17, 25]}\n"
                     "parts:\n  - {name: a, file: parts/a.stl, mass: 100}\n  - {name: b, file: parts/b.stl, mass: 80}\n");
  }
  test::TempDir dir_{"ff-kill"};
};

TEST_F(Interrupted, TwentyKillsThenIdenticalResults) {
  const std::string job = (dir_ / "job.yaml").string();
  const fs::path fresh = dir_ / "fresh";
  // The uninterrupted run, timed, sets the range of kill moments.
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = test::run_fingerforge("design '" + job + "' --out '" + fresh.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path out = dir_ / "killed";
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Kill moments are drawn over [0, span). A resumed run is shorter than a fresh one, and a
  // loaded machine makes every run slower or faster than the timed one, so each run that
  // finishes before its moment shrinks the span (once, with the span fixed at the fresh
  // run's length, 49 of 60 runs finished first on a loaded machine).
  double span = full_s;
  int kills = 0, finished_early = 0;
  for (int i = 0; kills < 20 && i < 100; ++i) {
    const pid_t pid = spawn({"design", job, "--out", out.string(), "--threads", "2"});
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(unit(rng) * span));
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      // It finished before its kill moment (resumed runs are shorter): start afresh so
      // that the next moments fall inside a run again.
      ++finished_early;
      span *= 0.8;
      fs::remove_all(out);
    } else {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      if (WIFEXITED(st)) {
        // It finished between the check above and the kill: as finishing early.
        ASSERT_EQ(WEXITSTATUS(st), 0);
        ++finished_early;
        span *= 0.8;
        fs::remove_all(out);
      } else {
        ASSERT_TRUE(WIFSIGNALED(st));
        ++kills;
      }
    }
    if (fs::exists(out / "fingerforge.db")) {
      auto db = store::ResultsStore::open(out / "fingerforge.db");
      ASSERT_TRUE(db->integrity_ok()) << "after kill " << i;
    }
  }
  EXPECT_EQ(kills, 20);
  const auto last = test::run_fingerforge("design '" + job + "' --out '" + out.string() + "'");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(results_of(out), results_of(fresh));
  EXPECT_EQ(store_rows(out / "fingerforge.db"), store_rows(fresh / "fingerforge.db"));
  std::printf("[ kill test ] %d kills, %d runs finished before their kill moment, full run %.2f s, last span %.2f s\n",
              kills, finished_early, full_s, span);
}

TEST_F(Interrupted, TwoRunsOnOneStoreAtOnce) {
  const std::string job = (dir_ / "job.yaml").string();
  const fs::path db = dir_ / "shared.db";
  const pid_t a = spawn({"design", job, "--out", (dir_ / "o1").string(), "--db", db.string()});
  const pid_t b = spawn({"design", job, "--out", (dir_ / "o2").string(), "--db", db.string()});
  int sa = 0, sb = 0;
  waitpid(a, &sa, 0);
  waitpid(b, &sb, 0);
  ASSERT_TRUE(WIFEXITED(sa) && WEXITSTATUS(sa) == 0);
  ASSERT_TRUE(WIFEXITED(sb) && WEXITSTATUS(sb) == 0);
  EXPECT_EQ(results_of(dir_ / "o1"), results_of(dir_ / "o2"));
  auto s = store::ResultsStore::open(db);
  EXPECT_TRUE(s->integrity_ok());
  const auto r1 = s->run(1), r2 = s->run(2);
  ASSERT_TRUE(r1 && r2);
  EXPECT_FALSE(r1->finished.empty());
  EXPECT_FALSE(r2->finished.empty());
  EXPECT_FALSE(r1->result_json.empty());
  EXPECT_EQ(s->run_parts(1).size(), 2u);
  EXPECT_EQ(s->run_parts(2).size(), 2u);
}

}  // namespace
}  // namespace fingerforge
