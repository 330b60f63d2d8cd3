// The finger preview (issue 6 item 3): both fingers shaded from their exported meshes
// by the painter's algorithm, the contact points marked, and a plan of the pair at the
// contact plane with d_f and h_t dimensioned. Cairo, headless; deterministic drawing
// order (a stable sort with the face index as the tie-break).
#include "cad/finger_preview.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "fingerforge/core/error.hpp"

namespace fingerforge::detail {

namespace {

constexpr int kWidth = 1400;
constexpr int kHeight = 900;
constexpr double kTitleH = 56;
constexpr double kPanelH = 580;  // the two shaded views
constexpr double kPlanTop = kTitleH + kPanelH;

struct Rgb {
  double r, g, b;
};
constexpr Rgb kFingerColour[kFingerCount] = {{0.29, 0.50, 0.78}, {0.90, 0.56, 0.24}};
constexpr Rgb kTipColour = {0.22, 0.22, 0.24};  // the tips, where anti-slip tape goes (paper §6.6)
constexpr Rgb kContactColour = {0.85, 0.08, 0.10};

struct View {
  Vec3 d, right, up;  // towards the viewer, screen right, screen up
};

View make_view(double azimuth, double elevation) {
  View v;
  v.d = Vec3(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  v.right = Vec3::UnitZ().cross(v.d).normalized();
  v.up = v.d.cross(v.right);
  return v;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold = false, double align = 0.0) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

void set(cairo_t* cr, const Rgb& c, double shade = 1.0) {
  cairo_set_source_rgb(cr, std::clamp(c.r * shade, 0.0, 1.0), std::clamp(c.g * shade, 0.0, 1.0),
                       std::clamp(c.b * shade, 0.0, 1.0));
}

// One finger's shaded view, centred on (cx, cy) at `scale` px/mm, rasterised with a
// depth buffer at kSuper × kSuper samples per pixel (painter's sorting shows hole walls
// through faces) and blended onto the surface.
constexpr int kSuper = 3;

void draw_shaded(cairo_surface_t* surface, const TriangleMesh& m, const View& v, const Vec3& light, double scale,
                 double cx, double cy, const Vec2& centre, const Rgb& colour, double x_base, int x0, int y0, int w,
                 int h) {
  const int sw = w * kSuper, sh = h * kSuper;
  const auto sample = [&](const Vec3& p) {
    return Vec3((cx - x0 + (p.dot(v.right) - centre.x()) * scale) * kSuper,
                (cy - y0 - (p.dot(v.up) - centre.y()) * scale) * kSuper, p.dot(v.d));
  };
  // The samples the mesh can reach: its projection's box within the panel.
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  for (const Vec3& p : m.vertices) {
    const Vec3 q = sample(p);
    lo_x = std::min(lo_x, q.x());
    lo_y = std::min(lo_y, q.y());
    hi_x = std::max(hi_x, q.x());
    hi_y = std::max(hi_y, q.y());
  }
  if (!(lo_x <= hi_x && lo_y <= hi_y)) return;
  const int bx0 = std::max(0, static_cast<int>(std::floor(lo_x))), bx1 = std::min(sw - 1, static_cast<int>(std::ceil(hi_x)));
  const int by0 = std::max(0, static_cast<int>(std::floor(lo_y))), by1 = std::min(sh - 1, static_cast<int>(std::ceil(hi_y)));
  if (bx0 > bx1 || by0 > by1) return;
  const int bw = bx1 - bx0 + 1, bh = by1 - by0 + 1;
  // Per sample of that box: the depth and the index of the colour of the triangle seen
  // there (the colours once per triangle: a sample is 12 bytes, not 32).
  std::vector<double> depth(static_cast<std::size_t>(bw) * bh, -INFINITY);
  std::vector<std::uint32_t> seen(static_cast<std::size_t>(bw) * bh, 0);
  std::vector<Rgb> colours;
  colours.reserve(m.triangles.size());
  for (const Triangle& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3& b = m.vertices[t[1]];
    const Vec3& c = m.vertices[t[2]];
    const Vec3 n3 = (b - a).cross(c - a);
    if (n3.dot(v.d) <= 0.0) continue;  // facing away
    const Vec3 n = n3.normalized();
    const double shade = 0.42 + 0.62 * std::max(0.0, n.dot(light));
    const bool tip = std::min({a.x(), b.x(), c.x()}) > x_base + 1e-6;
    const Rgb base = tip ? kTipColour : colour;
    const double k = tip ? 0.6 + shade : shade;
    const Rgb col{std::clamp(base.r * k, 0.0, 1.0), std::clamp(base.g * k, 0.0, 1.0), std::clamp(base.b * k, 0.0, 1.0)};
    const Vec3 p0 = sample(a), p1 = sample(b), p2 = sample(c);
    const double area = (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (p1.y() - p0.y());
    if (area == 0.0) continue;
    const auto ci = static_cast<std::uint32_t>(colours.size());
    colours.push_back(col);
    const int ix0 = std::max(bx0, static_cast<int>(std::floor(std::min({p0.x(), p1.x(), p2.x()}))));
    const int ix1 = std::min(bx1, static_cast<int>(std::ceil(std::max({p0.x(), p1.x(), p2.x()}))));
    const int iy0 = std::max(by0, static_cast<int>(std::floor(std::min({p0.y(), p1.y(), p2.y()}))));
    const int iy1 = std::min(by1, static_cast<int>(std::ceil(std::max({p0.y(), p1.y(), p2.y()}))));
    const bool negative = area < 0.0;
    for (int y = iy0; y <= iy1; ++y) {
      for (int x = ix0; x <= ix1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        // A weight is negative exactly when its numerator's sign is not the area's (both
        // finite, the area non-zero): the division only for samples that may be inside.
        const double n0 = (p1.x() - px) * (p2.y() - py) - (p2.x() - px) * (p1.y() - py);
        if (n0 != 0.0 && (n0 < 0.0) != negative) continue;
        const double n1 = (p2.x() - px) * (p0.y() - py) - (p0.x() - px) * (p2.y() - py);
        if (n1 != 0.0 && (n1 < 0.0) != negative) continue;
        const double w0 = n0 / area;
        const double w1 = n1 / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
        const double z = w0 * p0.z() + w1 * p1.z() + w2 * p2.z();
        const std::size_t i = static_cast<std::size_t>(y - by0) * bw + (x - bx0);
        if (z > depth[i]) {
          depth[i] = z;
          seen[i] = ci;
        }
      }
    }
  }
  // Average the samples and blend by coverage onto what the surface holds.
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const int width = cairo_image_surface_get_width(surface), height = cairo_image_surface_get_height(surface);
  for (int y = by0 / kSuper; y <= by1 / kSuper; ++y) {
    if (y0 + y < 0 || y0 + y >= height) continue;
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y0 + y) * stride);
    for (int x = bx0 / kSuper; x <= bx1 / kSuper; ++x) {
      if (x0 + x < 0 || x0 + x >= width) continue;
      double r = 0, g = 0, b = 0;
      int covered = 0;
      for (int j = 0; j < kSuper; ++j) {
        for (int i = 0; i < kSuper; ++i) {
          const int sx = x * kSuper + i, sy = y * kSuper + j;
          if (sx < bx0 || sx > bx1 || sy < by0 || sy > by1) continue;
          const std::size_t k = static_cast<std::size_t>(sy - by0) * bw + (sx - bx0);
          if (depth[k] == -INFINITY) continue;
          const Rgb& c = colours[seen[k]];
          r += c.r;
          g += c.g;
          b += c.b;
          ++covered;
        }
      }
      if (covered == 0) continue;
      std::uint32_t& px = row[x0 + x];
      const double f = static_cast<double>(covered) / (kSuper * kSuper);
      const auto blend = [&](double mine, unsigned shift) {
        const double old = ((px >> shift) & 0xFF) / 255.0;
        const double v = mine / covered * f + old * (1.0 - f);
        return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)) << shift;
      };
      px = blend(r, 16) | blend(g, 8) | blend(b, 0);
    }
  }
  cairo_surface_mark_dirty(surface);
}

