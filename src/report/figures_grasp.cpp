// The grasp figures (the paper's Figs. 16–18): the part's cross-section at the contact
// plane in frame O, the COM, the gripping axis, both fingers to scale at their closed
// positions, the contacts with inward normals and friction cones, and the measures.
#include <algorithm>
#include <cmath>
#include <span>
#include <map>
#include <memory>

#include "canvas.hpp"
#include "fingerforge/core/grasp_pose.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/text.hpp"
#include "fingerforge/report/figure.hpp"

namespace fingerforge::report {

using namespace draw;

namespace {

// The section's segments chained into polylines (closed where they close), for an
// even-odd fill; open chains are only stroked.
struct Loops {
  std::vector<std::vector<Vec2>> closed, open;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
};

std::shared_ptr<const Loops> chain(const std::vector<std::array<double, 4>>& segs) {
  auto L = std::make_shared<Loops>();
  using Key = std::pair<long long, long long>;
  auto key = [](double x, double y) { return Key{quantize6(x), quantize6(y)}; };
  std::multimap<Key, std::size_t> at;  // endpoint → segment (either end)
  for (std::size_t i = 0; i < segs.size(); ++i) {
    at.emplace(key(segs[i][0], segs[i][1]), i);
    at.emplace(key(segs[i][2], segs[i][3]), i);
  }
  std::vector<bool> used(segs.size(), false);
  bool first = true;
  for (const auto& s : segs) {
    for (const auto& [x, y] : {std::pair{s[0], s[1]}, std::pair{s[2], s[3]}}) {
      if (first) {
        L->xmin = L->xmax = x;
        L->ymin = L->ymax = y;
        first = false;
      }
      L->xmin = std::min(L->xmin, x);
      L->xmax = std::max(L->xmax, x);
      L->ymin = std::min(L->ymin, y);
      L->ymax = std::max(L->ymax, y);
    }
  }
  for (std::size_t i0 = 0; i0 < segs.size(); ++i0) {
    if (used[i0]) continue;
    used[i0] = true;
    std::vector<Vec2> pts{{segs[i0][0], segs[i0][1]}, {segs[i0][2], segs[i0][3]}};
    const Key start = key(segs[i0][0], segs[i0][1]);
    bool closed = false;
    for (;;) {
      const Key end = key(pts.back().x(), pts.back().y());
      if (end == start && pts.size() > 2) {
        closed = true;
        pts.pop_back();
        break;
      }
      std::size_t next = segs.size();
      auto [lo, hi] = at.equal_range(end);
      for (auto it = lo; it != hi; ++it) {
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      }
      if (next == segs.size()) break;
      used[next] = true;
      const auto& s = segs[next];
      if (key(s[0], s[1]) == end) {
        pts.emplace_back(s[2], s[3]);
      } else {
        pts.emplace_back(s[0], s[1]);
      }
    }
    (closed ? L->closed : L->open).push_back(std::move(pts));
  }
  return L;
}

// A finger's outline in frame O (top view at the contact plane): the base plate and its
// tips, each a half-cylinder of radius r whose apex line is the contact line, on a stem
// back to the base face h_t behind the apex (docs/fingers.md).
std::vector<Vec2> finger_outline(const Vec2& origin, const Vec2& x_f, const Vec2& y_f, std::vector<double> tips,
                                 const FingerShape& g) {
  std::sort(tips.begin(), tips.end());
  const double r = g.tip_radius, ht = g.tip_depth, w = g.base_width;
  const double half = std::max(g.base_length, (tips.back() - tips.front()) + 2 * r + 2) / 2;
  std::vector<Vec2> f;  // in the finger frame (x along the closing direction, 0 at the apex)
  f.emplace_back(-ht - w, -half);
  f.emplace_back(-ht, -half);
  const double phi0 = ht >= r ? M_PI / 2 : std::acos(1 - ht / r);
  for (double u : tips) {
    if (ht >= r) {
      f.emplace_back(-ht, u - r);
      f.emplace_back(-r, u - r);
    }
    const int n = 16;
    for (int i = 0; i <= n; ++i) {
      const double a = -phi0 + 2 * phi0 * i / n;
      f.emplace_back(-r + r * std::cos(a), u + r * std::sin(a));
    }
    if (ht >= r) f.emplace_back(-ht, u + r);
  }
  f.emplace_back(-ht, half);
  f.emplace_back(-ht - w, half);
  std::vector<Vec2> o;
  for (const Vec2& p : f) o.push_back(origin + p.x() * x_f + p.y() * y_f);
  return o;
}

struct GraspGeometry {
  Vec2 x_g, y_g;
  std::vector<Vec2> finger1, finger2;
};

GraspGeometry geometry(const GraspRecord& g, const DesignRecord& ds, const FingerShape& job_finger) {
  // The job's printable finger with the design's tips (issue 17 §1: any design's, SPEC §2's for d_f).
  FingerShape fd = with_three_contacts(job_finger, ds.d_f);
  fd.tip_depth = ds.params.tip_depth;
  fd.tips = design_tips(ds.params);
  const GraspPose pose{g.theta, g.y_o};
  GraspGeometry k;
  k.x_g = pose.x_g().head<2>();
  k.y_g = pose.y_g().head<2>();
  const Vec2 axis = g.y_o * k.y_g;
  // Finger 1 closes along +x_g and stops at CP1; finger 2 closes along −x_g and stops
  // where its first tip touches, the larger of s_2 and s_3. Each finger drawn in its frame F.
  // A 2 + 2 finger's finger 1 stops where its first tip touches, the smaller of s_1a and s_1b.
  const std::size_t n = g.n_contacts;
  const double a_1 = n == 4 ? std::min(g.s[0], g.s[1]) : g.s[0];
  k.finger1 = finger_outline(axis + a_1 * k.x_g, k.x_g, k.y_g, fd.tip_offsets_F(1), fd);
  k.finger2 = finger_outline(axis + std::max(g.s[n - 2], g.s[n - 1]) * k.x_g, -k.x_g, -k.y_g, fd.tip_offsets_F(2), fd);
  return k;
}

struct Extent {
  double xmin, xmax, ymin, ymax;
};

// One extent for every grasp panel of a part, so that its panels share a scale.
Extent part_extent(const ReportData& d, std::size_t pi, const Loops& L) {
  Extent e{L.xmin, L.xmax, L.ymin, L.ymax};
  if (L.closed.empty() && L.open.empty()) e = {-10, 10, -10, 10};
  auto add = [&](const std::vector<Vec2>& pts) {
    for (const Vec2& p : pts) {
      e.xmin = std::min(e.xmin, p.x());
      e.xmax = std::max(e.xmax, p.x());
      e.ymin = std::min(e.ymin, p.y());
      e.ymax = std::max(e.ymax, p.y());
    }
  };
  for (const DesignRecord& ds : d.designs) {
    const PartDesignRecord& p = ds.parts[pi];
    for (const auto* g : {&p.best, &p.worst}) {
      if (!*g) continue;
      const GraspGeometry k = geometry(**g, ds, d.finger);
      add(k.finger1);
      add(k.finger2);
    }
  }
  const double pad = 0.04 * std::max(e.xmax - e.xmin, e.ymax - e.ymin) + 2;
  return {e.xmin - pad, e.xmax + pad, e.ymin - pad, e.ymax + pad};
}

PanelMap fit(const Extent& e, double u, double v, double w, double h) {
  PanelMap m;
  m.scale = std::min(w / (e.xmax - e.xmin), h / (e.ymax - e.ymin));
  m.cx = (e.xmin + e.xmax) / 2;
  m.cy = (e.ymin + e.ymax) / 2;
  m.u0 = u + w / 2;
  m.v0 = v + h / 2;
  return m;
}

void poly(cairo_t* cr, const PanelMap& m, const std::vector<Vec2>& pts, bool close) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 p = m.to_pt(pts[i].x(), pts[i].y());
    if (i == 0) {
      cairo_move_to(cr, p.x(), p.y());
    } else {
      cairo_line_to(cr, p.x(), p.y());
    }
  }
  if (close) cairo_close_path(cr);
}

