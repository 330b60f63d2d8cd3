// Issue 13, answers a designer can act on: an output folder holds only the outputs of the
// run its result.json describes; a progress bar with an ETA on a terminal; exit status 3
// when no design is feasible; command-line errors in the documented form with status 2;
// warnings that name their part; a summary whose columns and counts read right.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "progress.hpp"
#include "run_text.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A folder with parts/rect.stl (60 × 40 × 15 mm) and a one-part job over it.
class Outputs : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_.path() / "parts");
    write_stl_binary(test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15), dir_ / "parts/rect.stl");
  }
  fs::path job(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    test::write_text(p, text);
    return p;
  }
  fs::path rect_job(const std::string& name, const std::string& d_f, const std::string& extra = "") {
    return job(name, extra + "finger: {d_f: " + d_f + "}\nparts:\n  - {name: rect, file: parts/rect.stl, mass: 100}\n");
  }
  static double chosen_d_f(const fs::path& out) {
    const json j = json::parse(test::read_text(out / "result.json"));
    return j.at("chosen").at("d_f").get<double>();
  }
  test::TempDir dir_{"ff-outputs"};
};

// --- Defect 2: a rerun into the same folder leaves nothing of the previous run's outputs.

TEST_F(Outputs, Defect2_RerunWithoutFingersAndReportRemovesThePreviousRunsFingersAndReport) {
  const fs::path t2 = dir_ / "t2";
  const auto first = test::run_fingerforge("design " + q(rect_job("j17.yaml", "[17]")) + " --out " + q(t2));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(chosen_d_f(t2), 17.0);
  if (!fs::exists(t2 / "fingers" / "finger2.stl")) GTEST_SKIP() << "built without OpenCASCADE: no finger files";
  ASSERT_TRUE(fs::exists(t2 / "report.html"));
  ASSERT_TRUE(fs::is_directory(t2 / "figures"));
  // A validation of the d_f = 17 run, and the user's own files.
  test::write_text(t2 / "validation.json", "{\"d_f\": 17}\n");
  test::write_text(t2 / "notes.txt", "my notes\n");
  test::write_text(t2 / "fingers" / "print-settings.txt", "0.2 mm layers\n");

  const auto r = test::run_fingerforge("design " + q(rect_job("j13.yaml", "[13]")) + " --out " + q(t2) +
                                       " --no-fingers --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(chosen_d_f(t2), 13.0);
  for (const char* f : {"finger1.step", "finger1.stl", "finger1.3mf", "finger2.step", "finger2.stl", "finger2.3mf",
                        "preview.png", "fingers.json"}) {
    EXPECT_FALSE(fs::exists(t2 / "fingers" / f)) << "fingers/" << f << " of the d_f = 17 run is still there";
  }
  EXPECT_FALSE(fs::exists(t2 / "report.html"));
  EXPECT_FALSE(fs::exists(t2 / "figures")) << "the old report's figures folder is still there";
  EXPECT_FALSE(fs::exists(t2 / "validation.json"));
  // What fingerforge did not write stays, and so does the store with both runs.
  EXPECT_EQ(test::read_text(t2 / "notes.txt"), "my notes\n");
  EXPECT_EQ(test::read_text(t2 / "fingers" / "print-settings.txt"), "0.2 mm layers\n");
  EXPECT_TRUE(fs::exists(t2 / "fingerforge.db"));
  EXPECT_NE(r.out.find("(run 2 in "), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("removed the previous run's fingers/, report.html, figures/ and validation.json (this run "
                       "writes none of them)\n"),
            std::string::npos)
      << r.err;
  // Nothing left to remove: nothing said.
  const auto again = test::run_fingerforge("design " + q(dir_ / "j13.yaml") + " --out " + q(t2) +
                                           " --no-fingers --no-report");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err.find("removed"), std::string::npos) << again.err;
}

