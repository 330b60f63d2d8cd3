// Drawing helpers for the report's figures.
#include "canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fingerforge::report {

Rgb viridis(double t) {
  // matplotlib's viridis at t = 0, 0.1, …, 1 (sRGB), interpolated linearly.
  static constexpr unsigned char k[11][3] = {{68, 1, 84},    {72, 36, 117},  {65, 68, 135},  {53, 95, 141},
                                             {42, 120, 142}, {33, 145, 140}, {34, 168, 132}, {68, 191, 112},
                                             {122, 209, 81}, {189, 223, 38}, {253, 231, 37}};
  if (!(t > 0)) t = 0;  // NaN too
  if (t > 1) t = 1;
  const double x = t * 10.0;
  const int i = std::min(9, static_cast<int>(x));
  const double f = x - i;
  Rgb c;
  c.r = (k[i][0] * (1 - f) + k[i + 1][0] * f) / 255.0;
  c.g = (k[i][1] * (1 - f) + k[i + 1][1] * f) / 255.0;
  c.b = (k[i][2] * (1 - f) + k[i + 1][2] * f) / 255.0;
  return c;
}

double luminance(const Rgb& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

namespace draw {

void set(cairo_t* cr, const Rgb& c, double alpha) {
  if (alpha >= 1.0) {
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
  } else {
    cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
  }
}

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  return {a.r * (1 - t) + b.r * t, a.g * (1 - t) + b.g * t, a.b * (1 - t) + b.b * t};
}

namespace {

struct Run {
  std::string s;
  bool sub = false;
};

std::vector<Run> runs(const std::string& s) {
  std::vector<Run> out;
  std::string cur;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '_' && i + 1 < s.size() && s[i + 1] == '{') {
      const std::size_t close = s.find('}', i + 2);
      if (close != std::string::npos) {
        if (!cur.empty()) out.push_back({cur, false});
        cur.clear();
        out.push_back({s.substr(i + 2, close - i - 2), true});
        i = close;
        continue;
      }
    }
    cur += s[i];
  }
  if (!cur.empty()) out.push_back({cur, false});
  return out;
}

constexpr double kSubScale = 0.72;
constexpr double kSubDrop = 0.22;  // em

void font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double advance(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

}  // namespace

double text_width(cairo_t* cr, const std::string& s, double size, bool bold) {
  double w = 0;
  for (const Run& r : runs(s)) {
    font(cr, r.sub ? size * kSubScale : size, bold);
    w += advance(cr, r.s);
  }
  return w;
}

double text(cairo_t* cr, double x, double y, const std::string& s, double size, Align a, VAlign v, bool bold) {
  const double w = text_width(cr, s, size, bold);
  if (a == Align::center) x -= w / 2;
  if (a == Align::right) x -= w;
  // Vertical placement from DejaVu Sans's nominal metrics (ascent 0.928 em, descent
  // 0.236 em), not from cairo_font_extents: those come back hinted from whatever size the
  // shared FreeType face was last set to, so they depend on what else the process drew.
  constexpr double kAscent = 0.928 * 0.86, kDescent = 0.236;
  switch (v) {
    case VAlign::baseline: break;
    case VAlign::middle: y += (kAscent - kDescent * 0.86) / 2 * size; break;
    case VAlign::top: y += kAscent * size; break;
    case VAlign::bottom: y -= kDescent * size; break;
  }
  double cx = x;
  for (const Run& r : runs(s)) {
    font(cr, r.sub ? size * kSubScale : size, bold);
    cairo_move_to(cr, cx, r.sub ? y + kSubDrop * size : y);
    cairo_show_text(cr, r.s.c_str());
    cx += advance(cr, r.s);
  }
  cairo_new_path(cr);
  return w;
}

void text_up(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, s, size, Align::center, VAlign::middle, bold);
  cairo_restore(cr);
}

std::vector<double> ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw * 0.999) break;
  }
  std::vector<double> t;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) t.push_back(k * step);
  return t;
}

namespace {

// U+2212 MINUS SIGN for a leading '-'.
std::string typographic_minus(std::string s) {
  if (!s.empty() && s[0] == '-') s = "\xE2\x88\x92" + s.substr(1);
  return s;
}

}  // namespace

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0;
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  char b[40];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return typographic_minus(b);
}