constexpr Rgb kSectionFill{0.83, 0.83, 0.83};
constexpr Rgb kSectionLine{0.30, 0.30, 0.30};
constexpr Rgb kFinger{0.52, 0.55, 0.60};
constexpr Rgb kAxisLine{0.15, 0.25, 0.55};
constexpr Rgb kNormal{0.05, 0.15, 0.45};
constexpr Rgb kCone{0.30, 0.55, 0.90};

void com_symbol(cairo_t* cr, double x, double y, double r) {
  cairo_save(cr);
  set(cr, kWhite);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  cairo_fill(cr);
  set(cr, kBlack);
  for (int q = 0; q < 4; q += 2) {
    cairo_move_to(cr, x, y);
    cairo_arc(cr, x, y, r, q * M_PI / 2, (q + 1) * M_PI / 2);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  cairo_set_line_width(cr, 0.9);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void arrow(cairo_t* cr, double x0, double y0, double x1, double y1, const Rgb& c, double lw, double head) {
  const double a = std::atan2(y1 - y0, x1 - x0);
  cairo_save(cr);
  set(cr, c);
  cairo_set_line_width(cr, lw);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1 - head * 0.7 * std::cos(a), y1 - head * 0.7 * std::sin(a));
  cairo_stroke(cr);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - head * std::cos(a - 0.42), y1 - head * std::sin(a - 0.42));
  cairo_line_to(cr, x1 - head * std::cos(a + 0.42), y1 - head * std::sin(a + 0.42));
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_restore(cr);
}

