// The report of runs made in process over generated parts: infeasible designs, a run with
// no feasible design, the colour scale, deterministic SVG, and reading runs back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <regex>
#include <nlohmann/json.hpp>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/verify.hpp"
#include "fingerforge/store/store.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/report/report.hpp"
#include "report_fixture.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using test::read_text;

// The plate and the puck (report_fixture.hpp), as the paper ran it (method paper).
Job small_job(const fs::path& dir, std::vector<double> d_f) { return test::plate_and_puck(dir, std::move(d_f), Method::paper); }

DesignRun run_in(const fs::path& dir, const Job& job) {
  DesignRunOptions o;
  o.out_dir = dir / "out";
  o.threads = 2;
  return run_design(job, o);
}

// A run beyond d_f (issue 17 §5): every design has its own figures (stems with its parameters),
// the FS figure becomes a heat map per pair of the parameters the run varies, with the chosen
// cell's value the chosen FS, the tables carry the parameters, and the pose maps are each
// design's own rows from the store. A 2 + 2 finger's grasps read back with four contacts.
TEST(ReportRun, ARunBeyondDfIsDrawnPerDesignAndPerParameterPair) {
  test::TempDir tmp("ff-report");
  Job job = test::plate_and_puck(tmp.path(), {11, 15}, Method::physical);
  job.gripper.opening_max = 150;
  job.finger.offset = {-2, 0};
  job.finger.tips_1 = {1, 2};
  job.finger.d_1 = {8};
  job.finger.validate("finger");
  job.validate();
  const DesignRun run = run_in(tmp.path(), job);
  ASSERT_EQ(run.result.designs.size(), 8u);
  report::ReportOptions o;
  o.out_dir = tmp / "report";
  const report::ReportFiles files = report::write_report(run.db_path, o);
  const fs::path figs = tmp / "report" / "figures";
  EXPECT_FALSE(fs::exists(figs / "fs_vs_df.svg"));
  for (const char* f : {"fs_map_d_f_offset.svg", "fs_map_d_f_tips_1.svg", "fs_map_offset_tips_1.svg",
                        "map_puck_df11_om2_t1.svg", "map_puck_df11_o0_t2_d8.svg", "grasp_puck_df15_om2_t2_d8.svg"}) {
    EXPECT_TRUE(fs::exists(figs / f)) << f;
  }
  const std::string html = read_text(files.html);
  EXPECT_NE(html.find("<h2>Fingertip score over the design space</h2>"), std::string::npos);
  EXPECT_NE(html.find("<th>offset (mm)</th><th>tips on finger 1</th>"), std::string::npos);
  const auto db = store::ResultsStore::open(run.db_path);
  const report::ReportData d = report::load_report_data(*db);
  ASSERT_EQ(d.designs.size(), 8u);
  ASSERT_TRUE(d.chosen.has_value());
  ASSERT_TRUE(run.result.chosen.has_value());
  EXPECT_EQ(d.designs[*d.chosen].params, run.result.designs[*run.result.chosen]);
  // The design run's outcome table keeps no pose checks (they are in the store); the in-memory
  // search of the same parts and job keeps them.
  EXPECT_FALSE(run.result.outcomes.has_pose_checks());
  const SearchResult mem = run_search(run.parts, run.job);
  ASSERT_TRUE(mem.outcomes.has_pose_checks());
  ASSERT_EQ(mem.designs, run.result.designs);
  for (std::size_t di = 0; di < d.designs.size(); ++di) {
    EXPECT_EQ(d.designs[di].params, run.result.designs[di]) << di;
    // Each design's map is its own rows: the store's checks equal the in-memory search's, and
    // the design run's counts are their tallies.
    for (std::size_t pi = 0; pi < d.parts.size(); ++pi) {
      RejectionCounts tally{};
      std::size_t feasible = 0;
      const std::vector<Check> stored = pose_checks(run, pi, di);
      ASSERT_EQ(stored.size(), d.pose_count());
      for (std::size_t k = 0; k < d.pose_count(); ++k) {
        ASSERT_TRUE(d.parts[pi].poses[di][k].present);
        const Check c = mem.outcomes.check(pi, di, k);
        ASSERT_EQ(d.parts[pi].poses[di][k].check, c) << di << " " << k;
        ASSERT_EQ(stored[k], c) << di << " " << k;
        ASSERT_EQ(run.result.outcomes.feasible(pi, di, k), c == Check::feasible) << di << " " << k;
        if (c == Check::feasible) {
          ++feasible;
        } else {
          ++at(tally, c);
        }
      }
      EXPECT_EQ(run.result.outcomes.rejected(pi, di), tally) << di << " " << pi;
      EXPECT_EQ(run.result.outcomes.feasible_count(pi, di), feasible) << di << " " << pi;
      EXPECT_EQ(run.result.summaries[di].parts[pi].rejected, tally) << di << " " << pi;
      const auto& best = d.designs[di].parts[pi].best;
      if (best) {
        EXPECT_EQ(best->n_contacts, static_cast<std::size_t>(d.designs[di].params.contacts()));
      }
    }
  }
}