std::string fmt(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  std::string s = b;
  // "-0.000" and the like print as "0.000".
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);
  return typographic_minus(s);
}

std::string signed_mm(double v) {
  if (v == 0) return "0";
  char b[40];
  std::snprintf(b, sizeof b, "%+g", v);
  return typographic_minus(b);
}

Axes make_axes(double u, double v, double w, double h, double x0, double x1, double y0, double y1, int xt, int yt) {
  Axes a;
  a.u = u;
  a.v = v;
  a.w = w;
  a.h = h;
  a.x = {x0, x1, u, u + w};
  a.y = {y0, y1, v + h, v};
  a.xt = ticks(x0, x1, xt);
  a.yt = ticks(y0, y1, yt);
  a.xstep = a.xt.size() > 1 ? a.xt[1] - a.xt[0] : 1;
  a.ystep = a.yt.size() > 1 ? a.yt[1] - a.yt[0] : 1;
  return a;
}

void draw_axes(cairo_t* cr, const Axes& a, const std::string& xlabel, const std::string& ylabel, bool grid,
               double font) {
  cairo_save(cr);
  cairo_set_line_width(cr, 0.6);
  if (grid) {
    set(cr, kGrid);
    for (double t : a.xt) {
      cairo_move_to(cr, a.x(t), a.v);
      cairo_line_to(cr, a.x(t), a.v + a.h);
    }
    for (double t : a.yt) {
      cairo_move_to(cr, a.u, a.y(t));
      cairo_line_to(cr, a.u + a.w, a.y(t));
    }
    cairo_stroke(cr);
  }
  set(cr, kAxis);
  cairo_set_line_width(cr, 0.9);
  cairo_rectangle(cr, a.u, a.v, a.w, a.h);
  cairo_stroke(cr);
  for (double t : a.xt) {
    cairo_move_to(cr, a.x(t), a.v + a.h);
    cairo_line_to(cr, a.x(t), a.v + a.h + 4);
  }
  for (double t : a.yt) {
    cairo_move_to(cr, a.u, a.y(t));
    cairo_line_to(cr, a.u - 4, a.y(t));
  }
  cairo_stroke(cr);
  set(cr, kText);
  double widest = 0;
  for (double t : a.xt) text(cr, a.x(t), a.v + a.h + 6, tick_label(t, a.xstep), font, Align::center, VAlign::top);
  for (double t : a.yt) {
    widest = std::max(widest, text(cr, a.u - 6, a.y(t), tick_label(t, a.ystep), font, Align::right, VAlign::middle));
  }
  if (!xlabel.empty()) text(cr, a.u + a.w / 2, a.v + a.h + 8 + font * 2.1, xlabel, font * 1.08, Align::center, VAlign::top);
  if (!ylabel.empty()) text_up(cr, a.u - 12 - widest - font * 0.6, a.v + a.h / 2, ylabel, font * 1.08);
  cairo_restore(cr);
}