void cone(cairo_t* cr, double x, double y, double nx, double ny, double half_angle, double len) {
  // ny is in page coordinates (down), already flipped by the caller.
  const double a = std::atan2(ny, nx);
  cairo_save(cr);
  cairo_move_to(cr, x, y);
  cairo_arc(cr, x, y, len, a - half_angle, a + half_angle);
  cairo_close_path(cr);
  set(cr, kCone, 0.28);
  cairo_fill_preserve(cr);
  set(cr, kCone);
  cairo_set_line_width(cr, 0.7);
  cairo_stroke(cr);
  cairo_restore(cr);
}

struct PanelStyle {
  double box = 300;        // plot box side (pt)
  double font = 10;        // text size under the panel
};

// From the plot box's bottom edge to the first line of measures (clears the x label).
constexpr double kTextGap = 58;

const char* ordinal_label(int i) { return i == 0 ? "1" : i == 1 ? "2" : "3"; }
// A 2 + 2 finger's contacts: CP1a, CP1b, CP2, CP3.
const char* four_label(int i) { return i == 0 ? "1a" : i == 1 ? "1b" : i == 2 ? "2" : "3"; }

// Draws one grasp panel whose plot box is at (u, v); returns its panel record.
void draw_panel(cairo_t* cr, const ReportData& d, std::size_t pi, std::size_t di, const GraspRecord* g,
                const Loops& L, const GraspPanel& P, const std::string& heading, const Rgb& underline,
                const PanelStyle& st) {
  const PartData& part = d.parts[pi];
  const DesignRecord& ds = d.designs[di];
  const PanelMap& m = P.map;
  const double u = P.box_u, v = P.box_v, w = P.box_w, h = P.box_h;

  // Heading with the paper's coloured underline.
  set(cr, kText);
  const double tw = text(cr, u, v - 10, heading, st.font * 1.15, Align::left, VAlign::baseline, true);
  set(cr, underline);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, u, v - 6);
  cairo_line_to(cr, u + tw, v - 6);
  cairo_stroke(cr);

  // Axes in frame O (mm).
  Axes ax = make_axes(u, v, w, h, m.cx - w / 2 / m.scale, m.cx + w / 2 / m.scale, m.cy - h / 2 / m.scale,
                      m.cy + h / 2 / m.scale, 5, 5);
  draw_axes(cr, ax, "x (mm, frame O)", "y (mm, frame O)", true, 9.0);

  cairo_save(cr);
  cairo_rectangle(cr, u, v, w, h);
  cairo_clip(cr);

  // The section.
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  for (const auto& loop : L.closed) poly(cr, m, loop, true);
  set(cr, kSectionFill);
  cairo_fill_preserve(cr);
  set(cr, kSectionLine);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (const auto& chain_pts : L.open) poly(cr, m, chain_pts, false);
  cairo_stroke(cr);

  if (g) {
    const GraspGeometry k = geometry(*g, ds, d.finger);
    // The gripping axis, across the whole box.
    const double reach = (w + h) / m.scale;
    const Vec2 a0 = g->y_o * k.y_g - reach * k.x_g, a1 = g->y_o * k.y_g + reach * k.x_g;
    const Vec2 p0 = m.to_pt(a0.x(), a0.y()), p1 = m.to_pt(a1.x(), a1.y());
    set(cr, kAxisLine);
    cairo_set_line_width(cr, 1.0);
    dashes(cr, 3);
    cairo_move_to(cr, p0.x(), p0.y());
    cairo_line_to(cr, p1.x(), p1.y());
    cairo_stroke(cr);
    dashes(cr, 0);

    // Fingers, slightly transparent so that an overlap with the part shows.
    for (const auto* f : {&k.finger1, &k.finger2}) {
      cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
      poly(cr, m, *f, true);
      set(cr, kFinger, 0.82);
      cairo_fill_preserve(cr);
      set(cr, kBlack);
      cairo_set_line_width(cr, 0.8);
      cairo_stroke(cr);
    }
    // Finger labels behind their plates.
    const double back = d.finger.tip_depth + d.finger.base_width + 4.5 / m.scale * 2.2;
    const Vec2 f1 = g->y_o * k.y_g + (g->s[0] - back) * k.x_g;
    const Vec2 f2 = g->y_o * k.y_g + (std::max(g->s[1], g->s[2]) + back) * k.x_g;
    const Vec2 q1 = m.to_pt(f1.x(), f1.y()), q2 = m.to_pt(f2.x(), f2.y());
    for (const auto& [q, label] : {std::pair{q1, "F1"}, std::pair{q2, "F2"}}) {
      set(cr, kWhite, 0.85);
      cairo_rectangle(cr, q.x() - 8, q.y() - 6, 16, 12);
      cairo_fill(cr);
      set(cr, kText);
      text(cr, q.x(), q.y(), label, 8.5, Align::center, VAlign::middle, true);
    }

    // Friction cones and inward normals (fixed lengths on the page).
    const double half = std::atan(part.friction);
    for (const Contact& c : std::span<const Contact>(g->contacts.data(), g->n_contacts)) {
      const Vec2 p = m.to_pt(c.p_O.x(), c.p_O.y());
      Vec2 n(c.n_O.x(), -c.n_O.y());
      if (n.norm() > 0) n.normalize();
      cone(cr, p.x(), p.y(), n.x(), n.y(), half, 24.0);
    }
    for (const Contact& c : std::span<const Contact>(g->contacts.data(), g->n_contacts)) {
      const Vec2 p = m.to_pt(c.p_O.x(), c.p_O.y());
      Vec2 n(c.n_O.x(), -c.n_O.y());
      if (n.norm() > 0) n.normalize();
      arrow(cr, p.x(), p.y(), p.x() + 17 * n.x(), p.y() + 17 * n.y(), kNormal, 1.4, 5.5);
    }
  }

  // The COM: the origin of frame O.
  const Vec2 com = m.to_pt(0, 0);
  com_symbol(cr, com.x(), com.y(), 4.5);

  if (g) {
    // Labels first, the markers on top of everything, so that no label hides a contact.
    const int nc = static_cast<int>(g->n_contacts);
    for (int i = 0; i < nc; ++i) {
      const Contact& c = g->contacts[static_cast<std::size_t>(i)];
      const Vec2 p = m.to_pt(c.p_O.x(), c.p_O.y());
      Vec2 n(c.n_O.x(), -c.n_O.y());
      if (n.norm() > 0) n.normalize();
      // Outside the part, opposite the inward normal; a finger's two contacts (CP2 and CP3, and a
      // 2 + 2 finger's CP1a and CP1b) pushed apart sideways.
      Vec2 t = p - 11.5 * n;
      const int pair = nc == 4 ? (i < 2 ? 1 - i : 5 - i) : (i > 0 ? 3 - i : -1);
      if (pair >= 0) {
        const Vec2 lat(-n.y(), n.x());
        const Contact& o = g->contacts[static_cast<std::size_t>(pair)];
        const Vec2 other = m.to_pt(o.p_O.x(), o.p_O.y());
        t += (lat.dot(p - other) >= 0 ? 1.0 : -1.0) * 6.0 * lat;
      }
      set(cr, kWhite, 0.8);
      cairo_arc(cr, t.x(), t.y(), 5.2, 0, 2 * M_PI);
      cairo_fill(cr);
      set(cr, kText);
      text(cr, t.x(), t.y(), nc == 4 ? four_label(i) : ordinal_label(i), 8.5, Align::center, VAlign::middle, true);
    }
    for (const Contact& c : std::span<const Contact>(g->contacts.data(), g->n_contacts)) {
      const Vec2 p = m.to_pt(c.p_O.x(), c.p_O.y());
      marker(cr, Marker::circle, p.x(), p.y(), kContactMarkerRadius, kContactMarker, kBlack, 0.9);
    }
  }
  cairo_restore(cr);

  // The measures under the panel.
  const double ty = v + h + kTextGap;
  set(cr, kText);
  const double font = st.font;
  if (g) {
    const double opening = std::max(g->s[1], g->s[2]) - g->s[0];
    text(cr, u, ty,
         "θ = " + fmt("%.2f", g->theta) + " rad   y_{o} = " + signed_mm(g->y_o) + " mm   jaw opening " +
             fmt("%.1f", opening) + " mm",
         font);
    text(cr, u, ty + font * 1.55,
         "Q_{fc} " + fmt("%.3f", g->q_fc) + "   Q_{com} " + fmt("%.3f", g->q_com) + "   Q_{r} " + fmt("%.2f", g->q_r) +
             "   Q_{v} " + fmt("%.3f", g->q_v),
         font);
    const double wq = text(cr, u, ty + font * 3.1, "Q_{net} " + fmt("%.3f", g->q_net), font * 1.1, Align::left,
                           VAlign::baseline, true);
    std::string extra = "   M_{G} " + fmt("%.2f", g->m_g) + " N·mm";
    if (g->epsilon) extra = "   ε " + fmt("%.4f", *g->epsilon) + extra;
    if (g->f_req) extra += "   F_{req} " + fmt("%.1f", *g->f_req) + " N";  // physical (SPEC §11.3)
    text(cr, u + wq, ty + font * 3.1, extra, font);
  } else {
    const PartDesignRecord& pr = ds.parts[pi];
    // The decisive check (issue 13): the last, in the method's order, that rejected a pose; it
    // rejected every pose that passed the checks before it.
    const std::size_t last = decisive_check(d.checks, pr.rejected);
    const Check decisive = d.checks[last];
    const std::size_t n = at(pr.rejected, decisive);
    text(cr, u, ty, "No feasible grasp on this design.", font, Align::left, VAlign::baseline, true);
    text(cr, u, ty + font * 1.55,
         std::string("Ruled out by ") + check_label(decisive) + ": " + plural(n, "pose") +
             (last > 0 ? " passed the checks before it" : "") + " (of " + std::to_string(d.pose_count()) + ").",
         font);
  }
}