TEST(OutputsLibrary, Defect2_RemovePreviousOutputsTouchesOnlyWhatFingerforgeWrites) {
  test::TempDir dir("ff-outputs");
  const fs::path& d = dir.path();
  fs::create_directories(d / "fingers");
  fs::create_directories(d / "figures");
  for (const char* f : {"fingers/finger1.stl", "fingers/finger2.3mf", "fingers/preview.png", "fingers/mine.stl",
                        "report.html", "figures/map_rect_df13.png", "figures/figures.pdf", "figures/logo.png",
                        "validation.json", "fingerforge.db", "result.json", "notes.txt"}) {
    test::write_text(d / f, "x");
  }
  // This run writes its fingers: they stay; the report and validation.json go.
  RunOutputs w;
  w.fingers = true;
  EXPECT_EQ(remove_previous_outputs(d, w), (std::vector<std::string>{"report.html", "figures/", "validation.json"}));
  EXPECT_TRUE(fs::exists(d / "fingers/finger1.stl"));
  EXPECT_FALSE(fs::exists(d / "report.html"));
  EXPECT_FALSE(fs::exists(d / "figures/map_rect_df13.png"));
  EXPECT_FALSE(fs::exists(d / "figures/figures.pdf"));
  EXPECT_TRUE(fs::exists(d / "figures/logo.png")) << "a user's file in figures/ was removed";
  w.fingers = false;
  EXPECT_EQ(remove_previous_outputs(d, w), std::vector<std::string>{"fingers/"});
  EXPECT_FALSE(fs::exists(d / "fingers/finger1.stl"));
  EXPECT_FALSE(fs::exists(d / "fingers/preview.png"));
  EXPECT_TRUE(fs::exists(d / "fingers/mine.stl"));
  for (const char* f : {"fingerforge.db", "result.json", "notes.txt"}) EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_TRUE(remove_previous_outputs(d, w).empty());
  EXPECT_EQ(removed_outputs_line({"fingers/", "report.html"}),
            "removed the previous run's fingers/ and report.html (this run writes neither)");
  EXPECT_EQ(removed_outputs_line({"validation.json"}),
            "removed the previous run's validation.json (this run does not write it)");
  EXPECT_EQ(removed_outputs_line({}), "");
}

// --- Defect 3: the progress bar's estimate of the time left.

TEST(Progress, Defect3_EtaIsFormattedFromElapsedDoneAndTotal) {
  using cli::format_eta;
  EXPECT_EQ(format_eta(10.0, 1, 10), "eta 1m30s");   // 10 s a step, 9 left
  EXPECT_EQ(format_eta(83.0, 50, 100), "eta 1m23s");
  EXPECT_EQ(format_eta(3.0, 3, 10), "eta 7s");
  EXPECT_EQ(format_eta(0.2, 1, 2), "eta 1s");        // rounded up: 0 s only at the end
  EXPECT_EQ(format_eta(65.0, 1, 2), "eta 1m05s");
  EXPECT_EQ(format_eta(3600.0, 1, 3), "eta 2h00m");
  EXPECT_EQ(format_eta(7385.0, 1, 2), "eta 2h03m");
  EXPECT_EQ(format_eta(1e9, 1, 2), "eta 99h59m");
  EXPECT_EQ(format_eta(5.0, 0, 10), "eta --");       // no pace yet
  EXPECT_EQ(format_eta(5.0, 10, 10), "");
}

