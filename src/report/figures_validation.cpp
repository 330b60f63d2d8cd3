// The validation's agreement figure (issue 15 §5): from the run's validation.json, Kendall's
// τ-b of each measure against the trials with its bootstrap interval, and the simulated least
// holding force against the hold LP's F_req.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "fingerforge/report/figure.hpp"

namespace fingerforge::report {

using namespace draw;
using nlohmann::json;

namespace {

std::string measure_text(const std::string& m) {
  if (m == "q_fc") return "Q_{fc}";
  if (m == "q_com") return "Q_{com}";
  if (m == "q_r_lines") return "Q_{r} (lines)";
  if (m == "q_r_contact_check") return "Q_{r} (contact check)";
  if (m == "q_v") return "Q_{v}";
  if (m == "q_net") return "Q_{net} (the run's)";
  if (m == "q_net_paper") return "Q_{net} (paper weights)";
  if (m == "epsilon") return "ε";
  if (m == "f_req") return "F_{req} (lower better)";
  if (m == "q_hold") return "Q_{hold}";
  return m;
}

struct Scatter {
  double f_req = 0;
  std::optional<double> least, rest;  // the least holding and resting forces (N)
  bool tip_off = false;               // the close left a tip bearing nothing at F_req (else: at the grip)
};

}  // namespace

std::optional<Figure> validation_agreement_figure(const ReportData& d) {
  if (!d.validation_json) return std::nullopt;
  json v;
  try {
    v = json::parse(*d.validation_json);
  } catch (const json::exception&) {
    return std::nullopt;  // the report's section says why
  }
  if (!v.contains("agreement") || !v["agreement"].is_object()) return std::nullopt;
  const json a = v["agreement"];
  std::vector<Scatter> pts;
  for (const json& p : v.value("parts", json::array())) {
    for (const json& g : p.value("grasps", json::array())) {
      if (!g.value("same_as", json(nullptr)).is_null()) continue;
      const json& m = g.contains("measures") ? g["measures"] : json(nullptr);
      const json& l = g.contains("least_holding_force") ? g["least_holding_force"] : json(nullptr);
      const json& r = g.contains("least_resting_force") ? g["least_resting_force"] : json(nullptr);
      if (!m.is_object() || !m["f_req"].is_number() || !(l.is_number() || r.is_number())) continue;
      Scatter s{m["f_req"].get<double>(), std::nullopt, std::nullopt};
      if (l.is_number()) s.least = l.get<double>();
      if (r.is_number()) s.rest = r.get<double>();
      const char* flag = g.contains("every_tip_bore_at_f_req") && g["every_tip_bore_at_f_req"].is_boolean()
                             ? "every_tip_bore_at_f_req"
                             : "every_tip_bore";
      s.tip_off = g.contains(flag) && g[flag].is_boolean() && !g[flag].get<bool>();
      pts.push_back(s);
    }
  }
  const bool least = !a["measures"].empty() && a["measures"][0]["least_force"].is_object();
  Figure f;
  f.name = "validation_agreement";
  f.caption = "How well each measure predicts the simulated trials: Kendall's τ-b (with its bootstrap 95 % interval) "
              "against the share of trials held" +
              std::string(least ? " and against the least holding force; right: the least holding force (filled) and "
                                  "the least force at which the part comes to rest under the load (hollow) against F_{req}; "
                                  "a cross marks a grasp whose close at F_{req} left one of its tips bearing nothing "
                                  "(F_{req} takes every tip)"
                                : "") +
              ".";
  const double lu = 170, pv = 50, lw = 300, rowh = 22;
  const double n = static_cast<double>(a["measures"].size());
  const double ph = std::max(160.0, rowh * n);
  const double ru = lu + lw + 80, rw = pts.empty() ? 0.0 : 260.0;
  f.width = ru + rw + (pts.empty() ? -40 : 60);
  f.height = pv + ph + 96;
  f.draw = [a, pts, least, lu, pv, lw, ph, rowh, ru, rw](cairo_t* cr) {
    title(cr, 16, 12, "Measures against the simulation over " + std::to_string(a.value("grasps", 0)) + " grasps");
    Axes ax = make_axes(lu, pv, lw, ph, -1, 1, 0, 1, 8, 1);
    ax.yt.clear();
    draw_axes(cr, ax, "Kendall τ-b (+1: the measure orders the grasps as the trials do)", "", true, 10);
    // τ = 0
    set(cr, kAxis);
    cairo_set_line_width(cr, 0.8);
    cairo_move_to(cr, ax.x(0), pv);
    cairo_line_to(cr, ax.x(0), pv + ph);
    cairo_stroke(cr);
    const json& ms = a["measures"];
    const Rgb held_c = viridis(0.25), least_c = viridis(0.75);
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const double y = pv + rowh * (static_cast<double>(i) + 0.5);
      set(cr, kText);
      text(cr, lu - 8, y, measure_text(ms[i]["measure"].get<std::string>()), 9.5, Align::right, VAlign::middle);
      auto one = [&](const json& t, double dy, Marker mk, const Rgb& c) {
        if (!t.is_object() || !t["tau_b"].is_number()) return;
        if (t["ci"].is_array()) {
          set(cr, c);
          cairo_set_line_width(cr, 1.4);
          cairo_move_to(cr, ax.x(t["ci"][0].get<double>()), y + dy);
          cairo_line_to(cr, ax.x(t["ci"][1].get<double>()), y + dy);
          cairo_stroke(cr);
        }
        marker(cr, mk, ax.x(t["tau_b"].get<double>()), y + dy, 3.6, c, kBlack, 0.8);
      };
      one(ms[i]["share_held"], least ? -4 : 0, Marker::circle, held_c);
      if (least) one(ms[i]["least_force"], 4, Marker::square, least_c);
    }
    // Legend below the axis label.
    const double ly = pv + ph + 50;
    marker(cr, Marker::circle, lu + 6, ly, 3.6, held_c, kBlack, 0.8);
    set(cr, kText);
    text(cr, lu + 14, ly, "against the share of trials held", 9, Align::left, VAlign::middle);
    if (least) {
      marker(cr, Marker::square, lu + 186, ly, 3.6, least_c, kBlack, 0.8);
      set(cr, kText);
      text(cr, lu + 194, ly, "against the least holding force", 9, Align::left, VAlign::middle);
    }
    if (pts.empty()) return;
    double hi = 1;
    for (const Scatter& p : pts) hi = std::max({hi, p.f_req, p.least.value_or(0.0), p.rest.value_or(0.0)});
    hi *= 1.08;
    Axes sx = make_axes(ru, pv, rw, ph, 0, hi, 0, hi, 5, 5);
    draw_axes(cr, sx, "F_{req}, the hold LP (N)", "least holding / resting force, simulated (N)", true, 10);
    set(cr, kAxis);
    cairo_set_line_width(cr, 0.8);
    dashes(cr, 1);
    cairo_move_to(cr, sx.x(0), sx.y(0));
    cairo_line_to(cr, sx.x(hi), sx.y(hi));
    cairo_stroke(cr);
    dashes(cr, 0);
    for (const Scatter& p : pts) {
      if (p.rest) {
        cairo_new_path(cr);
        cairo_arc(cr, sx.x(p.f_req), sx.y(*p.rest), 4.2, 0, 2 * M_PI);
        set(cr, held_c);
        cairo_set_line_width(cr, 1.1);
        cairo_stroke(cr);
      }
      if (p.least) marker(cr, Marker::diamond, sx.x(p.f_req), sx.y(*p.least), 3.2, least_c, kBlack, 0.6);
      if (p.tip_off) {
        for (const std::optional<double>& y : {p.rest, p.least}) {
          if (y) marker(cr, Marker::cross, sx.x(p.f_req), sx.y(*y), 5.5, kBlack, kBlack, 1.0);
        }
      }
    }
    const json& fr = a["f_req_vs_least_force"];
    auto line = [&](const json& x, const char* what, double dy) {
      if (!x.is_object() || !x["pearson"].is_number() || !x["median_ratio"].is_number()) return;
      set(cr, kText);
      text(cr, ru, pv + ph + 50 + dy,
           std::string(what) + ": Pearson " + fmt("%.2f", x["pearson"].get<double>()) + ", median ratio " +
               fmt("%.2f", x["median_ratio"].get<double>()),
           9, Align::left, VAlign::middle);
    };
    if (fr.is_object()) {
      line(fr, "holding", 0);
      if (fr.contains("rest")) line(fr["rest"], "resting", 12);
      if (fr.contains("tips") && fr["tips"]["at_f_req"]["a_tip_off"]["resting"]["n"].get<std::size_t>() > 0) {
        const json& bore = fr["tips"]["at_f_req"]["every_tip_bore"];
        line(bore["holding"], "holding, every tip bore (no ×)", 24);
        line(bore["resting"], "resting, every tip bore (no ×)", 36);
      }
    }
  };
  return f;
}

}  // namespace fingerforge::report
