// Issue 13 defect 5: the size of a run is estimated from the job and a job over the limit is
// refused before any work.
#include <gtest/gtest.h>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/search.hpp"

#include <cstdio>
#include "support/support.hpp"
#include "design/design_fixtures.hpp"

namespace fingerforge {
namespace {

Job job_of(int parts) {
  Job job;
  for (int i = 0; i < parts; ++i) {
    PartSpec p;
    p.name = "p" + std::to_string(i);
    p.file = "/nonexistent/p" + std::to_string(i) + ".stl";
    p.mass_g = 100;
    job.parts.push_back(p);
  }
  return job;
}

TEST(RunSize, EstimateCountsPartsDesignsAndPoses) {
  const Job job = job_of(3);
  const RunEstimate e = estimate_run(job);
  EXPECT_EQ(e.parts, 3u);
  EXPECT_EQ(e.designs, 15u);
  EXPECT_EQ(e.poses, 63u * 21u);
  EXPECT_EQ(e.evaluations, 3u * 15u * 1323u);
  EXPECT_DOUBLE_EQ(e.memory_bytes, 100e6 + 59535.0 * 16.0);
  EXPECT_EQ(estimate_text(e),
            "3 parts × 15 designs × 1,323 poses = 59,535 pose evaluations (about 101 MB of memory, 953 kB of store)");
  Job one = job_of(1);
  one.finger.d_f = {11};
  one.grasp_space.theta = {0, 0, 1};
  one.grasp_space.y_o = {0, 0, 1};
  EXPECT_EQ(estimate_text(estimate_run(one)),
            "1 part × 1 design × 1 pose = 1 pose evaluation (about 100 MB of memory, 1 kB of store)");
}

// A 10^8-pose job (1 part, 1 design, 10^4 × 10^4 poses) is refused before any work: no output
// folder, no store.
TEST(RunSize, Defect5_HugeGridIsRefusedBeforeAnyWork) {
  Job job = job_of(1);
  job.finger.d_f = {11};
  job.grasp_space.theta = {0, 9999, 1};
  job.grasp_space.y_o = {0, 9999, 1};
  const RunEstimate e = estimate_run(job);
  ASSERT_EQ(e.evaluations, 100'000'000u);
  test::TempDir dir("ff-size");
  DesignRunOptions opt;
  opt.out_dir = dir / "out";
  try {
    (void)run_design(job, opt);
    FAIL() << "a 10^8-pose job ran";
  } catch (const InputError& err) {
    EXPECT_EQ(std::string(err.what()),
              "grasp_space.theta × grasp_space.y_o × finger.d_f × parts: the job asks for 1 part × 1 design × "
              "100,000,000 poses = 100,000,000 pose evaluations (about 1.7 GB of memory, 1.6 GB of store), more than "
              "the limit of 20,000,000; narrow those ranges, or raise the limit with --max-poses 100000000 if the "
              "machine has the memory");
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  // Raised, the same job gets past the guard and fails on what comes next: its part file.
  opt.max_evaluations = 100'000'000;
  try {
    (void)run_design(job, opt);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("p0.stl"), std::string::npos) << err.what();
  }
}

// Memory follows the feasible grasps, not the grid: the outcome table holds the whole outcome of
// the feasible poses only (before issue 13, 112 bytes per pose), per (part, design, θ) row a
// vector and a flag, and per (part, design) a count per check; run_search's table (no store to
// read a rejected pose's check from) adds one byte per pose, a design run's does not (issue 16).
TEST(RunSize, Defect5_OutcomeTableHoldsTheFeasibleGraspsAndNoBytePerPose) {
  Job job;
  job.finger.d_f = {7, 11, 21};
  const PreparedPart p = test::prepared_mesh("box", test::box_mesh(60, 40, 20), job);
  const SearchResult r = run_search({p}, job);
  std::size_t feasible = 0;
  for (const DesignSummary& d : r.summaries) feasible += d.parts[0].feasible;
  ASSERT_GT(feasible, 0u);
  const std::size_t poses = 3 * r.grid.size();
  const std::size_t rows = 3 * r.grid.theta.size();
  const std::size_t counts = 3 * kNumChecks * sizeof(std::uint64_t);
  const std::size_t bound = rows * (3 * sizeof(void*) + 1) + counts + feasible * (sizeof(PoseOutcome) + 8);
  // The design run's kind of table: the same search without pose checks.
  SearchResult lean;
  const std::vector<PreparedPart> parts{p};  // the loop keeps a reference
  SearchLoop loop(parts, job, grasp::LpBackend::in_house, lean, nullptr, /*pose_checks=*/false);
  std::vector<SearchTask> tasks;
  for (std::size_t t = 0; t < r.grid.theta.size(); ++t) tasks.push_back({0, t});
  loop.run(tasks);
  ASSERT_FALSE(lean.outcomes.has_pose_checks());
  EXPECT_LE(lean.outcomes.bytes(), bound);
  EXPECT_GE(lean.outcomes.bytes(), feasible * sizeof(PoseOutcome));
  EXPECT_EQ(r.outcomes.bytes(), lean.outcomes.bytes() + poses);
  for (std::size_t d = 0; d < 3; ++d) {
    EXPECT_EQ(lean.outcomes.rejected(0, d), r.summaries[d].parts[0].rejected) << d;
    EXPECT_EQ(lean.outcomes.feasible_count(0, d), r.summaries[d].parts[0].feasible) << d;
  }
  std::printf("[run size] %zu poses, %zu feasible: %zu bytes held (%zu with pose checks, %zu as whole outcomes)\n",
              poses, feasible, lean.outcomes.bytes(), r.outcomes.bytes(), poses * sizeof(PoseOutcome));
}

}  // namespace
}  // namespace fingerforge