// An optimiser run (issue 17 §3): FS against the designs evaluated, the heat maps over the job's
// whole ranges, and "Every design, per part" limited to kEveryDesignLimit designs.
TEST(ReportRun, AnOptimiserRunDrawsItsTraceAndTheBestDesigns) {
  test::TempDir tmp("ff-report");
  Job job = test::plate_and_puck(tmp.path(), {9, 33}, Method::physical);
  job.gripper.opening_max = 150;
  job.finger.d_f = {};
  for (double d = 9; d <= 33; d += 1) job.finger.d_f.push_back(d);
  job.finger.offset = {-4, -3, -2, -1, 0, 1, 2, 3, 4};
  job.grasp_space.theta = {0.0, 3.1, 0.1};
  job.optimiser.method = "nlopt";
  job.optimiser.max_evaluations = 60;
  job.validate();
  const DesignRun run = run_in(tmp.path(), job);
  ASSERT_TRUE(run.optimiser.has_value());
  const std::size_t n = run.optimiser->evaluations.size();
  ASSERT_GT(n, report::kEveryDesignLimit);
  report::ReportOptions o;
  o.out_dir = tmp / "report";
  const report::ReportFiles files = report::write_report(run.db_path, o);
  const fs::path figs = tmp / "report" / "figures";
  EXPECT_TRUE(fs::exists(figs / "fs_vs_evaluations.svg"));
  EXPECT_TRUE(fs::exists(figs / "fs_vs_evaluations.png"));
  EXPECT_TRUE(fs::exists(figs / "fs_map_d_f_offset.svg"));
  const auto db = store::ResultsStore::open(run.db_path);
  const report::ReportData d = report::load_report_data(*db);
  ASSERT_TRUE(d.optimiser.has_value());
  ASSERT_EQ(d.optimiser->trace.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(d.optimiser->trace[i].design, run.optimiser->evaluations[i].design) << i;
    EXPECT_EQ(d.optimiser->trace[i].objective, run.optimiser->evaluations[i].objective) << i;
  }
  // The drawn designs: the chosen and the best by FS, 40 of them, in design order.
  const std::vector<std::size_t> drawn = report::drawn_designs(d);
  ASSERT_EQ(drawn.size(), report::kEveryDesignLimit);
  EXPECT_TRUE(std::is_sorted(drawn.begin(), drawn.end()));
  ASSERT_TRUE(d.chosen.has_value());
  EXPECT_NE(std::find(drawn.begin(), drawn.end(), *d.chosen), drawn.end());
  double lowest_drawn = 2;
  for (const std::size_t di : drawn) lowest_drawn = std::min(lowest_drawn, d.designs[di].score.value_or(-1.0));
  for (std::size_t di = 0; di < d.designs.size(); ++di) {
    if (std::find(drawn.begin(), drawn.end(), di) == drawn.end()) {
      EXPECT_LE(d.designs[di].score.value_or(-1.0), lowest_drawn + 1e-9) << di;
      EXPECT_FALSE(fs::exists(figs / ("map_puck_" + report::record_stem(d.designs[di]) + ".svg"))) << di;
    }
  }
  std::size_t maps = 0;
  for (const auto& e : fs::directory_iterator(figs)) {
    const std::string f = e.path().filename().string();
    maps += f.rfind("map_puck_", 0) == 0 && e.path().extension() == ".svg" ? 1 : 0;
  }
  EXPECT_EQ(maps, report::kEveryDesignLimit);
  const std::string html = read_text(files.html);
  EXPECT_NE(html.find("evaluated (at most 60) of the 225 the job's ranges give"), std::string::npos);
  EXPECT_NE(html.find("the chosen and the best by FS are drawn, 40 in all"), std::string::npos);
}

