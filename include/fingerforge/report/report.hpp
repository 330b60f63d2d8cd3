#pragma once
// The design report (issue 5): OUT/report.html, one self-contained page (every figure an
// inline data: URI, no network access), and the same figures as SVG files in OUT/figures/
// (the headline ones also as PNG; all of them in one PDF on request), drawn from the
// results store alone so that
// any finished run can be re-drawn without recomputing. The same run gives the same bytes
// in every file, apart from the provenance line of report.html. docs/report.md.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/report/data.hpp"
#include "fingerforge/report/figure.hpp"
#include "fingerforge/store/store.hpp"

namespace fingerforge::report {

struct ReportOptions {
  std::filesystem::path out_dir = "report";  // report.html and figures/ go here
  std::optional<std::int64_t> run_id;        // default: the latest finished run
  bool pdf = false;                          // figures/figures.pdf, every figure a page
  double png_scale = kPngScale;              // PNG pixels per point
  // Called once the figures are drawn, before report.html is written; the page's printable
  // fingers are then read from the store again. design writes the fingers beside the
  // figures and waits for them here (pipeline.cpp). Empty: nothing waited for.
  std::function<void()> before_page;
};

struct ReportFiles {
  std::int64_t run_id = 0;
  std::filesystem::path html;                 // out_dir/report.html
  std::vector<std::filesystem::path> files;   // everything written into figures/, in report order
  std::size_t figures = 0;                    // figures drawn (each as SVG; the headline ones as PNG too)
};

// A headline figure (every figure but the "every design, per part" section's, plus the
// chosen design's maps) is written as SVG and PNG and embedded as that PNG; the others are
// written as SVG only and embedded at 1 pixel per point.
[[nodiscard]] bool is_headline_figure(const ReportData& d, const std::string& name);

// Every figure of the report, in the order report.html shows them.
[[nodiscard]] std::vector<Figure> report_figures(const ReportData& d);

// report.html's text. `png` holds each figure's PNG bytes (same order as `figures`),
// embedded as data: URIs.
[[nodiscard]] std::string report_html(const ReportData& d, const std::vector<Figure>& figures,
                                      const std::vector<std::string>& png);

// Reads the run from the store and writes the report. InputError naming the store, the run
// or the output path when one of them is unusable (e.g. out_dir below a regular file).
ReportFiles write_report(const store::ResultsStore& db, const ReportOptions& options);
// The same from a store file, which must exist (it is never created here).
ReportFiles write_report(const std::filesystem::path& db_path, const ReportOptions& options);

}  // namespace fingerforge::report
