#pragma once
// The report's figures (issue 5 item 2). A Figure is a size and a drawing routine on a
// Cairo context in points (1/72 in; one CSS pixel in report.html); SVG, PNG and PDF are
// rendered from that one routine. Colours are chosen to survive greyscale printing: the
// continuous scale is viridis (luminance rises monotonically), categories differ by marker,
// dash and hatch as well as by colour.
#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/core/types.hpp"
#include "fingerforge/report/data.hpp"

typedef struct _cairo cairo_t;  // NOLINT: Cairo's own declaration, so that cairo.h stays out of this header

namespace fingerforge::report {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0 … 1
};
// Viridis at t ∈ [0, 1] (clamped): dark blue-violet to yellow, luminance monotone.
[[nodiscard]] Rgb viridis(double t);
// Relative luminance (Rec. 709 weights on sRGB values), what a greyscale printer keeps.
[[nodiscard]] double luminance(const Rgb& c);

// The contact markers' fill, used nowhere else inside a grasp panel (the pixel test looks for it).
inline constexpr Rgb kContactMarker{0.839, 0.071, 0.490};  // #d6127d
inline constexpr double kContactMarkerRadius = 3.6;         // pt

// Where a grasp panel draws frame O: the point (x, y) mm lands at
// (u0 + scale·(x − cx), v0 − scale·(y − cy)) pt in the figure (y up in O, down on the page).
struct PanelMap {
  double u0 = 0, v0 = 0;   // pt, the centre of the view
  double cx = 0, cy = 0;   // mm, the frame-O point drawn at the centre
  double scale = 1;        // pt per mm
  [[nodiscard]] Vec2 to_pt(double x_mm, double y_mm) const { return {u0 + scale * (x_mm - cx), v0 - scale * (y_mm - cy)}; }
};

// One grasp drawn in a figure: which it is, where its frame-O view lies and its plot box.
struct GraspPanel {
  std::size_t part = 0, design = 0;
  bool worst = false;                      // the worst feasible grasp (else the best)
  PanelMap map;
  double box_u = 0, box_v = 0, box_w = 0, box_h = 0;  // the plot area (pt)
  bool has_grasp = false;                  // false: "no feasible grasp" drawn instead
};

struct Figure {
  std::string name;        // file stem in figures/, e.g. "grasp_housing_df31"
  std::string caption;     // one sentence: what it shows (alt text and caption in report.html)
  std::string title;       // the title line drawn at its top (grasp, chosen and map figures)
  double width = 0, height = 0;  // pt
  std::function<void(cairo_t*)> draw;
  std::vector<GraspPanel> panels;  // grasp figures only
};

inline constexpr double kPngScale = 2.0;  // PNG pixels per point

// The figure as SVG text, deterministic: the same figure gives the same bytes in any
// process (Cairo's per-process surface ids are renumbered).
[[nodiscard]] std::string render_svg(const Figure& f);
// Cairo's per-process surface, pattern and clip ids in an SVG renumbered in order of first
// appearance (what render_svg applies).
[[nodiscard]] std::string normalize_svg_ids(const std::string& svg);
// PNG bytes, round(width·scale) × round(height·scale) pixels, white background.
[[nodiscard]] std::string render_png(const Figure& f, double scale = kPngScale);
// One PDF with each figure on its own page; `date` (ISO 8601) is written as its creation
// date, so the same run gives the same bytes.
[[nodiscard]] std::string render_pdf(const std::vector<const Figure*>& figures, const std::string& date);

// A safe file stem: letters, digits, '-', '_' kept, anything else '_'.
[[nodiscard]] std::string file_stem(const std::string& name);
// "31", "12.5": a design's d_f in a file name.
[[nodiscard]] std::string d_f_stem(double d_f);
// "d_{f} = 31 mm" in the figures' markup, with a design beyond d_f's parameters (its label).
struct DesignRecord;
[[nodiscard]] std::string design_text(const DesignRecord& ds);
// Its figures' stem ("df31", or DesignRecord::stem beyond d_f).
[[nodiscard]] std::string record_stem(const DesignRecord& ds);

// The figures (names in docs/report.md).
// FS against d_f with each part's best Q_net, infeasible designs marked, the chosen one
// highlighted (the paper's Figs. 19–20).
[[nodiscard]] Figure fs_figure(const ReportData& d);
// A run beyond d_f (issue 17 §5): for each pair of the design parameters that take more than
// one value (with d_f when only one other does), a heat map of the best FS over the other
// parameters, the chosen design's cell ringed: "fs_map_<p>_<q>" (p, q of d_f, offset, tips_1,
// d_1, tip_depth). None for a run that searches d_f alone.
[[nodiscard]] std::vector<Figure> fs_pair_figures(const ReportData& d);
// optimiser: nlopt (issue 17 §3): each evaluated design's FS in evaluation order and the best so
// far: "fs_vs_evaluations". Only for a run with d.optimiser.
[[nodiscard]] Figure optimiser_figure(const ReportData& d);
// The designs whose grasps and pose maps the report draws per part ("Every design, per part"),
// in design order: every design of a run of at most kEveryDesignLimit, else the chosen and the
// best by FS up to that many (a grid of 8,526 designs or an optimiser's hundreds would be 10^4
// figures no one reads; the table lists every design).
inline constexpr std::size_t kEveryDesignLimit = 40;
[[nodiscard]] std::vector<std::size_t> drawn_designs(const ReportData& d);
// One part on one design: its best and its worst feasible grasp side by side (Figs. 16–18).
[[nodiscard]] Figure grasp_figure(const ReportData& d, std::size_t part, std::size_t design);
// One part: the chosen design's best grasp, large.
[[nodiscard]] Figure chosen_grasp_figure(const ReportData& d, std::size_t part);
// One part on one design: every pose over (θ, y_o) coloured by Q_net, rejected poses by
// the check that rejected them, the best (and the worst) grasp marked.
[[nodiscard]] Figure map_figure(const ReportData& d, std::size_t part, std::size_t design);
// The four measures and Q_net of each part's best grasp on the chosen design.
[[nodiscard]] Figure measures_figure(const ReportData& d);
// Where measures_figure writes a bar's value (pt, y down): above the bar whose top is at
// `bar_top`, or just above the Q_net bar at `q_net_y` when it would cross that bar; `top`
// and `bottom` bound its white box.
struct MeasureLabel {
  double baseline = 0, top = 0, bottom = 0;
};
[[nodiscard]] MeasureLabel measure_label(double bar_top, double q_net_y);
// FS of every design under the search's weights and under each weight moved by ±0.1,
// each row's chosen design marked.
[[nodiscard]] Figure sensitivity_figure(const ReportData& d);
// From the run's validation.json (fingerforge validate), when it has an "agreement" block: each
// measure's Kendall τ-b against the trials with its bootstrap interval, and the simulated least
// holding force against F_req (validate --find-grip-force). nullopt without one.
[[nodiscard]] std::optional<Figure> validation_agreement_figure(const ReportData& d);

}  // namespace fingerforge::report
