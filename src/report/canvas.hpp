#pragma once
// Drawing helpers shared by the figures: text with subscripts, ticks and axes, markers,
// hatches and legends, all on a Cairo context in points.
#include <cairo.h>

#include <string>
#include <vector>

#include "fingerforge/report/figure.hpp"

namespace fingerforge::report::draw {

inline constexpr const char* kFont = "DejaVu Sans";  // fonts-dejavu-core

inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{1, 1, 1};
inline constexpr Rgb kText{0.10, 0.10, 0.10};
inline constexpr Rgb kGrid{0.88, 0.88, 0.88};
inline constexpr Rgb kAxis{0.25, 0.25, 0.25};
inline constexpr Rgb kBest{0.10, 0.55, 0.20};    // the paper's green underline
inline constexpr Rgb kWorst{0.80, 0.15, 0.10};   // and its red one
inline constexpr Rgb kHighlight{1.00, 0.93, 0.60};

void set(cairo_t* cr, const Rgb& c, double alpha = 1.0);
Rgb mix(const Rgb& a, const Rgb& b, double t);  // a·(1 − t) + b·t

enum class Align { left, center, right };
enum class VAlign { baseline, middle, top, bottom };

// Text in `kFont`. "Q_{net}" draws "net" as a subscript; plain UTF-8 otherwise (θ, µ, ·).
// Returns the drawn width.
double text(cairo_t* cr, double x, double y, const std::string& s, double size, Align a = Align::left,
            VAlign v = VAlign::baseline, bool bold = false);
double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false);
// Rotated by −90° (reading upwards), centred on (x, y).
void text_up(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold = false);

// Nice tick positions covering [lo, hi] with about `target` intervals (steps 1, 2, 5 ×10^k).
std::vector<double> ticks(double lo, double hi, int target);
// A number as tick labels show it: no trailing zeros, "−" for minus.
std::string tick_label(double v, double step);
// printf-style with the typographic minus.
std::string fmt(const char* format, double v);
std::string signed_mm(double v);  // "+2", "−6", "0"

// A linear axis mapping [lo, hi] onto [p0, p1] (pt).
struct Scale {
  double lo = 0, hi = 1, p0 = 0, p1 = 1;
  [[nodiscard]] double operator()(double x) const { return p0 + (x - lo) / (hi - lo) * (p1 - p0); }
};

// A plot box with grid lines, ticks, tick labels and axis labels (units in the label).
struct Axes {
  double u = 0, v = 0, w = 0, h = 0;  // the plot area (pt)
  Scale x, y;                         // y.p0 is the bottom edge
  std::vector<double> xt, yt;         // tick positions in data units
  double xstep = 1, ystep = 1;
};
Axes make_axes(double u, double v, double w, double h, double x0, double x1, double y0, double y1, int xt, int yt);
void draw_axes(cairo_t* cr, const Axes& a, const std::string& xlabel, const std::string& ylabel, bool grid = true,
               double font = 10.0);

enum class Marker { circle, square, triangle, diamond, triangle_down, cross, plus, star };
void marker(cairo_t* cr, Marker m, double x, double y, double r, const Rgb& fill, const Rgb& line, double lw = 1.0);

// Fills the current path with `bg` and diagonal (or other) hatch lines in `fg`.
enum class Hatch { none, diagonal, back_diagonal, horizontal, cross, dots };
void fill_hatched(cairo_t* cr, const Rgb& bg, const Rgb& fg, Hatch h, double spacing = 4.0);

void dashes(cairo_t* cr, int style);  // 0 solid, 1 dashed, 2 dotted, 3 dash-dot, …

// The figure's white background and a title line.
void background(cairo_t* cr, double w, double h);
void title(cairo_t* cr, double x, double y, const std::string& s, double size = 13.0);

}  // namespace fingerforge::report::draw
