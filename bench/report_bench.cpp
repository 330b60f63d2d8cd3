// Where the report's time goes (issue 16), per kind of figure, on one thread: the SVG, the
// PNG at 2 pixels per point (the headline figures' files) and at 1 (the "every design"
// section's embedded copies), with their sizes; and reading the run from the store.
//
//   fingerforge design JOB --out OUT --no-report && build/dev/bench/report_bench OUT/fingerforge.db
//
// The figures recorded are in docs/performance.md ("The report").
#include <array>
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "fingerforge/report/report.hpp"
#include "fingerforge/store/store.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  using namespace fingerforge;
  if (argc != 2) {
    std::fprintf(stderr, "usage: report_bench OUT/fingerforge.db (the store of a finished design run)\n");
    return 2;
  }
  try {
    const auto db = store::ResultsStore::open(argv[1]);
    auto t0 = Clock::now();
    const report::ReportData d = report::load_report_data(*db);
    const double load = since(t0);
    t0 = Clock::now();
    const std::vector<report::Figure> figures = report::report_figures(d);
    const double layout = since(t0);
    std::printf("read the run %.3f s, lay out %zu figures %.3f s\n", load, figures.size(), layout);
    struct Kind {
      int n = 0;
      double svg_s = 0, png2_s = 0, png1_s = 0;
      double svg_b = 0, png2_b = 0, png1_b = 0;
    };
    std::map<std::string, Kind> kinds;
    double total = 0;
    for (const report::Figure& f : figures) {
      Kind& k = kinds[f.name.substr(0, f.name.find('_'))];
      t0 = Clock::now();
      const std::string svg = report::render_svg(f);
      k.svg_s += since(t0);
      t0 = Clock::now();
      const std::string png2 = report::render_png(f, 2.0);
      k.png2_s += since(t0);
      t0 = Clock::now();
      const std::string png1 = report::render_png(f, 1.0);
      k.png1_s += since(t0);
      ++k.n;
      k.svg_b += static_cast<double>(svg.size());
      k.png2_b += static_cast<double>(png2.size());
      k.png1_b += static_cast<double>(png1.size());
    }
    std::printf("%-12s %4s %9s %9s %9s %10s %10s %10s\n", "figure", "n", "SVG s", "PNG 2x s", "PNG 1x s", "SVG kB", "PNG 2x kB",
                "PNG 1x kB");
    for (const auto& [name, k] : kinds) {
      std::printf("%-12s %4d %9.3f %9.3f %9.3f %10.0f %10.0f %10.0f\n", name.c_str(), k.n, k.svg_s, k.png2_s, k.png1_s,
                  k.svg_b / k.n / 1e3, k.png2_b / k.n / 1e3, k.png1_b / k.n / 1e3);
      total += k.svg_s + k.png2_s + k.png1_s;
    }
    std::printf("every figure in every form, one thread: %.3f s\n", total);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "report_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