void legend(cairo_t* cr, double x, double y, double max_w, double friction, bool four = false) {
  struct Item {
    int kind;
    std::string label;
  };
  const std::vector<Item> items = {{0, four ? "contact CP1a, CP1b, CP2, CP3" : "contact CP1–CP3"},
                                   {1, "inward normal"},
                                   {2, "friction cone (µ = " + fmt("%.2g", friction) + ")"},
                                   {3, "centre of mass"},
                                   {4, "gripping axis"},
                                   {5, "fingers F1, F2 (closed, to scale)"},
                                   {6, "cross-section at the contact plane"}};
  double cx = x, cy = y;
  for (const Item& it : items) {
    const double w = 26 + text_width(cr, it.label, 9) + 16;
    if (cx + w > x + max_w) {
      cx = x;
      cy += 17;
    }
    const double sx = cx + 9, sy = cy;
    switch (it.kind) {
      case 0: marker(cr, Marker::circle, sx, sy, 3.4, kContactMarker, kBlack, 0.9); break;
      case 1: arrow(cr, sx - 9, sy, sx + 9, sy, kNormal, 1.4, 5); break;
      case 2: cone(cr, sx - 9, sy, 1, 0, std::atan(friction), 19); break;
      case 3: com_symbol(cr, sx, sy, 4.5); break;
      case 4:
        set(cr, kAxisLine);
        cairo_set_line_width(cr, 1.0);
        dashes(cr, 3);
        cairo_move_to(cr, sx - 10, sy);
        cairo_line_to(cr, sx + 10, sy);
        cairo_stroke(cr);
        dashes(cr, 0);
        break;
      case 5:
        cairo_rectangle(cr, sx - 9, sy - 4, 18, 8);
        set(cr, kFinger, 0.82);
        cairo_fill_preserve(cr);
        set(cr, kBlack);
        cairo_set_line_width(cr, 0.8);
        cairo_stroke(cr);
        break;
      default:
        cairo_rectangle(cr, sx - 9, sy - 4, 18, 8);
        set(cr, kSectionFill);
        cairo_fill_preserve(cr);
        set(cr, kSectionLine);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        break;
    }
    set(cr, kText);
    text(cr, cx + 24, cy, it.label, 9, Align::left, VAlign::middle);
    cx += w;
  }
}


}  // namespace

