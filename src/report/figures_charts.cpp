// The chart figures: FS against d_f (the paper's Figs. 19–20), the Q_net map over the
// pose grid, the measures of the best grasps, and the weight sensitivity.
#include <algorithm>
#include <cmath>
#include <optional>

#include "canvas.hpp"
#include "fingerforge/report/figure.hpp"

namespace fingerforge::report {

using namespace draw;

namespace {

struct Point {
  double x, y;
};

// Strokes a line through at(0) … at(n − 1), broken where at(i) gives no point.
template <class At>
void broken_line(cairo_t* cr, std::size_t n, At&& at) {
  bool pen = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<Point> p = at(i);
    if (!p) {
      pen = false;
      continue;
    }
    if (pen) {
      cairo_line_to(cr, p->x, p->y);
    } else {
      cairo_move_to(cr, p->x, p->y);
    }
    pen = true;
  }
  cairo_stroke(cr);
}

std::string mm_text(double v) { return fmt("%g", v) + " mm"; }

// Part i of n: a colour, a marker and a dash, so that lines differ without colour too.
Rgb part_colour(std::size_t i, std::size_t n) {
  return viridis(n <= 1 ? 0.35 : 0.02 + 0.80 * static_cast<double>(i) / static_cast<double>(n - 1));
}
Marker part_marker(std::size_t i) {
  static constexpr Marker m[] = {Marker::circle, Marker::square, Marker::triangle, Marker::diamond,
                                 Marker::triangle_down, Marker::star};
  return m[i % 6];
}
int part_dash(std::size_t i) { return 1 + static_cast<int>(i % 4); }

// The swatch of a rejected pose in the map (fill, hatch), by check id.
struct CellStyle {
  Rgb fill;
  Rgb ink;
  Hatch hatch;
};
CellStyle reject_style(Check check) {
  switch (check) {
    case Check::no_contact: return {kWhite, kWhite, Hatch::none};
    case Check::contact_feasibility: return {{0.87, 0.87, 0.87}, {0.87, 0.87, 0.87}, Hatch::none};
    case Check::base_collision: return {{0.87, 0.87, 0.87}, {0.40, 0.40, 0.40}, Hatch::diagonal};
    case Check::stroke: return {{0.87, 0.87, 0.87}, {0.40, 0.40, 0.40}, Hatch::horizontal};
    case Check::finger_collision: return {{0.87, 0.87, 0.87}, {0.40, 0.40, 0.40}, Hatch::diagonal};  // base collision's place
    case Check::hold: return {{0.80, 0.80, 0.80}, {0.30, 0.30, 0.30}, Hatch::back_diagonal};  // after force closure
    default: return {{0.70, 0.70, 0.70}, {0.25, 0.25, 0.25}, Hatch::cross};  // force closure
  }
}

// A cell's slot in a count by check (a value beyond the known checks counts as the last).
std::size_t slot(Check c) { return std::min<std::size_t>(static_cast<std::size_t>(c), kNumChecks - 1); }

void colour_bar(cairo_t* cr, double x, double y, double w, double h, double lo, double hi, const std::string& label) {
  const int n = 64;
  for (int i = 0; i < n; ++i) {
    const double t0 = static_cast<double>(i) / n;
    cairo_rectangle(cr, x, y + h - (t0 + 1.0 / n) * h, w, h / n + 0.3);
    set(cr, viridis(t0 + 0.5 / n));
    cairo_fill(cr);
  }
  set(cr, kAxis);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, x, y, w, h);
  cairo_stroke(cr);
  const auto t = ticks(lo, hi, 4);
  const double step = t.size() > 1 ? t[1] - t[0] : 1;
  set(cr, kText);
  for (double v : t) {
    if (v < lo - 1e-12 || v > hi + 1e-12) continue;
    const double py = y + h - (v - lo) / (hi - lo) * h;
    set(cr, kAxis);
    cairo_move_to(cr, x + w, py);
    cairo_line_to(cr, x + w + 3, py);
    cairo_stroke(cr);
    set(cr, kText);
    text(cr, x + w + 5, py, tick_label(v, step), 9, Align::left, VAlign::middle);
  }
  text(cr, x, y - 8, label, 10, Align::left, VAlign::baseline, true);
}

}  // namespace

// ---------------------------------------------------------------------------------------
namespace {

// A legend's entry of a black line: `length` long from (x, y), `width` wide, its label at label_x.
void legend_line(cairo_t* cr, double x, double y, double length, double width, double label_x,
                 const std::string& label) {
  set(cr, kBlack);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + length, y);
  cairo_stroke(cr);
  set(cr, kText);
  text(cr, label_x, y, label, 9.5, Align::left, VAlign::middle);
}

// A chosen cell's ring: black on white, inside the cell (u, v, w, h).
void ring_cell(cairo_t* cr, double u, double v, double w, double h) {
  set(cr, kWhite);
  cairo_set_line_width(cr, 4.0);
  cairo_rectangle(cr, u + 1.5, v + 1.5, w - 3, h - 3);
  cairo_stroke(cr);
  set(cr, kBlack);
  cairo_set_line_width(cr, 2.0);
  cairo_rectangle(cr, u + 1.5, v + 1.5, w - 3, h - 3);
  cairo_stroke(cr);
}

// The design parameters a heat map can take, with their names and how to read them off a design.
struct Param {
  const char* key;    // "d_f", …: the figure name's
  const char* axis;   // the axis title, in the figures' markup
  double (*of)(const Design&);
};
const Param kParams[] = {
    {"d_f", "d_{f} (mm)", [](const Design& p) { return p.d_f; }},
    {"offset", "offset of finger 1's tips (mm)", [](const Design& p) { return p.offset; }},
    {"tips_1", "tips on finger 1", [](const Design& p) { return static_cast<double>(p.tips_1); }},
    {"d_1", "d_{1} (mm; 0: one tip)", [](const Design& p) { return p.d_1; }},
    {"tip_depth", "h_{t} (mm)", [](const Design& p) { return p.tip_depth; }},
};

// The parameter's value of a design as a map's cell: the value itself for a grid run; for an
// optimiser run (whose designs lie anywhere in the ranges) the nearest value of the grid the job's
// range gives, so that each cell holds the best FS of the designs evaluated in it.
double cell_of(const ReportData& d, const Param& p, const Design& x) {
  const double v = p.of(x);
  if (!d.optimiser) return v;
  const std::string key = p.key;
  const FingerSettings& f = d.finger_settings;
  const std::vector<double>& values = key == "d_f" ? f.d_f
                                      : key == "offset" ? f.offset.values
                                      : key == "tip_depth" ? f.tip_depth.values
                                      : key == "d_1" && !f.d_1.values.empty() ? f.d_1.values
                                      : key == "d_1" && x.tips_1 == 2 ? f.d_f
                                                                      : f.tips_1.values;
  const double step = smallest_step(values);
  if (key == "tips_1" || !(step > 0) || (key == "d_1" && x.tips_1 != 2)) return v;
  const double lo = *std::min_element(values.begin(), values.end());
  return lo + std::round((v - lo) / step) * step;
}