TEST(ReportRun, InfeasibleDesignsAreMarkedAndStillDrawn) {
  test::TempDir tmp("ff-report");
  const DesignRun run = run_in(tmp.path(), small_job(tmp.path(), {5, 15, 45}));
  ASSERT_TRUE(run.result.chosen.has_value());
  ASSERT_FALSE(run.result.summaries[2].feasible_for_set);
  report::ReportOptions o;
  o.out_dir = tmp / "report";
  const report::ReportFiles files = report::write_report(run.db_path, o);
  EXPECT_EQ(files.run_id, run.run_id);
  const std::string html = read_text(files.html);
  EXPECT_NE(html.find("<tr class=\"infeasible\"><td>45</td>"), std::string::npos);
  EXPECT_NE(html.find("infeasible: part 'puck' has no feasible grasp"), std::string::npos);
  // The puck on d_f = 45: a grasp figure with no grasp and a map with only rejections.
  const auto db = store::ResultsStore::open(run.db_path);
  const report::ReportData d = report::load_report_data(*db);
  const report::Figure g = report::grasp_figure(d, 1, 2);
  ASSERT_EQ(g.panels.size(), 2u);
  EXPECT_FALSE(g.panels[0].has_grasp);
  EXPECT_FALSE(g.panels[1].has_grasp);
  for (const char* f : {"grasp_puck_df45.svg", "map_puck_df45.svg", "fs_vs_df.svg", "fs_vs_df.png"}) {
    EXPECT_TRUE(fs::exists(tmp / "report" / "figures" / f)) << f;
  }
  // Not a headline figure: SVG only (the page embeds it at 1 pixel per point); no PDF unless asked.
  EXPECT_FALSE(fs::exists(tmp / "report" / "figures" / "grasp_puck_df45.png"));
  EXPECT_FALSE(fs::exists(tmp / "report" / "figures" / "figures.pdf"));
  const std::string chosen_map = "map_puck_df" + report::d_f_stem(run.result.summaries[*run.result.chosen].design.d_f);
  EXPECT_TRUE(fs::exists(tmp / "report" / "figures" / (chosen_map + ".png"))) << chosen_map;
  o.pdf = true;
  const report::ReportFiles with_pdf = report::write_report(run.db_path, o);
  EXPECT_EQ(read_text(tmp / "report" / "figures" / "figures.pdf").rfind("%PDF-", 0), 0u);
  EXPECT_EQ(with_pdf.files.size(), files.files.size() + 1);
  // Every pose of the map came from the store.
  for (const auto& cells : d.parts[1].poses) {
    for (const report::PoseCell& c : cells) EXPECT_TRUE(c.present);
  }
  EXPECT_EQ(d.parts[1].poses[2].size(), d.pose_count());
}

TEST(ReportRun, NoFeasibleDesignSaysWhy) {
  test::TempDir tmp("ff-report");
  const DesignRun run = run_in(tmp.path(), small_job(tmp.path(), {45, 60}));
  ASSERT_FALSE(run.result.chosen.has_value());
  report::ReportOptions o;
  o.out_dir = tmp / "report";
  o.pdf = false;
  const report::ReportFiles files = report::write_report(run.db_path, o);
  const std::string html = read_text(files.html);
  EXPECT_NE(html.find("No fingertip design grasps every part."), std::string::npos);
  EXPECT_NE(html.find("part 'puck' has no feasible grasp"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp / "report" / "figures" / "figures.pdf"));
  EXPECT_TRUE(fs::exists(tmp / "report" / "figures" / "measures.png"));
  EXPECT_FALSE(fs::exists(tmp / "report" / "figures" / "chosen_plate.png"));
}

TEST(ReportRun, LoadsWhatTheRunStored) {
  test::TempDir tmp("ff-report");
  const DesignRun run = run_in(tmp.path(), small_job(tmp.path(), {5, 15}));
  const auto db = store::ResultsStore::open(run.db_path);
  const report::ReportData d = report::load_report_data(*db, run.run_id);
  ASSERT_EQ(d.parts.size(), 2u);
  EXPECT_EQ(d.parts[0].name, "plate");
  EXPECT_EQ(d.parts[0].file, "parts/plate.stl");  // relative to the job's folder
  EXPECT_FALSE(d.parts[0].section.empty());
  EXPECT_EQ(d.theta.size(), run.result.grid.theta.size());
  EXPECT_EQ(d.y_o.size(), run.result.grid.y_o.size());
  ASSERT_EQ(d.designs.size(), 2u);
  ASSERT_TRUE(d.chosen.has_value());
  EXPECT_EQ(*d.chosen, *run.result.chosen);
  for (std::size_t di = 0; di < 2; ++di) {
    for (std::size_t pi = 0; pi < 2; ++pi) {
      const auto& s = run.result.summaries[di].parts[pi];
      const auto& r = d.designs[di].parts[pi];
      EXPECT_EQ(r.feasible, s.feasible);
      ASSERT_EQ(r.best.has_value(), s.best.has_value());
      if (!s.best) continue;
      const PoseOutcome& o = run.result.outcomes.at(pi, di, *s.best);
      EXPECT_EQ(r.best->q_net, o.m.q_net);
      EXPECT_EQ(r.best->theta, run.result.grid.theta_of(*s.best));
      // The map's cell of the best grasp holds the same Q_net and is feasible.
      const report::PoseCell& c = d.parts[pi].poses[di][*s.best];
      EXPECT_EQ(c.check, Check::feasible);
      EXPECT_EQ(c.q_net, o.m.q_net);
    }
  }
  ASSERT_TRUE(d.sensitivity.has_value());
  EXPECT_EQ(d.sensitivity->variants.size(), 8u);
}