Figure grasp_figure(const ReportData& d, std::size_t pi, std::size_t di) {
  const PartData& part = d.parts[pi];
  const DesignRecord& ds = d.designs[di];
  const PartDesignRecord& pr = ds.parts[pi];
  auto L = chain(part.section);
  const Extent e = part_extent(d, pi, *L);
  const PanelStyle st{290, 10};
  const double left = 62, top = 62, gap = 84;
  Figure f;
  f.name = "grasp_" + file_stem(part.name) + "_" + record_stem(ds);
  const std::string on = part.name + " on " + design_text(ds);
  if (pr.feasible == 0) {
    // Both panels are empty: the title says so instead of naming a best and a worst grasp.
    const std::string none = on + ": no feasible grasp (0 of " + plural(d.pose_count(), "pose") + ")";
    f.caption = none + ".";
    f.title = none;
  } else {
    f.caption = on + ": the best and the worst feasible grasp (" + std::to_string(pr.feasible) + " feasible of " +
                std::to_string(d.pose_count()) + " poses).";
    f.title = on + ": " + plural(pr.feasible, "feasible grasp") + " of " + std::to_string(d.pose_count());
  }
  if (d.chosen && *d.chosen == di) f.title += " (chosen design)";
  f.width = left + 2 * st.box + gap + 28;
  f.height = top + st.box + kTextGap + 3.1 * st.font + 18 + 40;
  for (int k = 0; k < 2; ++k) {
    GraspPanel P;
    P.part = pi;
    P.design = di;
    P.worst = k == 1;
    P.box_u = left + k * (st.box + gap);
    P.box_v = top;
    P.box_w = P.box_h = st.box;
    P.map = fit(e, P.box_u, P.box_v, P.box_w, P.box_h);
    P.has_grasp = k == 0 ? pr.best.has_value() : pr.worst.has_value();
    f.panels.push_back(P);
  }
  const double W = f.width, H = f.height;
  const std::vector<GraspPanel> panels = f.panels;
  f.draw = [&d, pi, di, L, panels, st, W, H, title_line = f.title](cairo_t* cr) {
    const PartData& part = d.parts[pi];
    const DesignRecord& ds = d.designs[di];
    const PartDesignRecord& pr = ds.parts[pi];
    title(cr, 16, 12, title_line);
    for (const GraspPanel& P : panels) {
      const auto& g = P.worst ? pr.worst : pr.best;
      const std::string heading =
          !P.worst ? "Best grasp" : pr.feasible == 1 ? "Worst feasible grasp (the only one)" : "Worst feasible grasp";
      draw_panel(cr, d, pi, di, g ? &*g : nullptr, *L, P, heading, P.worst ? kWorst : kBest, st);
    }
    legend(cr, 16, H - 30, W - 32, part.friction, ds.params.tips_1 == 2);
  };
  return f;
}

