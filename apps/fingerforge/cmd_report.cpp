// fingerforge report DB [--run ID] --out DIR: re-draw a finished run's report from the
// results store alone, without recomputing (issue 5 item 1).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/pipeline/pipeline.hpp"
#include "fingerforge/report/report.hpp"

namespace fingerforge::cli {

namespace {

struct ReportArgs {
  std::string db;
  std::int64_t run = 0;
  std::string out;
  bool pdf = false;
  bool no_pdf = false;
};

}  // namespace

// The report of a run just finished (validate): the library's (pipeline.hpp).
bool write_run_report(const std::filesystem::path& db, std::int64_t run_id, const std::filesystem::path& out_dir,
                      std::string& line, bool pdf) {
  return fingerforge::write_run_report(db, run_id, out_dir, line, pdf);
}

void add_report_command(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Draw the report of a finished run from its results store: report.html and figures/ (SVG; PNG for the headline figures; PDF with --pdf)");
  cmd->add_option("db", a->db, "the results store (OUT/fingerforge.db of a design run)")->required();
  cmd->add_option("--run", a->run, "the run to draw (default: the latest finished one)");
  cmd->add_option("--out", a->out, "output folder for report.html and figures/")->required();
  cmd->add_flag("--pdf", a->pdf, "also write figures/figures.pdf, every figure a page");
  cmd->add_flag("--no-pdf", a->no_pdf, "no figures/figures.pdf (the default; kept for scripts written before --pdf)");
  cmd->callback([a] {
    report::ReportOptions o;
    o.out_dir = a->out;
    if (a->run != 0) o.run_id = a->run;
    o.pdf = a->pdf && !a->no_pdf;
    const report::ReportFiles files = report::write_report(std::filesystem::path(a->db), o);
    std::printf("report of run %lld in %s (%zu figures in %s)\n", static_cast<long long>(files.run_id),
                files.html.string().c_str(), files.figures, (std::filesystem::path(a->out) / "figures").string().c_str());
  });
}

}  // namespace fingerforge::cli