TEST(ReportRun, UnfinishedAndMissingRunsAreClearErrors) {
  test::TempDir tmp("ff-report");
  const auto db = store::ResultsStore::open(tmp / "s.db");
  try {
    (void)report::load_report_data(*db);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no finished run"), std::string::npos) << e.what();
  }
  store::RunRecord rec;
  rec.started = "2026-01-01T00:00:00Z";
  rec.version = "x";
  rec.git_revision = "y";
  rec.settings_json = "{}";
  const std::int64_t id = db->begin_run(rec);
  try {
    (void)report::load_report_data(*db, id);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish"), std::string::npos) << e.what();
  }
}

TEST(ReportFigures, ViridisLuminanceRisesMonotonically) {
  double last = -1;
  for (int i = 0; i <= 1000; ++i) {
    const double l = report::luminance(report::viridis(i / 1000.0));
    EXPECT_GT(l, last) << i;
    last = l;
  }
  EXPECT_LT(report::luminance(report::viridis(0)), 0.1);
  EXPECT_GT(report::luminance(report::viridis(1)), 0.8);
}

namespace {

// The renumbering as it was first written, with std::regex: the slow reference.
std::string normalize_svg_ids_regex(const std::string& svg) {
  static const std::regex id(R"((surface|pattern|clip|mask|image|source|linear|radial|filter)(\d+))");
  std::map<std::string, std::string> renamed;
  std::map<std::string, int> next;
  std::string out;
  std::size_t last = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const auto pos = static_cast<std::size_t>(m.position(0));
    const char before = pos > 0 ? svg[pos - 1] : ' ';
    if (before != '"' && before != '#') continue;
    out.append(svg, last, pos - last);
    auto r = renamed.find(m.str(0));
    if (r == renamed.end()) r = renamed.emplace(m.str(0), m.str(1) + std::to_string(++next[m.str(1)])).first;
    out += r->second;
    last = pos + static_cast<std::size_t>(m.length(0));
  }
  out.append(svg, last, std::string::npos);
  return out;
}

}  // namespace

// The one-pass renumbering against the regex it replaced: every figure of a run with its ids
// shifted as another process would number them, and 20,000 seeded strings of id-like tokens
// (ids after '"', '#' or neither, words without digits, ids at the very start and end).
TEST(ReportFigures, SvgIdRenumberingMatchesTheRegexReference) {
  test::TempDir tmp("ff-report");
  const DesignRun run = run_in(tmp.path(), small_job(tmp.path(), {5, 15}));
  const auto db = store::ResultsStore::open(run.db_path);
  const report::ReportData d = report::load_report_data(*db);
  std::size_t figures = 0, shifted = 0;
  for (const report::Figure& f : report::report_figures(d)) {
    const std::string svg = report::render_svg(f);
    // Another process's numbering: every id's number plus 40.
    std::string other;
    static const std::regex num(R"((["#](?:surface|pattern|clip|mask|image|source|linear|radial|filter))(\d+))");
    std::size_t last = 0;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), num); it != std::sregex_iterator(); ++it) {
      other.append(svg, last, static_cast<std::size_t>(it->position(0)) - last);
      other += (*it)[1].str() + std::to_string(std::stoi((*it)[2].str()) + 40);
      last = static_cast<std::size_t>(it->position(0) + it->length(0));
      ++shifted;
    }
    other.append(svg, last, std::string::npos);
    EXPECT_EQ(report::normalize_svg_ids(other), normalize_svg_ids_regex(other)) << f.name;
    EXPECT_EQ(report::normalize_svg_ids(other), svg) << f.name;
    ++figures;
  }
  EXPECT_GT(figures, 10u);
  EXPECT_GT(shifted, 40u);
  const std::vector<std::string> tokens = {"surface", "clip", "image", "mask", "pattern", "source", "linear",
                                           "radial", "filter", "surfac", "7", "12", "0", "\"", "#", "url(#",
                                           " id=\"", "x", "-", "\"clip", "#surface3", "glyph0-1", "\n"};
  std::mt19937 rng(16);
  std::uniform_int_distribution<std::size_t> pick(0, tokens.size() - 1), len(0, 40);
  for (int k = 0; k < 20000; ++k) {
    std::string s;
    for (std::size_t n = len(rng); n > 0; --n) s += tokens[pick(rng)];
    ASSERT_EQ(report::normalize_svg_ids(s), normalize_svg_ids_regex(s)) << s;
  }
}