Figure chosen_grasp_figure(const ReportData& d, std::size_t pi) {
  const PartData& part = d.parts[pi];
  const std::size_t di = d.chosen ? *d.chosen : 0;
  const DesignRecord& ds = d.designs[di];
  auto L = chain(part.section);
  const Extent e = part_extent(d, pi, *L);
  const PanelStyle st{400, 11};
  const double left = 70, top = 64;
  Figure f;
  f.name = "chosen_" + file_stem(part.name);
  f.caption = part.name + ": the best grasp on the chosen design, " + design_text(ds) + ".";
  // A design beyond d_f names its parameters in the caption only: the title has one line.
  f.title = part.name + ": best grasp on the chosen design" +
            (d.finger_settings.beyond_d_f() ? std::string() : ", " + design_text(ds));
  f.width = left + st.box + 40;
  f.height = top + st.box + kTextGap + 3.1 * st.font + 18 + 62;
  GraspPanel P;
  P.part = pi;
  P.design = di;
  P.box_u = left;
  P.box_v = top;
  P.box_w = P.box_h = st.box;
  P.map = fit(e, P.box_u, P.box_v, P.box_w, P.box_h);
  P.has_grasp = ds.parts[pi].best.has_value();
  f.panels.push_back(P);
  const double W = f.width, H = f.height;
  f.draw = [&d, pi, di, L, P, st, W, H, title_line = f.title](cairo_t* cr) {
    const PartData& part = d.parts[pi];
    const DesignRecord& ds = d.designs[di];
    const auto& g = ds.parts[pi].best;
    title(cr, 16, 12, title_line);
    draw_panel(cr, d, pi, di, g ? &*g : nullptr, *L, P, "Best grasp", kBest, st);
    legend(cr, 16, H - 48, W - 32, part.friction, ds.params.tips_1 == 2);
  };
  return f;
}

}  // namespace fingerforge::report