std::vector<double> values_of(const ReportData& d, const Param& p) {
  std::vector<double> v;
  for (const DesignRecord& ds : d.designs) v.push_back(cell_of(d, p, ds.params));
  // An optimiser run's maps span the job's whole ranges of d_f, offset and h_t, evaluated or not.
  const std::string key = p.key;
  if (d.optimiser && v.size() > 1) {
    const FingerSettings& f = d.finger_settings;
    const std::vector<double>* all = key == "d_f" ? &f.d_f
                                     : key == "offset" ? &f.offset.values
                                     : key == "tip_depth" ? &f.tip_depth.values
                                                          : nullptr;
    if (all) v.insert(v.end(), all->begin(), all->end());
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

std::vector<Figure> fs_pair_figures(const ReportData& d) {
  std::vector<const Param*> varying;
  for (const Param& p : kParams) {
    if (values_of(d, p).size() > 1) varying.push_back(&p);
  }
  if (varying.size() == 1 && std::string(varying[0]->key) != "d_f") varying.insert(varying.begin(), &kParams[0]);
  std::vector<Figure> out;
  for (std::size_t a = 0; a < varying.size(); ++a) {
    for (std::size_t b = a + 1; b < varying.size(); ++b) {
      const Param& px = *varying[a];
      const Param& py = *varying[b];
      const std::vector<double> xs = values_of(d, px), ys = values_of(d, py);
      // The best FS of each cell over the other parameters, and the designs that reach it.
      std::vector<std::optional<double>> best(xs.size() * ys.size());
      for (const DesignRecord& ds : d.designs) {
        if (!ds.score) continue;
        const auto i = static_cast<std::size_t>(std::lower_bound(xs.begin(), xs.end(), cell_of(d, px, ds.params)) - xs.begin());
        const auto j = static_cast<std::size_t>(std::lower_bound(ys.begin(), ys.end(), cell_of(d, py, ds.params)) - ys.begin());
        std::optional<double>& c = best[j * xs.size() + i];
        if (!c || *ds.score > *c) c = *ds.score;
      }
      std::optional<std::pair<std::size_t, std::size_t>> chosen;
      if (d.chosen) {
        const Design& p = d.designs[*d.chosen].params;
        chosen = std::pair(static_cast<std::size_t>(std::lower_bound(xs.begin(), xs.end(), cell_of(d, px, p)) - xs.begin()),
                           static_cast<std::size_t>(std::lower_bound(ys.begin(), ys.end(), cell_of(d, py, p)) - ys.begin()));
      }
      double lo = 1, hi = 0;
      for (const auto& c : best) {
        if (c) lo = std::min(lo, *c), hi = std::max(hi, *c);
      }
      if (lo > hi) lo = 0, hi = 1;
      if (hi - lo < 1e-6) lo = std::max(0.0, hi - 0.05);
      const double cw = std::clamp(560.0 / static_cast<double>(xs.size()), 16.0, 64.0);
      const double ch = std::clamp(300.0 / static_cast<double>(ys.size()), 16.0, 40.0);
      const double pu = 86, pv = 46, pw = cw * static_cast<double>(xs.size()), ph = ch * static_cast<double>(ys.size());
      Figure f;
      f.name = std::string("fs_map_") + px.key + "_" + py.key;
      f.caption = std::string("The best fingertip score FS over the other design parameters for each pair of ") +
                  px.axis + " and " + py.axis + "; hatched cells have no design feasible for every part; the chosen "
                  "design's cell is ringed." +
                  (d.optimiser ? " The optimiser's designs are binned to the cells of the job's ranges; a hatched cell "
                                 "may also be one it did not evaluate."
                               : "");
      f.width = pu + pw + 120;
      f.height = pv + ph + 64;
      f.draw = [&d, xs, ys, best, chosen, lo, hi, cw, ch, pu, pv, pw, ph, &px, &py](cairo_t* cr) {
        title(cr, 16, 12, std::string("Best FS over ") + px.axis + " × " + py.axis);
        for (std::size_t j = 0; j < ys.size(); ++j) {
          for (std::size_t i = 0; i < xs.size(); ++i) {
            const double u = pu + cw * static_cast<double>(i), v = pv + ph - ch * static_cast<double>(j + 1);
            cairo_rectangle(cr, u, v, cw, ch);
            const auto& c = best[j * xs.size() + i];
            if (c) {
              const Rgb col = viridis((*c - lo) / (hi - lo));
              set(cr, col);
              cairo_fill(cr);
              if (cw >= 30 && ch >= 16) {
                set(cr, luminance(col) > 0.45 ? kBlack : kWhite);
                text(cr, u + cw / 2, v + ch / 2, fmt("%.3f", *c), 7.5, Align::center, VAlign::middle);
              }
            } else {
              fill_hatched(cr, {0.93, 0.93, 0.93}, {0.6, 0.6, 0.6}, Hatch::diagonal, 5);
            }
          }
        }
        if (chosen) {
          const double u = pu + cw * static_cast<double>(chosen->first);
          const double v = pv + ph - ch * static_cast<double>(chosen->second + 1);
          ring_cell(cr, u, v, cw, ch);
        }
        set(cr, kAxis);
        cairo_set_line_width(cr, 0.8);
        cairo_rectangle(cr, pu, pv, pw, ph);
        cairo_stroke(cr);
        set(cr, kText);
        const std::size_t every_x = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(24.0 / cw)));
        for (std::size_t i = 0; i < xs.size(); i += every_x) {
          text(cr, pu + cw * (static_cast<double>(i) + 0.5), pv + ph + 5, fmt("%g", xs[i]), 8.5, Align::center,
               VAlign::top);
        }
        for (std::size_t j = 0; j < ys.size(); ++j) {
          text(cr, pu - 6, pv + ph - ch * (static_cast<double>(j) + 0.5), fmt("%g", ys[j]), 8.5, Align::right,
               VAlign::middle);
        }
        text(cr, pu + pw / 2, pv + ph + 22, px.axis, 10, Align::center, VAlign::top);
        text_up(cr, 18, pv + ph / 2, py.axis, 10, false);
        colour_bar(cr, pu + pw + 30, pv + 6, 12, std::max(60.0, ph - 12), lo, hi, "FS");
        (void)d;
      };
      out.push_back(std::move(f));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
Figure optimiser_figure(const ReportData& d) {
  Figure f;
  f.name = "fs_vs_evaluations";
  f.caption = "The optimiser's designs in the order it evaluated them (issue 17 §3): each feasible design's FS (a dot "
              "per design, by finger 1's tips; the polish's outlined), the best FS so far (the line), and the designs "
              "not feasible for every part (crosses along the foot).";
  f.width = 820;
  f.height = 420;
  f.draw = [&d](cairo_t* cr) {
    const OptimiserData& o = *d.optimiser;
    const std::size_t n = o.trace.size();
    title(cr, 16, 12, "Fingertip score against the designs evaluated (" + o.algorithm + " then " + o.polish + ")");
    double lo = 1, hi = 0;
    for (const OptimiserEvaluationRecord& e : o.trace) {
      if (e.fs) lo = std::min(lo, *e.fs), hi = std::max(hi, *e.fs);
    }
    if (lo > hi) lo = 0, hi = 1;
    lo = std::max(0.0, std::floor((lo - 0.04) * 10) / 10);
    hi = std::min(1.0, std::ceil((hi + 0.04) * 10) / 10);
    if (hi - lo < 0.2) hi = std::min(1.0, lo + 0.2);
    const double pu = 66, pv = 44, pw = 520, ph = 300;
    Axes ax = make_axes(pu, pv, pw, ph, 0, static_cast<double>(std::max<std::size_t>(n, 1)) + 1, lo, hi, 8, 6);
    draw_axes(cr, ax, "designs evaluated", "FS (–)", true, 10);
    cairo_save(cr);
    cairo_rectangle(cr, pu, pv, pw, ph);
    cairo_clip(cr);
    const Rgb one = part_colour(0, 2), two = part_colour(1, 2);
    for (std::size_t i = 0; i < n; ++i) {
      const OptimiserEvaluationRecord& e = o.trace[i];
      const double x = ax.x(static_cast<double>(i + 1));
      const Rgb c = e.design.tips_1 == 2 ? two : one;
      if (e.fs) {
        marker(cr, Marker::circle, x, ax.y(*e.fs), 2.6, c, e.stage == "polish" ? kBlack : c, 0.8);
      } else {
        marker(cr, Marker::cross, x, pv + ph - 7, 2.6, c, c, 1.0);
      }
    }
    // The best FS so far: a step line from the first feasible design on.
    set(cr, kBlack);
    cairo_set_line_width(cr, 2.2);
    std::optional<double> best;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& fs = o.trace[i].fs;
      if (!fs || (best && *fs <= *best)) continue;
      const double x = ax.x(static_cast<double>(i + 1));
      if (best) {
        cairo_line_to(cr, x, ax.y(*best));
        cairo_line_to(cr, x, ax.y(*fs));
      } else {
        cairo_move_to(cr, x, ax.y(*fs));
      }
      best = *fs;
    }
    if (best) {
      cairo_line_to(cr, ax.x(static_cast<double>(n)), ax.y(*best));
      cairo_stroke(cr);
    }
    cairo_restore(cr);
    double lx = pu + pw + 22, ly = pv + 8;
    set(cr, kText);
    text(cr, lx, ly, "Legend", 10.5, Align::left, VAlign::middle, true);
    ly += 20;
    const bool counts = d.finger_settings.tips_1.values.size() > 1;
    for (int t = 1; t <= 2; ++t) {
      if (!counts && d.finger_settings.tips_1.front() != t) continue;
      marker(cr, Marker::circle, lx + 13, ly, 3.0, t == 2 ? two : one, t == 2 ? two : one, 0.8);
      set(cr, kText);
      text(cr, lx + 34, ly, std::string("FS, finger 1 with ") + (t == 2 ? "2 tips" : "1 tip"), 9.5, Align::left,
           VAlign::middle);
      ly += 19;
    }
    marker(cr, Marker::circle, lx + 13, ly, 3.0, kWhite, kBlack, 0.8);
    set(cr, kText);
    text(cr, lx + 34, ly, "evaluated by the polish", 9.5, Align::left, VAlign::middle);
    ly += 19;
    legend_line(cr, lx, ly, 26, 2.2, lx + 34, "best FS so far");
    ly += 19;
    marker(cr, Marker::cross, lx + 13, ly, 3.0, kBlack, kWorst, 1.2);
    set(cr, kText);
    text(cr, lx + 34, ly, "infeasible for the set", 9.5, Align::left, VAlign::middle);
    ly += 28;
    text(cr, lx, ly, fmt("%.0f", static_cast<double>(n)) + " of " + fmt("%.0f", o.grid_designs) + " grid designs",
         10.5, Align::left, VAlign::middle, true);
    if (best) text(cr, lx, ly + 17, "best FS = " + fmt("%.4f", *best), 10.5, Align::left, VAlign::middle, true);
  };
  return f;
}

Figure fs_figure(const ReportData& d) {
  Figure f;
  f.name = "fs_vs_df";
  f.caption = "Fingertip score FS and each part's best Q_{net} against the design parameter d_{f}; hatched designs are "
              "infeasible for the set, the highlighted one is chosen.";
  f.width = 820;
  f.height = 440;
  f.draw = [&d, W = f.width, H = f.height](cairo_t* cr) {
    const std::size_t np = d.parts.size(), nd = d.designs.size();
    title(cr, 16, 12, "Fingertip score against the design parameter d_{f} (paper Figs. 19–20)");
    double lo = 1, hi = 0;
    for (const DesignRecord& ds : d.designs) {
      if (ds.score) {
        lo = std::min(lo, *ds.score);
        hi = std::max(hi, *ds.score);
      }
      for (const PartDesignRecord& p : ds.parts) {
        if (p.best) {
          lo = std::min(lo, p.best->q_net);
          hi = std::max(hi, p.best->q_net);
        }
      }
    }
    if (lo > hi) {
      lo = 0;
      hi = 1;
    }
    lo = std::max(0.0, std::floor((lo - 0.04) * 10) / 10);
    hi = std::min(1.0, std::ceil((hi + 0.04) * 10) / 10);
    if (hi - lo < 0.2) hi = std::min(1.0, lo + 0.2);
    double x0 = d.designs.empty() ? 0 : d.designs.front().d_f, x1 = x0;
    for (const DesignRecord& ds : d.designs) {
      x0 = std::min(x0, ds.d_f);
      x1 = std::max(x1, ds.d_f);
    }
    double spacing = 0;  // the smallest gap between designs
    for (std::size_t i = 1; i < nd; ++i) {
      const double gap = std::abs(d.designs[i].d_f - d.designs[i - 1].d_f);
      if (gap > 0 && (spacing == 0 || gap < spacing)) spacing = gap;
    }
    if (!(spacing > 0)) spacing = 2;
    const double pad = std::max({1.0, spacing * 0.6, (x1 - x0) * 0.04});
    const double pu = 66, pv = 44, pw = 520, ph = 320;
    Axes ax = make_axes(pu, pv, pw, ph, x0 - pad, x1 + pad, lo, hi, 8, 6);
    if (nd <= 20) {
      ax.xt.clear();
      for (const DesignRecord& ds : d.designs) ax.xt.push_back(ds.d_f);
      ax.xstep = spacing == std::round(spacing) ? 1 : 0.1;
    }
    const double band = std::max(std::min(spacing * 0.8, 2.0) * pw / (ax.x.hi - ax.x.lo), 10.0);
    // Bands first: the chosen design and the infeasible ones.
    for (std::size_t di = 0; di < nd; ++di) {
      const double x = ax.x(d.designs[di].d_f);
      if (!d.designs[di].feasible_for_set) {
        cairo_rectangle(cr, x - band / 2, pv, band, ph);
        fill_hatched(cr, {0.93, 0.93, 0.93}, {0.60, 0.60, 0.60}, Hatch::diagonal, 5);
      } else if (d.chosen && *d.chosen == di) {
        cairo_rectangle(cr, x - band / 2, pv, band, ph);
        set(cr, kHighlight);
        cairo_fill(cr);
      }
    }
    draw_axes(cr, ax, "fingertip design parameter d_{f} (mm)", "FS and best Q_{net} (–)", true, 10);
    cairo_save(cr);
    cairo_rectangle(cr, pu, pv, pw, ph);
    cairo_clip(cr);
    // Each part's best Q_net: its own line, broken where the part has no feasible grasp.
    for (std::size_t pi = 0; pi < np; ++pi) {
      const Rgb c = part_colour(pi, np);
      set(cr, c);
      cairo_set_line_width(cr, 1.4);
      dashes(cr, part_dash(pi));
      broken_line(cr, nd, [&](std::size_t di) -> std::optional<Point> {
        const auto& b = d.designs[di].parts[pi].best;
        if (!b) return std::nullopt;
        return Point{ax.x(d.designs[di].d_f), ax.y(b->q_net)};
      });
      dashes(cr, 0);
      for (std::size_t di = 0; di < nd; ++di) {
        const auto& b = d.designs[di].parts[pi].best;
        if (b) marker(cr, part_marker(pi), ax.x(d.designs[di].d_f), ax.y(b->q_net), 3.3, c, kBlack, 0.7);
      }
    }
    // FS: the thick black line, only where the design is feasible for the set.
    set(cr, kBlack);
    cairo_set_line_width(cr, 2.6);
    broken_line(cr, nd, [&](std::size_t di) -> std::optional<Point> {
      if (!d.designs[di].score) return std::nullopt;
      return Point{ax.x(d.designs[di].d_f), ax.y(*d.designs[di].score)};
    });
    for (std::size_t di = 0; di < nd; ++di) {
      if (d.designs[di].score) marker(cr, Marker::circle, ax.x(d.designs[di].d_f), ax.y(*d.designs[di].score), 3.6, kBlack, kBlack);
    }
    for (std::size_t di = 0; di < nd; ++di) {
      if (!d.designs[di].feasible_for_set) {
        marker(cr, Marker::cross, ax.x(d.designs[di].d_f), pv + ph - 9, 4.5, kBlack, kWorst, 2.0);
      }
    }
    if (d.chosen) {
      const DesignRecord& c = d.designs[*d.chosen];
      const double x = ax.x(c.d_f), y = ax.y(*c.score);
      cairo_set_line_width(cr, 2.2);
      set(cr, kBlack);
      cairo_arc(cr, x, y, 8.5, 0, 2 * M_PI);
      cairo_stroke(cr);
    }
    cairo_restore(cr);

    // Legend.
    double lx = pu + pw + 22, ly = pv + 8;
    set(cr, kText);
    text(cr, lx, ly, "Legend", 10.5, Align::left, VAlign::middle, true);
    ly += 20;
    set(cr, kBlack);
    cairo_set_line_width(cr, 2.6);
    cairo_move_to(cr, lx, ly);
    cairo_line_to(cr, lx + 26, ly);
    cairo_stroke(cr);
    marker(cr, Marker::circle, lx + 13, ly, 3.6, kBlack, kBlack);
    set(cr, kText);
    text(cr, lx + 34, ly, "FS (mean of best Q_{net})", 9.5, Align::left, VAlign::middle);
    ly += 19;
    for (std::size_t pi = 0; pi < np; ++pi) {
      const Rgb c = part_colour(pi, np);
      set(cr, c);
      cairo_set_line_width(cr, 1.4);
      dashes(cr, part_dash(pi));
      cairo_move_to(cr, lx, ly);
      cairo_line_to(cr, lx + 26, ly);
      cairo_stroke(cr);
      dashes(cr, 0);
      marker(cr, part_marker(pi), lx + 13, ly, 3.3, c, kBlack, 0.7);
      set(cr, kText);
      text(cr, lx + 34, ly, d.parts[pi].name + ": best Q_{net}", 9.5, Align::left, VAlign::middle);
      ly += 19;
    }
    ly += 4;
    cairo_rectangle(cr, lx, ly - 7, 26, 14);
    fill_hatched(cr, {0.93, 0.93, 0.93}, {0.60, 0.60, 0.60}, Hatch::diagonal, 5);
    marker(cr, Marker::cross, lx + 13, ly, 4.0, kBlack, kWorst, 2.0);
    set(cr, kText);
    text(cr, lx + 34, ly, "design infeasible for the set", 9.5, Align::left, VAlign::middle);
    ly += 21;
    cairo_rectangle(cr, lx, ly - 7, 26, 14);
    set(cr, kHighlight);
    cairo_fill(cr);
    set(cr, kBlack);
    cairo_set_line_width(cr, 2.0);
    cairo_arc(cr, lx + 13, ly, 6, 0, 2 * M_PI);
    cairo_stroke(cr);
    set(cr, kText);
    text(cr, lx + 34, ly, "chosen design (max FS)", 9.5, Align::left, VAlign::middle);
    if (d.chosen) {
      const DesignRecord& c = d.designs[*d.chosen];
      ly += 26;
      text(cr, lx, ly, "chosen: d_{f} = " + mm_text(c.d_f), 10.5, Align::left, VAlign::middle, true);
      text(cr, lx, ly + 17, "FS = " + fmt("%.4f", *c.score), 10.5, Align::left, VAlign::middle, true);
    } else {
      ly += 26;
      text(cr, lx, ly, "no design grasps every part", 10.5, Align::left, VAlign::middle, true);
    }
    (void)W;
    (void)H;
  };
  return f;
}

// ---------------------------------------------------------------------------------------
namespace {

// The pose map's plot area (pt) before downsampling: at most this wide and tall.
constexpr double kMapWidth = 560, kMapHeight = 250;

// Poses per drawn cell along one axis of n poses over `span` pt: 1 while each gets 2 pt,
// else the fewest that keep the drawn cells at 2 pt or more (so a 1000-step θ range is
// drawn as 250 cells of 4 poses, and the figure stays under 2000 px wide).
std::size_t map_poses_per_cell(std::size_t n, double span) {
  const auto most = static_cast<std::size_t>(span / 2.0);
  if (n <= most) return 1;
  return (n + most - 1) / most;
}

// The grid of drawn cells (θ-major like the poses): each cell shows its best feasible pose
// (highest Q_net), else the check that rejected most of its poses (ties: the earlier
// check), else (no pose of it in the store) it is missing.
std::vector<PoseCell> downsample(const std::vector<PoseCell>& poses, std::size_t nt, std::size_t ny, std::size_t bt,
                                 std::size_t by) {
  const std::size_t mt = (nt + bt - 1) / bt, my = (ny + by - 1) / by;
  std::vector<PoseCell> cells(mt * my);
  for (std::size_t ti = 0; ti < mt; ++ti) {
    for (std::size_t yi = 0; yi < my; ++yi) {
      PoseCell best;
      RejectionCounts rejected{};
      bool feasible = false, any = false;
      for (std::size_t t = ti * bt; t < std::min((ti + 1) * bt, nt); ++t) {
        for (std::size_t y = yi * by; y < std::min((yi + 1) * by, ny); ++y) {
          const std::size_t k = t * ny + y;
          if (k >= poses.size() || !poses[k].present) continue;
          const PoseCell& c = poses[k];
          any = true;
          if (c.check == Check::feasible) {
            if (!feasible || c.q_net > best.q_net) best = c;
            feasible = true;
          } else {
            ++rejected[slot(c.check)];
          }
        }
      }
      if (any && !feasible) {
        best.present = true;
        best.check = Check::no_contact;
        for (int c = 2; c < kNumChecks; ++c) {
          if (rejected[c] > at(rejected, best.check)) best.check = static_cast<Check>(c);
        }
      }
      cells[ti * my + yi] = best;
    }
  }
  return cells;
}

}  // namespace

Figure map_figure(const ReportData& d, std::size_t pi, std::size_t di) {
  const PartData& part = d.parts[pi];
  const DesignRecord& ds = d.designs[di];
  const PartDesignRecord& pr = ds.parts[pi];
  const std::size_t nt = d.theta.size(), ny = d.y_o.size();
  // A grid too fine for 2 pt per pose is drawn downsampled: bt × by poses per drawn cell.
  const std::size_t bt = map_poses_per_cell(nt, kMapWidth), by = map_poses_per_cell(ny, kMapHeight);
  const std::size_t mt = (nt + bt - 1) / bt, my = (ny + by - 1) / by;  // drawn cells along θ and y_o
  // cw, ch: pt per pose (a drawn cell is bt·cw × by·ch).
  const double cw = std::clamp(kMapWidth / std::max<std::size_t>(1, mt), 2.0, 12.0) / static_cast<double>(bt);
  const double ch = std::clamp(kMapHeight / std::max<std::size_t>(1, my), 2.0, 14.0) / static_cast<double>(by);
  const double pu = 64, pv = 44, pw = cw * static_cast<double>(nt), ph = ch * static_cast<double>(ny);
  Figure f;
  f.name = "map_" + file_stem(part.name) + "_" + record_stem(ds);
  f.caption = part.name + " on " + design_text(ds) + ": every pose (θ, y_{o}) coloured by Q_{net}, rejected poses "
              "by the check that rejected them; the best grasp is ringed.";
  f.title = part.name + " on " + design_text(ds) + ": Q_{net} over the pose grid (" + std::to_string(pr.feasible) +
            " feasible of " + std::to_string(d.pose_count()) + ")";
  if (bt > 1 || by > 1) {
    f.caption += " Drawn downsampled, " + std::to_string(bt) + " θ × " + std::to_string(by) +
                 " y_{o} poses per cell: a cell shows its best feasible pose, else its most common rejection.";
  }
  f.width = pu + pw + 230;
  f.height = pv + ph + 62;
  f.draw = [&d, pi, di, cw, ch, pu, pv, pw, ph, bt, by, mt, my, title_line = f.title](cairo_t* cr) {
    const PartData& part = d.parts[pi];
    const DesignRecord& ds = d.designs[di];
    const PartDesignRecord& pr = ds.parts[pi];
    const std::size_t nt = d.theta.size(), ny = d.y_o.size();
    title(cr, 16, 12, title_line);
    const double dt = nt > 1 ? d.theta[1] - d.theta[0] : 0.1;
    const double dy = ny > 1 ? d.y_o[1] - d.y_o[0] : 1.0;
    const double t0 = nt ? d.theta.front() - dt / 2 : 0, t1 = nt ? d.theta.back() + dt / 2 : 1;
    const double y0 = ny ? d.y_o.front() - dy / 2 : 0, y1 = ny ? d.y_o.back() + dy / 2 : 1;
    Axes ax = make_axes(pu, pv, pw, ph, t0, t1, y0, y1, 8, 5);
    const auto& poses = part.poses[di];
    const std::vector<PoseCell> cells = bt == 1 && by == 1 ? poses : downsample(poses, nt, ny, bt, by);
    // The poses a drawn cell (ti, yi) covers: θ [tb(ti), tb(ti + 1)), y_o [yb(yi), yb(yi + 1)).
    auto tb = [&](std::size_t ti) { return static_cast<double>(std::min(ti * bt, nt)); };
    auto yb = [&](std::size_t yi) { return static_cast<double>(std::min(yi * by, ny)); };
    RejectionCounts count{}, drawn{};
    std::size_t missing = 0, drawn_missing = 0;
    // One path per kind of cell, filled (and hatched) once: a grid has thousands of cells.
    // No antialiasing inside the grid, so that neighbouring cells meet without seams.
    auto cell = [&](std::size_t k) {
      const std::size_t ti = k / my, yi = k % my;
      cairo_rectangle(cr, pu + cw * tb(ti), pv + ph - ch * yb(yi + 1), cw * (tb(ti + 1) - tb(ti)),
                      ch * (yb(yi + 1) - yb(yi)));
    };
    // The cells of one kind as rectangles merged along θ, row by row (a smaller SVG).
    auto runs = [&](auto&& is_kind) {
      for (std::size_t yi = 0; yi < my; ++yi) {
        for (std::size_t ti = 0; ti < mt;) {
          if (!is_kind(cells[ti * my + yi])) {
            ++ti;
            continue;
          }
          std::size_t te = ti;
          while (te < mt && is_kind(cells[te * my + yi])) ++te;
          cairo_rectangle(cr, pu + cw * tb(ti), pv + ph - ch * yb(yi + 1), cw * (tb(te) - tb(ti)),
                          ch * (yb(yi + 1) - yb(yi)));
          ti = te;
        }
      }
    };
    for (const PoseCell& c : poses) {
      if (!c.present) {
        ++missing;
      } else {
        ++count[slot(c.check)];
      }
    }
    for (const PoseCell& c : cells) {
      if (!c.present) {
        ++drawn_missing;
      } else {
        ++drawn[slot(c.check)];
      }
    }
    cairo_save(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (const Check check : d.checks) {
      if (!at(drawn, check)) continue;
      runs([check](const PoseCell& c) { return c.present && c.check == check; });
      const CellStyle s = reject_style(check);
      fill_hatched(cr, s.fill, s.ink, s.hatch, 4);
    }
    if (drawn_missing) {
      runs([](const PoseCell& c) { return !c.present; });
      fill_hatched(cr, kWhite, {0.55, 0.55, 0.55}, Hatch::dots, 3);
    }
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (!cells[k].present || cells[k].check != Check::feasible) continue;
      cell(k);
      set(cr, viridis(cells[k].q_net));
      cairo_fill(cr);
    }
    cairo_restore(cr);
    // Feasible cells outlined, so that they read apart from the greys in greyscale too;
    // not where a cell is under 4 pt, which its outline would fill black.
    set(cr, kBlack);
    cairo_set_line_width(cr, 0.6);
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (!cells[k].present || cells[k].check != Check::feasible) continue;
      const std::size_t ti = k / my, yi = k % my;
      const double w = cw * (tb(ti + 1) - tb(ti)), h = ch * (yb(yi + 1) - yb(yi));
      if ((bt > 1 || by > 1) && (w < 4 || h < 4)) continue;
      cairo_rectangle(cr, pu + cw * tb(ti) + 0.3, pv + ph - ch * yb(yi + 1) + 0.3, w - 0.6, h - 0.6);
    }
    cairo_stroke(cr);
    draw_axes(cr, ax, "gripper angle θ (rad)", "axis offset y_{o} (mm)", false, 10);
    // The best (ring) and the worst (dashed square) feasible grasps.
    auto cell_centre = [&](double theta, double y) {
      return Vec2(ax.x(theta), ax.y(y));
    };
    const double rr = std::max(cw * static_cast<double>(bt), ch * static_cast<double>(by)) * 0.95 + 2;
    if (pr.worst) {
      const Vec2 c = cell_centre(pr.worst->theta, pr.worst->y_o);
      set(cr, kWhite);
      cairo_set_line_width(cr, 3.0);
      cairo_rectangle(cr, c.x() - rr, c.y() - rr, 2 * rr, 2 * rr);
      cairo_stroke(cr);
      set(cr, kWorst);
      cairo_set_line_width(cr, 1.5);
      dashes(cr, 1);
      cairo_rectangle(cr, c.x() - rr, c.y() - rr, 2 * rr, 2 * rr);
      cairo_stroke(cr);
      dashes(cr, 0);
    }
    if (pr.best) {
      const Vec2 c = cell_centre(pr.best->theta, pr.best->y_o);
      set(cr, kWhite);
      cairo_set_line_width(cr, 4.2);
      cairo_arc(cr, c.x(), c.y(), rr, 0, 2 * M_PI);
      cairo_stroke(cr);
      set(cr, kBlack);
      cairo_set_line_width(cr, 2.0);
      cairo_arc(cr, c.x(), c.y(), rr, 0, 2 * M_PI);
      cairo_stroke(cr);
    }

    // Legend: the colour bar, then the checks with their counts.
    const double lx = pu + pw + 24;
    colour_bar(cr, lx, pv + 14, 13, 96, 0, 1, "Q_{net} (–)");
    double ly = pv + 134;
    auto swatch = [&](const CellStyle& s, const std::string& label) {
      cairo_rectangle(cr, lx, ly - 6, 16, 12);
      fill_hatched(cr, s.fill, s.ink, s.hatch, 4);
      set(cr, kAxis);
      cairo_set_line_width(cr, 0.6);
      cairo_rectangle(cr, lx, ly - 6, 16, 12);
      cairo_stroke(cr);
      set(cr, kText);
      text(cr, lx + 22, ly, label, 9, Align::left, VAlign::middle);
      ly += 15;
    };
    set(cr, kText);
    text(cr, lx, ly - 2, "rejected by", 9.5, Align::left, VAlign::baseline, true);
    ly += 12;
    for (const Check c : d.checks) swatch(reject_style(c), std::string(check_label(c)) + " (" + std::to_string(at(count, c)) + ")");
    if (missing) swatch({kWhite, {0.55, 0.55, 0.55}, Hatch::dots}, "not in the store (" + std::to_string(missing) + ")");
    ly += 4;
    set(cr, kBlack);
    cairo_set_line_width(cr, 2.0);
    cairo_arc(cr, lx + 8, ly, 6, 0, 2 * M_PI);
    cairo_stroke(cr);
    set(cr, kText);
    text(cr, lx + 22, ly, "best grasp", 9, Align::left, VAlign::middle);
    ly += 16;
    set(cr, kWorst);
    cairo_set_line_width(cr, 1.5);
    dashes(cr, 1);
    cairo_rectangle(cr, lx + 2, ly - 6, 12, 12);
    cairo_stroke(cr);
    dashes(cr, 0);
    set(cr, kText);
    text(cr, lx + 22, ly, "worst feasible grasp", 9, Align::left, VAlign::middle);
  };
  return f;
}

// ---------------------------------------------------------------------------------------
namespace {

constexpr double kMeasureFont = 7.5;  // pt, the value over each bar
constexpr double kQnetLine = 2.2;     // pt, the Q_net bar's width
constexpr double kQnetHalo = 4.5;     // pt, the width of its white edge

}  // namespace

MeasureLabel measure_label(double bar_top, double q_net_y) {
  // Digits stand 0.73 em tall in DejaVu Sans; the box pads them by 1.2 pt.
  const double asc = 0.73 * kMeasureFont + 1.2, desc = 1.2;
  // The box may cover the bar's white edge (white on white), never the black bar itself.
  double base = bar_top - 3;
  const double line_top = q_net_y - kQnetLine / 2, line_bottom = q_net_y + kQnetLine / 2;
  if (base + desc > line_top && base - asc < line_bottom) base = line_top - desc - 0.3;
  return {base, base - asc, base + desc};
}

Figure measures_figure(const ReportData& d) {
  Figure f;
  f.name = "measures";
  f.caption = "The four measures and Q_{net} of each part's best grasp on the chosen design.";
  const std::size_t np = d.parts.size();
  const double group = 4 * 22 + 26;
  const double pu = 64, pv = 48, pw = std::max(300.0, group * static_cast<double>(np)), ph = 260;
  f.width = pu + pw + 170;
  f.height = pv + ph + 70;
  f.draw = [&d, pu, pv, pw, ph, group](cairo_t* cr) {
    const std::size_t np = d.parts.size();
    static const char* const names[4] = {"Q_{fc} force closure", "Q_{com} COM offset", "Q_{r} robustness",
                                         "Q_{v} wrench volume"};
    const Rgb colours[4] = {viridis(0.05), viridis(0.38), viridis(0.66), viridis(0.93)};
    if (!d.chosen) {
      title(cr, 16, 12, "Measures of each part's best grasp: no design is feasible for every part");
      set(cr, kText);
      text(cr, pu, pv + 40, "No chosen design, so no best grasps to compare.", 11);
      return;
    }
    const DesignRecord& ds = d.designs[*d.chosen];
    title(cr, 16, 12, "Measures of each part's best grasp on the chosen design, " + design_text(ds));
    Axes ax = make_axes(pu, pv, pw, ph, 0, static_cast<double>(np), 0, 1.08, 1, 5);
    ax.xt.clear();
    draw_axes(cr, ax, "", "measure value (–)", true, 10);
    for (std::size_t pi = 0; pi < np; ++pi) {
      const double gx = pu + group * static_cast<double>(pi) + 13 + (pw - group * static_cast<double>(np)) / 2;
      const auto& b = ds.parts[pi].best;
      set(cr, kText);
      text(cr, gx + 44, pv + ph + 16, d.parts[pi].name, 10, Align::center, VAlign::middle, true);
      if (!b) continue;
      const double vals[4] = {b->q_fc, b->q_com, b->q_r, b->q_v};
      for (int k = 0; k < 4; ++k) {
        const double x = gx + 22 * k, y = ax.y(vals[k]);
        cairo_rectangle(cr, x + 1, y, 20, pv + ph - y);
        set(cr, colours[k]);
        cairo_fill_preserve(cr);
        set(cr, kBlack);
        cairo_set_line_width(cr, 0.6);
        cairo_stroke(cr);
      }
      // Q_net: a bar across the group.
      const double y = ax.y(b->q_net);
      set(cr, kWhite);
      cairo_set_line_width(cr, kQnetHalo);
      cairo_move_to(cr, gx - 3, y);
      cairo_line_to(cr, gx + 91, y);
      cairo_stroke(cr);
      set(cr, kBlack);
      cairo_set_line_width(cr, kQnetLine);
      cairo_move_to(cr, gx - 3, y);
      cairo_line_to(cr, gx + 91, y);
      cairo_stroke(cr);
      // The values last, each on a white box so that no grid line runs through it: above its
      // bar, or just above the Q_net bar where that would cross it (issue 13: a measure
      // slightly below Q_net had its value hidden under the bar).
      for (int k = 0; k < 4; ++k) {
        const double x = gx + 22 * k;
        const MeasureLabel l = measure_label(ax.y(vals[k]), y);
        const std::string s = fmt("%.2f", vals[k]);
        const double w = text_width(cr, s, kMeasureFont);
        set(cr, kWhite, 0.85);
        cairo_rectangle(cr, x + 11 - w / 2 - 1.5, l.top, w + 3, l.bottom - l.top);
        cairo_fill(cr);
        set(cr, kText);
        text(cr, x + 11, l.baseline, s, kMeasureFont, Align::center, VAlign::baseline);
      }
      set(cr, kText);
      text(cr, gx + 44, pv + ph + 30, "Q_{net} " + fmt("%.3f", b->q_net), 9, Align::center, VAlign::middle);
    }
    double lx = pu + pw + 22, ly = pv + 10;
    for (int k = 0; k < 4; ++k) {
      cairo_rectangle(cr, lx, ly - 6, 16, 12);
      set(cr, colours[k]);
      cairo_fill_preserve(cr);
      set(cr, kBlack);
      cairo_set_line_width(cr, 0.6);
      cairo_stroke(cr);
      set(cr, kText);
      text(cr, lx + 22, ly, names[k], 9.5, Align::left, VAlign::middle);
      ly += 18;
    }
    legend_line(cr, lx, ly, 16, 2.2, lx + 22, "Q_{net} (weighted sum)");
    ly += 18;
    const Weights& w = d.weights;
    const double wh = w.hold.value_or(0.0);
    text(cr, lx, ly + 4, wh > 0 ? "weights (fc, com, r, v, hold):" : "weights (fc, com, r, v):", 9);
    text(cr, lx, ly + 18,
         fmt("%.3g", w.fc) + ", " + fmt("%.3g", w.com) + ", " + fmt("%.3g", w.r) + ", " + fmt("%.3g", w.v) +
             (wh > 0 ? ", " + fmt("%.3g", wh) : std::string()),
         9);
  };
  return f;
}

// ---------------------------------------------------------------------------------------
Figure sensitivity_figure(const ReportData& d) {
  Figure f;
  f.name = "sensitivity";
  f.caption = "FS of every design under the search's weights and under each weight moved by ±0.1 (the others "
              "rescaled to keep the sum 1); the ringed cell is each row's chosen design.";
  const std::size_t nd = d.designs.size();
  const std::size_t rows = 1 + (d.sensitivity ? d.sensitivity->variants.size() : 0);
  const double cw = std::clamp(600.0 / std::max<std::size_t>(1, nd), 18.0, 44.0), rh = 24;
  const double lu = 16, pu = 252, pv = 62, pw = cw * static_cast<double>(nd), ph = rh * static_cast<double>(rows);
  const std::size_t nskip = d.sensitivity ? d.sensitivity->skipped.size() : 0;
  f.width = pu + pw + 268;
  f.height = pv + ph + 56 + 14 * static_cast<double>(nskip);
  f.draw = [&d, cw, rh, lu, pu, pv, pw, ph](cairo_t* cr) {
    const std::size_t nd = d.designs.size();
    title(cr, 16, 12, "How the choice moves when one weight changes by ±0.1");
    struct Row {
      std::string label, weights;
      std::vector<std::optional<double>> score;
      std::optional<std::size_t> chosen;
      std::size_t moved = 0, parts = 0;
      bool base = false;
    };
    std::vector<Row> rows;
    const bool hold = d.weights.hold.value_or(0.0) > 0;  // Q_hold's weight, shown when the search gave it one
    auto wtext = [hold](const Weights& w) {
      return "(" + fmt("%.3g", w.fc) + ", " + fmt("%.3g", w.com) + ", " + fmt("%.3g", w.r) + ", " + fmt("%.3g", w.v) +
             (hold ? ", " + fmt("%.3g", w.hold.value_or(0.0)) : std::string()) + ")";
    };
    Row base;
    base.label = "search weights";
    base.weights = wtext(d.weights);
    for (const DesignRecord& ds : d.designs) base.score.push_back(ds.score);
    base.chosen = d.chosen;
    base.base = true;
    rows.push_back(base);
    if (d.sensitivity) {
      for (const SensitivityVariantRecord& v : d.sensitivity->variants) {
        Row r;
        r.label = "w_{" + v.weight + "} " + (v.delta < 0 ? "− " : "+ ") + fmt("%g", std::abs(v.delta));
        r.weights = wtext(v.weights);
        r.score = v.score;
        r.chosen = v.chosen;
        r.parts = v.parts.size();
        for (const auto& p : v.parts) r.moved += p.moved ? 1 : 0;
        rows.push_back(r);
      }
    }
    double lo = 1, hi = 0;
    for (const Row& r : rows) {
      for (const auto& x : r.score) {
        if (x) {
          lo = std::min(lo, *x);
          hi = std::max(hi, *x);
        }
      }
    }
    if (lo > hi) {
      lo = 0;
      hi = 1;
    }
    if (hi - lo < 1e-3) {
      lo -= 0.01;
      hi += 0.01;
    }
    set(cr, kText);
    text(cr, lu, pv - 10, "variant", 9.5, Align::left, VAlign::baseline, true);
    text(cr, lu + 92, pv - 10, hold ? "weights (fc, com, r, v, hold)" : "weights (fc, com, r, v)", 9.5, Align::left,
         VAlign::baseline, true);
    text(cr, pu + pw + 12, pv - 10, "chosen d_{f}", 9.5, Align::left, VAlign::baseline, true);
    text(cr, pu + pw + 100, pv - 10, "best grasps moved", 9.5, Align::left, VAlign::baseline, true);
    for (std::size_t ri = 0; ri < rows.size(); ++ri) {
      const Row& r = rows[ri];
      const double v = pv + rh * static_cast<double>(ri);
      set(cr, kText);
      text(cr, lu, v + rh / 2, r.label, 9.5, Align::left, VAlign::middle, r.base);
      text(cr, lu + 92, v + rh / 2, r.weights, 9, Align::left, VAlign::middle);
      for (std::size_t di = 0; di < nd; ++di) {
        const double u = pu + cw * static_cast<double>(di);
        cairo_rectangle(cr, u, v, cw, rh);
        if (di < r.score.size() && r.score[di]) {
          const double t = (*r.score[di] - lo) / (hi - lo);
          const Rgb c = viridis(t);
          set(cr, c);
          cairo_fill(cr);
          set(cr, luminance(c) > 0.45 ? kBlack : kWhite);
          std::string s = fmt("%.3f", *r.score[di]);
          if (s.rfind("0.", 0) == 0 && cw < 34) s = s.substr(1);
          text(cr, u + cw / 2, v + rh / 2, s, cw < 34 ? 7.5 : 8.5, Align::center, VAlign::middle);
        } else {
          fill_hatched(cr, {0.93, 0.93, 0.93}, {0.6, 0.6, 0.6}, Hatch::diagonal, 5);
        }
      }
      set(cr, kWhite);
      cairo_set_line_width(cr, 1.0);
      for (std::size_t di = 0; di <= nd; ++di) {
        cairo_move_to(cr, pu + cw * static_cast<double>(di), v);
        cairo_line_to(cr, pu + cw * static_cast<double>(di), v + rh);
      }
      cairo_stroke(cr);
      set(cr, kText);
      if (r.chosen) {
        text(cr, pu + pw + 12, v + rh / 2, mm_text(d.designs[*r.chosen].d_f), 9.5, Align::left, VAlign::middle,
             !r.base && (!d.chosen || *r.chosen != *d.chosen));
      } else {
        text(cr, pu + pw + 12, v + rh / 2, "none", 9.5, Align::left, VAlign::middle);
      }
      if (!r.base) {
        text(cr, pu + pw + 100, v + rh / 2, std::to_string(r.moved) + " of " + std::to_string(r.parts), 9.5,
             Align::left, VAlign::middle, r.moved > 0);
      }
    }
    // Chosen cells ringed (drawn last, over the grid lines).
    for (std::size_t ri = 0; ri < rows.size(); ++ri) {
      if (!rows[ri].chosen) continue;
      const double u = pu + cw * static_cast<double>(*rows[ri].chosen), v = pv + rh * static_cast<double>(ri);
      ring_cell(cr, u, v, cw, rh);
    }
    set(cr, kAxis);
    cairo_set_line_width(cr, 0.8);
    cairo_rectangle(cr, pu, pv, pw, ph);
    cairo_move_to(cr, pu, pv + rh);
    cairo_line_to(cr, pu + pw, pv + rh);
    cairo_stroke(cr);
    set(cr, kText);
    for (std::size_t di = 0; di < nd; ++di) {
      text(cr, pu + cw * (static_cast<double>(di) + 0.5), pv + ph + 6, fmt("%g", d.designs[di].d_f), 9, Align::center,
           VAlign::top);
    }
    text(cr, pu + pw / 2, pv + ph + 22, "fingertip design parameter d_{f} (mm); cells: FS (–)", 10, Align::center,
         VAlign::top);
    colour_bar(cr, pu + pw + 214, pv + 14, 12, std::max(60.0, ph - 20), lo, hi, "FS");
    if (d.sensitivity) {
      double y = pv + ph + 48;
      for (const SkippedVariantRecord& k : d.sensitivity->skipped) {
        set(cr, kText);
        text(cr, lu, y,
             "skipped w_{" + k.weight + "} " + (k.delta < 0 ? "− " : "+ ") + fmt("%g", std::abs(k.delta)) + ": " +
                 k.reason,
             9);
        y += 14;
      }
    } else {
      set(cr, kText);
      text(cr, lu, pv + ph + 48, "This run was stored without the sensitivity table.", 9);
    }
  };
  return f;
}

}  // namespace fingerforge::report
