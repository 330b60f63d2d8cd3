// The report's usability items of issue 13: a grasp figure with no feasible grasp says so
// in its title, and counts in the page are in correct English.
#include <gtest/gtest.h>

#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/report/report.hpp"
#include "report_fixture.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using test::read_bytes;

// A plate and a small puck: d_f = 45 mm spans more than the puck is wide, so that design has
// no feasible grasp on it.
Job plate_and_puck(const fs::path& dir, std::vector<double> d_f) {
  fs::create_directories(dir / "parts");
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(70, 50), 0, 12), dir / "parts" / "plate.stl");
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(18, 14, 120), 0, 10), dir / "parts" / "puck.stl");
  Job job;
  job.path = dir / "job.yaml";
  job.finger.d_f = std::move(d_f);
  job.grasp_space.theta = {0.0, 6.2, 0.2};  // 32 angles
  job.grasp_space.y_o = {-6, 6, 2};         // 7 offsets: 224 poses
  for (const char* n : {"plate", "puck"}) {
    PartSpec p;
    p.name = n;
    p.file = dir / "parts" / (std::string(n) + ".stl");
    p.mass_g = 80;
    job.parts.push_back(p);
  }
  return job;
}

TEST(ReportUsability, GraspFigureWithNoFeasibleGraspSaysSoInItsTitle) {
  test::TempDir tmp("ff-report13");
  DesignRunOptions o;
  o.out_dir = tmp / "out";
  o.threads = 2;
  const DesignRun run = run_design(plate_and_puck(tmp.path(), {5, 45}), o);
  const auto db = store::ResultsStore::open(run.db_path);
  const report::ReportData d = report::load_report_data(*db);
  ASSERT_EQ(d.pose_count(), 224u);
  ASSERT_EQ(d.designs[1].parts[1].feasible, 0u);
  const report::Figure none = report::grasp_figure(d, 1, 1);
  EXPECT_EQ(none.title, "puck on d_{f} = 45 mm: no feasible grasp (0 of 224 poses)");
  EXPECT_EQ(none.caption, "puck on d_{f} = 45 mm: no feasible grasp (0 of 224 poses).");
  // A design with feasible grasps keeps its title and caption.
  const std::size_t n = d.designs[0].parts[0].feasible;
  ASSERT_GT(n, 1u);
  const report::Figure some = report::grasp_figure(d, 0, 0);
  EXPECT_EQ(some.title, "plate on d_{f} = 5 mm: " + std::to_string(n) + " feasible grasps of 224" +
                            (d.chosen && *d.chosen == 0 ? " (chosen design)" : ""));
  EXPECT_EQ(some.caption,
            "plate on d_{f} = 5 mm: the best and the worst feasible grasp (" + std::to_string(n) + " feasible of 224 poses).");
  // The page's alt text and caption are the figure's caption.
  report::ReportOptions ro;
  ro.out_dir = tmp / "report";
  ro.pdf = false;
  const std::string html = read_bytes(report::write_report(run.db_path, ro).html);
  EXPECT_NE(html.find("alt=\"puck on d_f = 45 mm: no feasible grasp (0 of 224 poses).\""), std::string::npos);
  EXPECT_NE(html.find("<figcaption>puck on d<sub>f</sub> = 45 mm: no feasible grasp (0 of 224 poses)."),
            std::string::npos);
  EXPECT_EQ(html.find("the best and the worst feasible grasp (0 feasible"), std::string::npos);
  // Counting: "1 of 2 designs has a feasible grasp" for the puck, never "1 of 2 designs have".
  EXPECT_NE(html.find("puck: 1 of 2 designs has a feasible grasp</summary>"), std::string::npos);
  EXPECT_NE(html.find("plate: 2 of 2 designs have a feasible grasp</summary>"), std::string::npos);
  EXPECT_NE(html.find("Out of 224 poses per part and design"), std::string::npos);
}

}  // namespace
}  // namespace fingerforge