void marker(cairo_t* cr, Marker m, double x, double y, double r, const Rgb& fill, const Rgb& line, double lw) {
  cairo_save(cr);
  cairo_new_path(cr);
  bool open = false;  // crosses are strokes only
  switch (m) {
    case Marker::circle: cairo_arc(cr, x, y, r, 0, 2 * M_PI); break;
    case Marker::square: cairo_rectangle(cr, x - r * 0.88, y - r * 0.88, r * 1.76, r * 1.76); break;
    case Marker::triangle:
      cairo_move_to(cr, x, y - r * 1.15);
      cairo_line_to(cr, x + r * 1.0, y + r * 0.75);
      cairo_line_to(cr, x - r * 1.0, y + r * 0.75);
      cairo_close_path(cr);
      break;
    case Marker::triangle_down:
      cairo_move_to(cr, x, y + r * 1.15);
      cairo_line_to(cr, x + r * 1.0, y - r * 0.75);
      cairo_line_to(cr, x - r * 1.0, y - r * 0.75);
      cairo_close_path(cr);
      break;
    case Marker::diamond:
      cairo_move_to(cr, x, y - r * 1.2);
      cairo_line_to(cr, x + r * 0.95, y);
      cairo_line_to(cr, x, y + r * 1.2);
      cairo_line_to(cr, x - r * 0.95, y);
      cairo_close_path(cr);
      break;
    case Marker::star:
      for (int i = 0; i < 10; ++i) {
        const double a = -M_PI / 2 + i * M_PI / 5;
        const double rr = i % 2 ? r * 0.5 : r * 1.25;
        if (i == 0) {
          cairo_move_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        } else {
          cairo_line_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        }
      }
      cairo_close_path(cr);
      break;
    case Marker::cross:
      open = true;
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      break;
    case Marker::plus:
      open = true;
      cairo_move_to(cr, x - r, y);
      cairo_line_to(cr, x + r, y);
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x, y + r);
      break;
  }
  cairo_set_line_width(cr, lw);
  if (!open) {
    set(cr, fill);
    cairo_fill_preserve(cr);
  }
  set(cr, line);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void fill_hatched(cairo_t* cr, const Rgb& bg, const Rgb& fg, Hatch h, double spacing) {
  double x0, y0, x1, y1;
  cairo_fill_extents(cr, &x0, &y0, &x1, &y1);
  cairo_save(cr);
  set(cr, bg);
  cairo_fill_preserve(cr);
  cairo_clip(cr);
  if (h == Hatch::none) {
    cairo_restore(cr);
    cairo_new_path(cr);
    return;
  }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  set(cr, fg);
  cairo_set_line_width(cr, 0.7);
  // Lines on a fixed page lattice, so that neighbouring cells join up.
  const double span = (x1 - x0) + (y1 - y0);
  auto diag = [&](int sign) {
    const double base = std::floor((sign > 0 ? x0 + y0 : x0 - y1) / spacing) * spacing;
    for (double c = base; c <= base + span + spacing * 2; c += spacing) {
      if (sign > 0) {  // x + y = c
        cairo_move_to(cr, c - y0, y0);
        cairo_line_to(cr, c - y1, y1);
      } else {  // x − y = c
        cairo_move_to(cr, c + y0, y0);
        cairo_line_to(cr, c + y1, y1);
      }
    }
  };
  switch (h) {
    case Hatch::none: break;
    case Hatch::diagonal: diag(+1); break;
    case Hatch::back_diagonal: diag(-1); break;
    case Hatch::cross:
      diag(+1);
      diag(-1);
      break;
    case Hatch::horizontal:
      for (double y = std::floor(y0 / spacing) * spacing; y <= y1; y += spacing) {
        cairo_move_to(cr, x0, y);
        cairo_line_to(cr, x1, y);
      }
      break;
    case Hatch::dots:
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_width(cr, 1.2);
      for (double y = std::floor(y0 / spacing) * spacing + spacing / 2; y <= y1; y += spacing) {
        for (double x = std::floor(x0 / spacing) * spacing + spacing / 2; x <= x1; x += spacing) {
          cairo_move_to(cr, x, y);
          cairo_close_path(cr);
        }
      }
      break;
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  cairo_new_path(cr);
}

void dashes(cairo_t* cr, int style) {
  static const double d1[] = {6, 3}, d2[] = {1.5, 2.5}, d3[] = {7, 2.5, 1.5, 2.5}, d4[] = {3, 2};
  switch (style % 5) {
    case 0: cairo_set_dash(cr, nullptr, 0, 0); break;
    case 1: cairo_set_dash(cr, d1, 2, 0); break;
    case 2: cairo_set_dash(cr, d2, 2, 0); break;
    case 3: cairo_set_dash(cr, d3, 4, 0); break;
    default: cairo_set_dash(cr, d4, 2, 0); break;
  }
}

void background(cairo_t* cr, double w, double h) {
  cairo_save(cr);
  set(cr, kWhite);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_fill(cr);
  cairo_restore(cr);
}

void title(cairo_t* cr, double x, double y, const std::string& s, double size) {
  set(cr, kText);
  text(cr, x, y, s, size, Align::left, VAlign::top, true);
}

}  // namespace draw

}  // namespace fingerforge::report