TEST(ReportFigures, SvgIsTheSameInAnyOrderAndProcess) {
  test::TempDir tmp("ff-report");
  const DesignRun run = run_in(tmp.path(), small_job(tmp.path(), {5, 15}));
  const auto db = store::ResultsStore::open(run.db_path);
  const report::ReportData d = report::load_report_data(*db);
  const std::string a = report::render_svg(report::map_figure(d, 0, 0));
  (void)report::render_svg(report::fs_figure(d));
  (void)report::render_png(report::grasp_figure(d, 1, 1));
  const std::string b = report::render_svg(report::map_figure(d, 0, 0));
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("id=\"surface1\""), std::string::npos);
  EXPECT_EQ(report::render_png(report::grasp_figure(d, 0, 1)), report::render_png(report::grasp_figure(d, 0, 1)));
  // PDF: the date given is the one written, so the same run gives the same bytes.
  const report::Figure f = report::fs_figure(d);
  EXPECT_EQ(report::render_pdf({&f}, "2026-01-01T00:00:00Z"), report::render_pdf({&f}, "2026-01-01T00:00:00Z"));
}

TEST(ReportFigures, FileStems) {
  EXPECT_EQ(report::file_stem("skew plate/2"), "skew_plate_2");
  EXPECT_EQ(report::d_f_stem(31), "31");
  EXPECT_EQ(report::d_f_stem(12.5), "12p5");
}

// design --verify's section, from a verify.json attachment with injected outcomes (the trials
// themselves are tests/sim/verify_test.cpp's): the plate held only by its second grasp, the
// puck by none; the report says which grasp to use and which part no grasp held.
TEST(ReportRun, VerifySectionNamesTheGraspToUseAndThePartsNoGraspHeld) {
  test::TempDir tmp("ff-report");
  const DesignRun run = run_in(tmp.path(), small_job(tmp.path(), {15}));
  ASSERT_TRUE(run.result.chosen.has_value());
  Verification v = plan_verification(run.result, {"plate", "puck"}, VerifySettings{});
  ASSERT_EQ(v.designs.size(), 1u);
  ASSERT_GE(v.designs[0].parts[0].grasps.size(), 2u);
  ASSERT_GE(v.designs[0].parts[1].grasps.size(), 1u);
  for (VerifiedPart& p : v.designs[0].parts) {
    for (VerifiedGrasp& g : p.grasps) {
      g.simulated = true;
      g.failed_phase = "load";
    }
  }
  v.designs[0].parts[0].grasps[1].held = true;
  v.designs[0].parts[0].grasps[1].failed_phase.clear();
  v.grip_force = 70;
  v.load = 5;
  v.cycles = 5;
  choose_verified(v);
  const nlohmann::json file{{"schema", 1}, {"verification", verification_json(v)}};
  store::ResultsStore::open(run.db_path)->put_attachment(run.run_id, "verify.json", file.dump());
  report::ReportOptions o;
  o.out_dir = tmp / "report";
  o.pdf = false;
  const std::string html = read_text(report::write_report(run.db_path, o).html);
  EXPECT_NE(html.find("<section class=\"verify\" id=\"verify\">"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"#verify\">Verified design</a>"), std::string::npos);
  EXPECT_NE(html.find("plate: its analytic best grasp failed; use the verified grasp"), std::string::npos);
  EXPECT_NE(html.find("(its rank 2 by Q<sub>net</sub>)"), std::string::npos);
  EXPECT_NE(html.find("puck: no simulated grasp held (its best grasp failed in load); its grasp is the analytic best."),
            std::string::npos);
  EXPECT_NE(html.find("1 part held), the analytic choice."), std::string::npos);
}

}  // namespace
}  // namespace fingerforge