// Finger 1's tips when they are not SPEC §2's one tip on finger 2's centre (issue 17 §1):
// "d_1 = 20 mm, " for two, "offset = 2 mm, " off centre; "" for the paper's finger.
std::string finger_1_text(const FingerShape& g) {
  const std::vector<Tip>& t = g.finger_tips(1);
  const double centre = t.size() == 2 ? (t[0].offset + t[1].offset) / 2 : t[0].offset;
  std::string s;
  if (t.size() == 2) s += "d_1 = " + num(std::abs(t[0].offset - t[1].offset)) + " mm, ";
  if (centre != 0.0) s += "offset = " + num(centre) + " mm, ";
  return s;
}

// The section of one finger at the contact plane, in plan (x along the closing axis of
// the gripper, y lateral), drawn at `apex_x` facing `dir` (+1: towards +x).
void draw_section(cairo_t* cr, const FingerDesign& d, const std::vector<double>& offsets, double apex_x, double dir,
                  double ox, double oy, double s, const Rgb& colour) {
  const FingerShape& g = d.shape;
  const double r = g.tip_radius, h_t = d.shape.tip_depth;
  const auto px = [&](double x) { return ox + x * s; };
  const auto py = [&](double y) { return oy - y * s; };
  set(cr, kTipColour, 1.2);
  for (double u : offsets) {
    const double cx = apex_x - dir * r;
    cairo_new_path(cr);
    cairo_arc(cr, px(cx), py(u), r * s, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
    if (h_t > r) {
      const double x0 = std::min(cx, apex_x - dir * h_t), x1 = std::max(cx, apex_x - dir * h_t);
      cairo_rectangle(cr, px(x0), py(u + r), (x1 - x0) * s, 2 * r * s);
      cairo_fill(cr);
    }
  }
  const double face = apex_x - dir * h_t, back = apex_x - dir * (h_t + g.base_width);
  set(cr, colour, 0.95);
  cairo_rectangle(cr, px(std::min(face, back)), py(g.base_length / 2), std::abs(face - back) * s, g.base_length * s);
  cairo_fill(cr);
  set(cr, kContactColour);
  for (double u : offsets) {
    cairo_new_path(cr);
    cairo_arc(cr, px(apex_x), py(u), 3.5, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
  }
}

void dimension(cairo_t* cr, double x0, double y0, double x1, double y1) {
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_set_line_width(cr, 1.2);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
  const double a = std::atan2(y1 - y0, x1 - x0);
  for (const auto& [x, y, dir] : {std::tuple{x0, y0, a}, std::tuple{x1, y1, a + std::numbers::pi}}) {
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + 8 * std::cos(dir + 0.35), y + 8 * std::sin(dir + 0.35));
    cairo_line_to(cr, x + 8 * std::cos(dir - 0.35), y + 8 * std::sin(dir - 0.35));
    cairo_close_path(cr);
    cairo_fill(cr);
  }
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

}  // namespace

void draw_finger_preview(const FingerDesign& design, const std::array<TriangleMesh, kFingerCount>& meshes,
                         const std::filesystem::path& png) {
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight));
  std::unique_ptr<cairo_t, ContextDeleter> ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.96);
  cairo_paint(cr);

  const FingerShape& g = design.shape;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, 24, 36,
       "fingerforge fingers: d_f = " + num(design.shape.d_f) + " mm, " + finger_1_text(g) + "h_t = " +
           num(design.shape.tip_depth) + " mm, tips r " + num(g.tip_radius) + " mm x " + num(g.tip_height) +
           " mm, mount: " + mount_name(g.mount),
       22, true);

  // Shaded views: the contact face and the -y side, from above.
  const View v = make_view(-0.62, 0.42);
  const Vec3 light = (v.d + 0.6 * v.up - 0.35 * v.right).normalized();
  std::array<Vec2, kFingerCount> lo, hi;
  double span_x = 0, span_y = 0;
  for (int k = 0; k < kFingerCount; ++k) {
    lo[k] = Vec2(INFINITY, INFINITY);
    hi[k] = Vec2(-INFINITY, -INFINITY);
    for (const Vec3& p : meshes[k].vertices) {
      const Vec2 q(p.dot(v.right), p.dot(v.up));
      lo[k] = lo[k].cwiseMin(q);
      hi[k] = hi[k].cwiseMax(q);
    }
    span_x = std::max(span_x, hi[k].x() - lo[k].x());
    span_y = std::max(span_y, hi[k].y() - lo[k].y());
  }
  const double panel_w = kWidth / 2.0;
  const double scale = std::min((panel_w - 80) / std::max(span_x, 1e-9), (kPanelH - 90) / std::max(span_y, 1e-9));
  const bool two_on_1 = design.shape.finger_tips(1).size() == 2;  // a 2 + 2 finger (issue 17 §1)
  const char* labels[kFingerCount] = {two_on_1 ? "finger 1: two tips d_1 apart (CP1a, CP1b)" : "finger 1: one tip (CP1)",
                                      "finger 2: two tips d_f apart (CP2, CP3)"};
  for (int k = 0; k < kFingerCount; ++k) {
    const double cx = panel_w * (k + 0.5), cy = kTitleH + 30 + (kPanelH - 30) / 2.0;
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, panel_w * k + 24, kTitleH + 26, labels[k], 18, true);
    const Vec2 centre = (lo[k] + hi[k]) / 2.0;
    draw_shaded(surface.get(), meshes[k], v, light, scale, cx, cy, centre, kFingerColour[k], -design.shape.tip_depth,
                static_cast<int>(panel_w * k), static_cast<int>(kTitleH + 36), static_cast<int>(panel_w),
                static_cast<int>(kPanelH - 36));
    // The contact points: tip apex on the contact plane. Finger 2's y_F is −y_g, so CP2
    // (lateral +d_f/2 in the gripper frame) is at y_F = −d_f/2.
    const std::vector<double> offsets = design.shape.tip_offsets_F(k + 1);
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const Vec3 p(0.0, offsets[i], 0.0);
      const double sx = cx + (p.dot(v.right) - centre.x()) * scale, sy = cy - (p.dot(v.up) - centre.y()) * scale;
      set(cr, kContactColour);
      cairo_new_path(cr);
      cairo_arc(cr, sx, sy, 5.0, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
      const std::string name = k == 0 ? (two_on_1 ? (i == 0 ? "CP1a" : "CP1b") : "CP1") : (i == 0 ? "CP2" : "CP3");
      text(cr, sx + 9, sy + 22, name, 15, true);
    }
  }

  // Plan at the contact plane (looking down −z): finger 1 left closing to +x_g, finger 2
  // right closing to −x_g, the part between them.
  cairo_set_source_rgb(cr, 0.9, 0.9, 0.88);
  cairo_rectangle(cr, 0, kPlanTop, kWidth, kHeight - kPlanTop);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  text(cr, 24, kPlanTop + 28, "plan at the contact plane (gripper frame, looking down)", 17, true);
  const double gap = std::max(20.0, 0.6 * design.shape.d_f);  // display opening between the apex lines
  const double reach = design.shape.tip_depth + g.base_width;
  const double s = std::min((kHeight - kPlanTop - 70) / g.base_length, (kWidth - 420) / (gap + 2 * reach));
  const double ox = kWidth / 2.0, oy = kPlanTop + 40 + (kHeight - kPlanTop - 40) / 2.0;
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  text(cr, ox, oy + 5, "part", 15, false, 0.5);
  // Both fingers' tips at their lateral offsets along y_g (up in the plan): finger 1's one or
  // two (at the design's offset), finger 2's ±d_f/2.
  std::vector<double> lateral_1, lateral_2;
  for (const Tip& t : design.shape.finger_tips(1)) lateral_1.push_back(t.offset);
  for (const Tip& t : design.shape.finger_tips(2)) lateral_2.push_back(t.offset);
  draw_section(cr, design, lateral_1, -gap / 2, +1, ox, oy, s, kFingerColour[0]);
  const double half = design.shape.d_f / 2;
  draw_section(cr, design, lateral_2, gap / 2, -1, ox, oy, s, kFingerColour[1]);
  // d_f beside finger 2, h_t under finger 1's tip.
  const double xd = ox + (gap / 2 + reach) * s + 30;
  dimension(cr, xd, oy - half * s, xd, oy + half * s);
  text(cr, xd + 12, oy + 6, "d_f = " + num(design.shape.d_f) + " mm", 16, true);
  const double yh = oy + 3.0 * g.tip_radius * s + 18;
  dimension(cr, ox + (-gap / 2 - design.shape.tip_depth) * s, yh, ox + (-gap / 2) * s, yh);
  text(cr, ox + (-gap / 2 - design.shape.tip_depth) * s - 8, yh + 5, "h_t = " + num(design.shape.tip_depth) + " mm", 16, true, 1.0);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  text(cr, 24, kHeight - 16,
       "mount datum " + num(g.datum_height()) + " mm above the contact plane; files in frame F (docs/fingers.md)", 14);

  cairo_surface_flush(surface.get());
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), png.string().c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    throw InputError(png.string() + ": cannot write the preview PNG (" + cairo_status_to_string(st) + ")");
  }
}

}  // namespace fingerforge::detail
