// DesignRunOptions::should_stop (issue 18 §1, a binding's Ctrl-C): a stopped run throws
// Interrupted with the finished chunks stored, and a rerun on the same store reuses them and
// gives the uninterrupted run's results.
#include <gtest/gtest.h>

#include <atomic>

#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

void write_job(const test::TempDir& dir) {
  fs::create_directories(dir / "parts");
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(40, 25, 200), 0, 20), dir / "parts/ellipse.stl");
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15), dir / "parts/rect.stl");
  test::write_text(dir / "job.yaml",
                   "finger: {d_f: [11, 25]}\nparts:\n"
                   "  - {name: ellipse, file: parts/ellipse.stl, mass: 100}\n"
                   "  - {name: rect, file: parts/rect.stl, mass: 100}\n");
}

TEST(DesignStop, StopsAfterAChunkAndARerunReusesIt) {
  test::TempDir dir("ff-stop");
  write_job(dir);
  const Job job = read_job(dir / "job.yaml");
  DesignRunOptions opt;
  opt.out_dir = dir / "whole";
  const DesignRun whole = run_design(job, opt);

  // Stops at the first poll after the search has started: the first part's chunk is stored.
  opt.out_dir = dir / "out";
  opt.db = dir / "stopped.db";
  std::atomic<int> polls{0};
  opt.should_stop = [&] { return ++polls >= 2; };
  EXPECT_THROW((void)run_design(job, opt), Interrupted);
  EXPECT_FALSE(fs::exists(dir / "out/result.json"));

  opt.should_stop = [] { return false; };
  const DesignRun again = run_design(job, opt);
  EXPECT_GT(again.reused_rows, 0u);
  EXPECT_GT(again.computed_rows, 0u);
  EXPECT_EQ(again.reused_rows + again.computed_rows, whole.computed_rows);
  EXPECT_EQ(test::run_results(dir / "out"), test::run_results(dir / "whole"));
}

TEST(DesignStop, AStopWhileLoadingThrowsBeforeTheSearch) {
  test::TempDir dir("ff-stop");
  write_job(dir);
  DesignRunOptions opt;
  opt.out_dir = dir / "out";
  opt.should_stop = [] { return true; };
  EXPECT_THROW((void)run_design(read_job(dir / "job.yaml"), opt), Interrupted);
}

}  // namespace
}  // namespace fingerforge
