// The library's pipeline call (issue 14): run_job writes what `fingerforge design` writes,
// fingers and report included, and stores the fingers' attachments with the run.
#include <gtest/gtest.h>

#include <set>

#include "fingerforge/part/readers.hpp"
#include "fingerforge/pipeline/pipeline.hpp"
#include "fingerforge/store/store.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

// Every file under `dir` but the results store, relative to it.
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).generic_string();
    if (e.is_regular_file() && rel.rfind("fingerforge.db", 0) != 0) names.insert(rel);
  }
  return names;
}

TEST(Pipeline, RunJobWritesWhatTheDesignCommandWrites) {
  test::TempDir dir("ff-pipeline");
  fs::create_directories(dir / "parts");
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(40, 25, 200), 0, 20), dir / "parts" / "ellipse.stl");
  test::write_text(dir / "job.yaml",
                   "finger: {d_f: [11, 17]}\nparts:\n  - {name: ellipse, file: parts/ellipse.stl, mass: 100}\n");
  const test::CommandResult cli = test::run_fingerforge_in(dir.path(), "design job.yaml --out cli --quiet --threads 2");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;

  PipelineOptions po;
  po.design.out_dir = dir / "lib";
  po.design.threads = 2;
  std::vector<PipelineEvent::Kind> kinds;
  const PipelineResult res = run_job(read_job(dir / "job.yaml"), po, [&](const PipelineEvent& e) {
    kinds.push_back(e.kind);
    ASSERT_NE(e.run, nullptr);
    if (e.kind == PipelineEvent::Kind::report) {
      EXPECT_TRUE(e.ok) << e.line;
    }
  });
  ASSERT_TRUE(res.run.result.chosen);
  EXPECT_TRUE(res.written.report);
  EXPECT_TRUE(res.report_s.has_value());

  EXPECT_EQ(test::run_results(dir / "lib"), test::run_results(dir / "cli"));
  EXPECT_EQ(files_under(dir / "lib"), files_under(dir / "cli"));
  EXPECT_TRUE(fs::exists(dir / "lib" / "report.html"));
  const auto db = store::ResultsStore::open(res.run.db_path);
  const auto cli_db = store::ResultsStore::open(dir / "cli" / "fingerforge.db");
  EXPECT_EQ(db->attachment_names(res.run.run_id), cli_db->attachment_names(*cli_db->latest_finished_run()));
  using K = PipelineEvent::Kind;
  if (res.written.fingers) {
    EXPECT_TRUE(db->attachment(res.run.run_id, "fingers/preview.png").has_value());
    EXPECT_EQ(kinds, (std::vector<K>{K::designed, K::removed, K::fingers, K::report}));
  } else {  // built without OpenCASCADE
    EXPECT_EQ(kinds, (std::vector<K>{K::designed, K::removed, K::fingers, K::removed, K::report}));
  }
}

}  // namespace
}  // namespace fingerforge
