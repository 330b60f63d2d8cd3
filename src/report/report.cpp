// The report end to end: read the run from the store, draw every figure once into SVG,
// PNG where a PNG is wanted (and one PDF on request), write figures/ and report.html.
#include "fingerforge/report/report.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <system_error>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"

namespace fingerforge::report {

namespace fs = std::filesystem;

namespace {

void make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir.string() + ": cannot create the report folder" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
}

// Figure files of an earlier report in the same folder that this one does not write.
bool ours(const fs::path& p) { return is_report_figure_file(p.filename().string()); }

}  // namespace

bool is_headline_figure(const ReportData& d, const std::string& name) {
  if (name.rfind("grasp_", 0) != 0 && name.rfind("map_", 0) != 0) return true;
  if (!d.chosen) return false;
  for (const PartData& p : d.parts) {
    if (name == "map_" + file_stem(p.name) + "_" + record_stem(d.designs[*d.chosen])) return true;
  }
  return false;
}

std::vector<std::size_t> drawn_designs(const ReportData& d) {
  std::vector<std::size_t> all(d.designs.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  if (all.size() <= kEveryDesignLimit) return all;
  // The best first: the chosen, then by FS rounded as the choice rounds it, then in design order.
  auto r9 = [&](std::size_t i) { return d.designs[i].score ? std::round(*d.designs[i].score * 1e9) : -1.0; };
  std::stable_sort(all.begin(), all.end(), [&](std::size_t a, std::size_t b) {
    const bool ca = d.chosen && *d.chosen == a, cb = d.chosen && *d.chosen == b;
    if (ca != cb) return ca;
    return r9(a) > r9(b);
  });
  all.resize(kEveryDesignLimit);
  std::sort(all.begin(), all.end());
  return all;
}

std::vector<Figure> report_figures(const ReportData& d) {
  std::vector<Figure> f;
  if (d.optimiser) f.push_back(optimiser_figure(d));
  if (d.finger_settings.beyond_d_f()) {
    for (Figure& m : fs_pair_figures(d)) f.push_back(std::move(m));
  } else {
    f.push_back(fs_figure(d));
  }
  if (d.chosen) {
    for (std::size_t pi = 0; pi < d.parts.size(); ++pi) f.push_back(chosen_grasp_figure(d, pi));
  }
  f.push_back(measures_figure(d));
  f.push_back(sensitivity_figure(d));
  if (auto v = validation_agreement_figure(d)) f.push_back(std::move(*v));
  const std::vector<std::size_t> drawn = drawn_designs(d);
  for (std::size_t pi = 0; pi < d.parts.size(); ++pi) {
    for (const std::size_t di : drawn) {
      f.push_back(grasp_figure(d, pi, di));
      f.push_back(map_figure(d, pi, di));
    }
  }
  return f;
}

ReportFiles write_report(const store::ResultsStore& db, const ReportOptions& o) {
  ReportData d = load_report_data(db, o.run_id);
  make_dir(o.out_dir);
  const fs::path fig_dir = o.out_dir / "figures";
  make_dir(fig_dir);
  const std::vector<Figure> figures = report_figures(d);

  ReportFiles out;
  out.run_id = d.run.id;
  out.figures = figures.size();
  // The headline figures (everything but the "every design" section's, plus the chosen
  // design's maps, which the chosen section shows) are written as SVG and PNG, and
  // report.html embeds that PNG. The "every design" section's figures are written as SVG
  // only and embedded at 1 pixel per point (they are shown small there): a PNG file of
  // each would be most of the report's time and no one prints ninety maps.
  std::vector<char> headline(figures.size(), 0);
  for (std::size_t i = 0; i < figures.size(); ++i) headline[i] = is_headline_figure(d, figures[i].name) ? 1 : 0;
  std::vector<std::string> embed(figures.size());
  std::vector<std::string> errors(figures.size());
  std::string pdf_error;
  const fs::path pdf_path = fig_dir / "figures.pdf";
  // Each figure is its own Cairo surface, so they render in parallel; the bytes do not
  // depend on the order.
  tbb::task_group tasks;
  if (o.pdf) {
    tasks.run([&] {
      try {
        std::vector<const Figure*> all;
        for (const Figure& f : figures) all.push_back(&f);
        write_file(pdf_path, render_pdf(all, d.run.started));
      } catch (const std::exception& e) {
        pdf_error = e.what();
      }
    });
  }
  tbb::parallel_for(std::size_t{0}, figures.size(), [&](std::size_t i) {
    try {
      const Figure& f = figures[i];
      write_file(fig_dir / (f.name + ".svg"), render_svg(f));
      if (headline[i]) {
        embed[i] = render_png(f, o.png_scale);
        write_file(fig_dir / (f.name + ".png"), embed[i]);
      } else {
        embed[i] = render_png(f, 1.0);
      }
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  tasks.wait();
  for (const std::string& e : errors) {
    if (!e.empty()) throw InputError(e);
  }
  if (!pdf_error.empty()) throw InputError(pdf_error);
  for (std::size_t i = 0; i < figures.size(); ++i) {
    out.files.push_back(fig_dir / (figures[i].name + ".svg"));
    if (headline[i]) out.files.push_back(fig_dir / (figures[i].name + ".png"));
  }
  if (o.pdf) out.files.push_back(pdf_path);
  const std::set<fs::path> written(out.files.begin(), out.files.end());
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fig_dir, ec)) {
    if (e.is_regular_file() && ours(e.path()) && !written.count(e.path())) fs::remove(e.path(), ec);
  }
  if (o.before_page) {
    o.before_page();
    read_finger_files(db, d.run.id, d);
  }
  out.html = o.out_dir / "report.html";
  write_file(out.html, report_html(d, figures, embed));
  return out;
}

ReportFiles write_report(const fs::path& db_path, const ReportOptions& o) {
  std::error_code ec;
  if (!fs::is_regular_file(db_path, ec)) {
    throw InputError(db_path.string() + ": no results store there (expected the fingerforge.db of a design run)");
  }
  const auto db = store::ResultsStore::open(db_path);
  return write_report(*db, o);
}

}  // namespace fingerforge::report
