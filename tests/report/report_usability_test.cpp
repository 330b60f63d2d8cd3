// The report's usability items of issue 13: a grasp figure with no feasible grasp says so
// in its title, the pose map of a fine grid is downsampled to stay under 2000 px wide, and
// counts in the page are in correct English.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/report/report.hpp"
#include "report_fixture.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using test::read_text;

// The plate and the puck (report_fixture.hpp), under the default method.
// Without the hold check's test load: a 5 mm finger cannot hold the plate against 5 N at its
// far corner (F_req > 70 N, SPEC §11.3), and these tests want feasible grasps on d_f = 5.
Job plate_and_puck(const fs::path& dir, std::vector<double> d_f) {
  Job job = test::plate_and_puck(dir, std::move(d_f), Method::physical);
  job.hold.load = 0;
  return job;
}

// The width in the PNG's IHDR chunk (bytes 16–19, big-endian).
std::uint32_t png_width(const std::string& png) {
  EXPECT_GE(png.size(), 24u);
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  std::uint32_t w = 0;
  for (int i = 16; i < 20; ++i) w = (w << 8) | static_cast<unsigned char>(png[static_cast<std::size_t>(i)]);
  return w;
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
  const std::string html = read_text(report::write_report(run.db_path, ro).html);
  EXPECT_NE(html.find("alt=\"puck on d_f = 45 mm: no feasible grasp (0 of 224 poses).\""), std::string::npos);
  EXPECT_NE(html.find("<figcaption>puck on d<sub>f</sub> = 45 mm: no feasible grasp (0 of 224 poses)."),
            std::string::npos);
  EXPECT_EQ(html.find("the best and the worst feasible grasp (0 feasible"), std::string::npos);
  // Counting: "1 of 2 designs has a feasible grasp" for the puck, never "1 of 2 designs have".
  EXPECT_NE(html.find("puck: 1 of 2 designs has a feasible grasp</summary>"), std::string::npos);
  EXPECT_NE(html.find("plate: 2 of 2 designs have a feasible grasp</summary>"), std::string::npos);
  EXPECT_NE(html.find("Out of 224 poses per part and design"), std::string::npos);
}

// A 1000 × 400 grid by hand (no search): every pose rejected by force closure but two
// feasible ones in one drawn cell, which shows the better of them.
report::ReportData fine_grid() {
  report::ReportData d;
  for (int i = 0; i < 1000; ++i) d.theta.push_back(0.006 * i);
  for (int i = 0; i < 400; ++i) d.y_o.push_back(-20 + 0.1 * i);
  report::PartData p;
  p.name = "fine";
  p.friction = 0.6;
  std::vector<report::PoseCell> cells(d.pose_count());
  for (report::PoseCell& c : cells) {
    c.present = true;
    c.check = Check::force_closure;
  }
  const std::size_t ny = d.y_o.size();
  cells[10 * ny + 20] = {true, Check::feasible, 1.0};  // θ index 10, y_o index 20: Q_net 1 (viridis yellow)
  cells[11 * ny + 21] = {true, Check::feasible, 0.2};  // the same drawn cell (4 × 4 poses), a worse grasp
  p.poses.push_back(std::move(cells));
  d.parts.push_back(std::move(p));
  report::DesignRecord ds;
  ds.d_f = 11;
  report::PartDesignRecord pr;
  pr.feasible = 2;
  pr.rejected[5] = d.pose_count() - 2;
  ds.parts.push_back(pr);
  d.designs.push_back(ds);
  return d;
}

TEST(ReportUsability, PoseMapOfAFineGridStaysUnder2000PixelsWide) {
  const report::ReportData d = fine_grid();
  const report::Figure f = report::map_figure(d, 0, 0);
  const std::string png = report::render_png(f);
  const std::uint32_t w = png_width(png);
  EXPECT_LE(w, 2000u);
  EXPECT_EQ(w, static_cast<std::uint32_t>(std::lround(f.width * report::kPngScale)));
  EXPECT_NEAR(f.width, 64 + 560 + 230, 1e-9);  // the plot keeps the default grid's 560 pt
  EXPECT_NE(f.caption.find("Drawn downsampled, 4 θ × 4 y_{o} poses per cell"), std::string::npos) << f.caption;
  EXPECT_EQ(f.title, "fine on d_{f} = 11 mm: Q_{net} over the pose grid (2 feasible of 400000)");
  // The drawn cell of θ indices 8–11 and y_o indices 20–23: 2.24 × 2.5 pt, its centre at
  // (64 + 0.56 · 10, 44 + 250 − 0.625 · 22) pt, in the colour of its best pose.
  test::TempDir tmp("ff-report13");
  const fs::path file = tmp / "map.png";
  test::write_text(file, png);
  const test::Png img(file);
  ASSERT_TRUE(img.s);
  const double k = report::kPngScale;
  const int x = static_cast<int>((64 + 0.56 * 10) * k), y = static_cast<int>((44 + 250 - 0.625 * 22) * k);
  const report::Rgb yellow = report::viridis(1.0);
  const auto c = img.at(x, y);
  EXPECT_NEAR(c[0], yellow.r * 255, 3);
  EXPECT_NEAR(c[1], yellow.g * 255, 3);
  EXPECT_NEAR(c[2], yellow.b * 255, 3);
  // Two drawn cells further along θ: force closure's grey, not a feasible colour.
  const auto g = img.at(static_cast<int>((64 + 0.56 * 18) * k), y);
  EXPECT_LT(std::abs(g[0] - g[2]), 10) << g[0] << " " << g[1] << " " << g[2];
}

TEST(ReportUsability, DefaultGridIsNotDownsampled) {
  report::ReportData d = fine_grid();
  d.theta.resize(63);
  d.y_o.resize(21);
  d.parts[0].poses[0].assign(d.pose_count(), {true, Check::force_closure, 0});
  const report::Figure f = report::map_figure(d, 0, 0);
  EXPECT_NEAR(f.width, 64 + 560 + 230, 1e-9);
  EXPECT_EQ(f.caption.find("downsampled"), std::string::npos);
  EXPECT_EQ(png_width(report::render_png(f)), 1708u);
}

// measures.png: a value never sits under the Q_net bar (2.2 pt of black at q_net_y) nor on its
// own bar; a measure just below Q_net had its value hidden under the bar before.
TEST(ReportUsability, MeasureValuesStayOffTheQnetBar) {
  const double q = 150;  // the Q_net bar's y (pt)
  for (double top = q - 30; top <= q + 30; top += 0.05) {
    const report::MeasureLabel l = report::measure_label(top, q);
    EXPECT_TRUE(l.bottom <= q - 1.1 || l.top >= q + 1.1) << "bar top " << top << ": box " << l.top << "–" << l.bottom;
    EXPECT_LE(l.bottom, top) << "bar top " << top;  // not on its own bar
    EXPECT_LT(l.top, l.baseline);
    EXPECT_GT(l.bottom, l.baseline);
  }
  // Far from the bar the value stays 3 pt above its bar; just below Q_net it moves above the bar.
  EXPECT_EQ(report::measure_label(100, q).baseline, 97);
  EXPECT_EQ(report::measure_label(q + 3, q).baseline, q - 1.1 - 1.2 - 0.3);
  // The demo's cover: Q_com 0.80 under Q_net 0.849, 11.8 pt apart, keeps its place.
  EXPECT_DOUBLE_EQ(report::measure_label(q + 11.8, q).baseline, q + 8.8);
}

}  // namespace
}  // namespace fingerforge