// On a terminal (a pseudo-terminal from util-linux `script`) design draws the bar with an
// estimate; with --quiet, or when stderr is not a terminal, nothing.
TEST_F(Outputs, Defect3_DesignShowsProgressWithEtaOnATerminalOnly) {
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "util-linux script is not installed";
  // A finer θ grid, so that the search lasts long enough for a redraw after the first.
  const fs::path j = rect_job("fine.yaml", "[11, 17, 25]", "grasp_space: {theta: {from: 0, to: 6.28, step: 0.005}}\n");
  const auto tty = [&](const std::string& more) {
    return test::run_command("script -q -e -c \"'" + test::fingerforge_exe() + "' design " + q(j) + " --out " +
                             q(dir_ / "o") + " --no-fingers --no-report --threads 1" + more + "\" /dev/null");
  };
  const auto r = tty("");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("search  ["), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\\(\\d+/\\d+\\) eta \\d+(h\\d\\dm|m\\d\\ds|s)"))) << r.out;
  const auto quiet = tty(" --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.out << quiet.err;
  EXPECT_EQ(quiet.out.find(") eta "), std::string::npos) << quiet.out;
  EXPECT_EQ(quiet.out.find("search  ["), std::string::npos) << quiet.out;
  const auto pipe = test::run_fingerforge("design " + q(j) + " --out " + q(dir_ / "o") + " --no-fingers --no-report");
  ASSERT_EQ(pipe.exit_code, 0) << pipe.err;
  EXPECT_EQ(pipe.err.find(") eta "), std::string::npos) << pipe.err;
  EXPECT_EQ(pipe.err.find("search  ["), std::string::npos) << pipe.err;
}

// --- Defect 4: no feasible design is its own exit status, after the summary.

TEST_F(Outputs, Defect4_NoFeasibleDesignExitsWithStatus3AfterItsSummary) {
  fs::create_directories(dir_.path() / "parts");
  write_stl_binary(test::box_mesh(8, 8, 8, Vec3(-4, -4, 0)), dir_ / "parts/tiny.stl");
  const fs::path j = job("tiny.yaml", "grasp_space: {depth: 4}\nfinger: {d_f: [30]}\n"
                                      "parts:\n  - {name: tiny, file: parts/tiny.stl, mass: 5}\n");
  const auto r = test::run_fingerforge("design " + q(j) + " --out " + q(dir_ / "o"));
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("no fingertip design grasps every part: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("results in "), std::string::npos) << "the closing line is printed before the exit: " << r.out;
  EXPECT_EQ(r.err.find("error"), std::string::npos) << r.err;
  const json res = json::parse(test::read_text(dir_ / "o" / "result.json"));
  EXPECT_TRUE(res.at("chosen").is_null());
  // A feasible run still exits 0.
  const auto ok = test::run_fingerforge("design " + q(rect_job("ok.yaml", "[11]")) + " --out " + q(dir_ / "ok") +
                                        " --no-fingers --no-report");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// --- Defect 5: every command-line error as "fingerforge: error: …" with status 2.

TEST(CommandLine, Defect5_OptionErrorsPrintTheDocumentedFormAndExit2) {
  const auto expect = [](const std::string& args, const std::string& what) {
    const auto r = test::run_fingerforge(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("fingerforge: error: ", 0), 0u) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": one line\n" << r.err;
  };
  expect("validate", "validate: RESULT_DIR is required (the folder of a design run)");   // missing argument
  expect("design job.yaml --threads x", "design: --threads: expected a whole number, found 'x' (see fingerforge design --help)");  // a bad number
  expect("design job.yaml --frobnicate", "design: The following argument was not expected: --frobnicate");
  expect("report", "report: db is required");
  expect("desing job.yaml",
         "unknown command 'desing'; did you mean 'design'? (commands: inspect, parts, demo, quality, design, finger, "
         "report, bench, validate; see fingerforge --help)");
  expect("frobnicate", "unknown command 'frobnicate' (commands: inspect,");
  expect("", "A subcommand is required");
  expect("--frobnicate", "unknown option '--frobnicate': before the command only --help and --version are understood");
  expect("--threads 2 design", "unknown option '--threads'");
  // Help and version still print and exit 0.
  for (const char* ok : {"--help", "design --help", "validate --help", "--version"}) {
    const auto r = test::run_fingerforge(ok);
    EXPECT_EQ(r.exit_code, 0) << ok << "\n" << r.err;
    EXPECT_FALSE(r.out.empty()) << ok;
    EXPECT_EQ(r.err.find("error"), std::string::npos) << ok << "\n" << r.err;
  }
}

// --- Defect 6: a part's load warnings name the part.

TEST_F(Outputs, Defect6_LoadWarningsNameTheirPart) {
  TriangleMesh m = test::box_mesh(60, 40, 15, Vec3(-30, -20, 0));
  m.triangles.push_back(m.triangles[0]);
  m.triangles.push_back(m.triangles[5]);
  write_stl_binary(m, dir_ / "parts/housing.stl");
  const fs::path j = job("dup.yaml", "finger: {d_f: [11]}\nparts:\n  - {name: housing, file: parts/housing.stl, mass: 80}\n"
                                     "  - {name: rect, file: parts/rect.stl, mass: 100}\n");
  const auto r = test::run_fingerforge("design " + q(j) + " --out " + q(dir_ / "o") + " --no-fingers --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: housing: dropped 2 duplicate faces"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning: dropped"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("rect:"), std::string::npos) << "rect has no warnings: " << r.err;
}

// --- Defect 7: the summary's columns line up for long names, counts are in English, and the
// closing line gives the whole time and each stage's.

TEST_F(Outputs, Defect7_SummaryAlignsLongNamesAndCountsInEnglish) {
  const std::string long_name = "gearbox_housing_left_rev_b_v12";  // 30 characters
  ASSERT_EQ(long_name.size(), 30u);
  fs::copy_file(dir_ / "parts/rect.stl", dir_ / "parts/long.stl");
  // One pose (θ = 0, y_o = 0), one design: feasible on the rectangle (|y_o| + d_f/2 ≤ 20 mm).
  const std::string grid = "grasp_space: {theta: {from: 0, to: 0, step: 0.1}, y_o: {from: 0, to: 0, step: 1}}\n";
  const fs::path two = job("two.yaml", grid + "finger: {d_f: [11]}\nparts:\n  - {name: " + long_name +
                                           ", file: parts/long.stl, mass: 100}\n  - {name: box, file: parts/rect.stl, mass: 100}\n");
  const auto r = test::run_fingerforge("design " + q(two) + " --out " + q(dir_ / "o2") + " --no-fingers");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(2 parts, 1 design, 1 pose each)\n"), std::string::npos) << r.out;
  std::istringstream in(r.out);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.find("theta = ") != std::string::npos) rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 2u) << r.out;
  EXPECT_EQ(rows[0].rfind("  " + long_name + " theta = ", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("  box" + std::string(28, ' ') + "theta = ", 0), 0u) << rows[1];
  EXPECT_EQ(rows[0].find("theta = "), rows[1].find("theta = "));
  EXPECT_EQ(rows[0].find(": Q_net"), rows[1].find(": Q_net"));
  for (const std::string& row : rows) {
    EXPECT_EQ(row.substr(row.size() - std::string("; 1 feasible grasp").size()), "; 1 feasible grasp") << row;
  }
  // The closing line: the whole wall time, then every stage's.
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("results in .* \\(run 1 in .*; 2 rows computed, 0 reused\\) in (\\d+\\.\\d\\d) s \\(load "
                        "\\d+\\.\\d\\d s, search \\d+\\.\\d\\d s, store \\d+\\.\\d\\d s, outputs \\d+\\.\\d\\d s, "
                        "report \\d+\\.\\d\\d s\\)\n")))
      << r.out;
  // One part: singular.
  const fs::path one = job("one.yaml", grid + "finger: {d_f: [11]}\nparts:\n  - {name: box, file: parts/rect.stl, mass: 100}\n");
  const auto r1 = test::run_fingerforge("design " + q(one) + " --out " + q(dir_ / "o1") + " --no-fingers --no-report");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.out.find("(1 part, 1 design, 1 pose each)\n"), std::string::npos) << r1.out;
  EXPECT_NE(r1.out.find("; 1 row computed, 0 reused) in "), std::string::npos) << r1.out;
}

TEST(RunText, Defect7_StageTimesGiveTheWholeAndEachStage) {
  StageTimes t;
  t.load_s = 0.1, t.search_s = 0.09, t.store_s = 0.2, t.output_s = 0.05;
  cli::StageSeconds extra;
  extra.fingers = 1.2;
  extra.report = 0.7;
  EXPECT_EQ(cli::stage_times_text(2.314, t, extra),
            "2.31 s (load 0.10 s, search 0.09 s, store 0.20 s, outputs 0.05 s, fingers 1.20 s, report 0.70 s)");
  EXPECT_EQ(cli::stage_times_text(0.5, t, {}), "0.50 s (load 0.10 s, search 0.09 s, store 0.20 s, outputs 0.05 s)");
}

}  // namespace
}  // namespace fingerforge
