// report.html: one self-contained page, every figure a data: URI (issue 5 items 1–3).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "fingerforge/core/text.hpp"
#include "fingerforge/report/report.hpp"

namespace fingerforge::report {

namespace {

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// s with every "_{…}" replaced by sub(what is inside the braces) and every other character c
// by ch(c).
template <class Sub, class Char>
std::string map_subscripts(const std::string& s, Sub&& sub, Char&& ch) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '_' && i + 1 < s.size() && s[i + 1] == '{') {
      const std::size_t close = s.find('}', i + 2);
      if (close != std::string::npos) {
        o += sub(s.substr(i + 2, close - i - 2));
        i = close;
        continue;
      }
    }
    o += ch(s[i]);
  }
  return o;
}

// Escaped, with "x_{ab}" as x<sub>ab</sub>.
std::string rich(const std::string& s) {
  return map_subscripts(
      s, [](const std::string& in) { return "<sub>" + esc(in) + "</sub>"; },
      [](char c) { return esc(std::string(1, c)); });
}

// Plain text for attributes: "x_{ab}" as "x_ab".
std::string plain(const std::string& s) {
  return esc(map_subscripts(s, [](const std::string& in) { return "_" + in; }, [](char c) { return std::string(1, c); }));
}

std::string num(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  std::string s = b;
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);
  if (!s.empty() && s[0] == '-') s = "&minus;" + s.substr(1);
  return s;
}
std::string g(double v) { return num("%g", v); }
std::string signed_g(double v) { return v > 0 ? "+" + g(v) : g(v); }

const char* kBase64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::string& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  const auto* b = reinterpret_cast<const unsigned char*>(in.data());
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += kBase64[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = b[i] << 16;
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8);
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// The unit of a flattened setting, for the settings table.
std::string unit_of(const std::string& key) {
  static const std::map<std::string, std::string> units = {
      {"grasp_space.depth", "mm"},          {"grasp_space.theta.from", "rad"},   {"grasp_space.theta.to", "rad"},
      {"grasp_space.theta.step", "rad"},    {"grasp_space.y_o.from", "mm"},      {"grasp_space.y_o.to", "mm"},
      {"grasp_space.y_o.step", "mm"},       {"finger.d_f", "mm"},                {"finger.d_f_max", "mm"},
      {"finger.tip_depth", "mm"},           {"finger.contact_tolerance", "mm"},  {"finger.point_cloud_radius", "mm"},
      {"finger.tip_radius", "mm"},          {"finger.base_length", "mm"},        {"finger.base_width", "mm"},
      {"gripper.opening.min", "mm"},        {"gripper.opening.max", "mm"},       {"quality.robustness.sigma_theta", "rad"},
      {"quality.robustness.sigma_y", "mm"}, {"quality.gravity", "m/s²"},         {"baseline.torque_scale", "mm"},
      {"tessellation.chordal_deflection", "mm"}, {"tessellation.angular_deflection", "rad"}};
  const auto it = units.find(key);
  if (it != units.end()) return it->second;
  // The finger's shape and mount: lengths in mm, counts and names without a unit.
  if (key.rfind("finger.shape.", 0) == 0 && key.find("bolts_") == std::string::npos && key != "finger.shape.mount") {
    return "mm";
  }
  return std::string();
}

class Html {
 public:
  Html& operator<<(const std::string& s) {
    out_ += s;
    return *this;
  }
  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  std::string out_;
};

const char* kStyle = R"css(
:root { --ink: #1a1a1a; --muted: #555; --rule: #d0d0d0; --hi: #fff1a8; --bad: #b3261e; --good: #1b7a34; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: var(--ink); margin: 0 auto;
       max-width: 1180px; padding: 24px 28px 60px; line-height: 1.45; font-size: 15px; background: #fff; }
h1 { font-size: 26px; margin: 0 0 6px; }
h2 { font-size: 20px; margin: 38px 0 10px; padding-bottom: 4px; border-bottom: 2px solid var(--ink); }
h3 { font-size: 16px; margin: 24px 0 8px; }
p { margin: 6px 0 10px; }
.verdict { font-size: 17px; padding: 10px 14px; background: var(--hi); border-left: 5px solid var(--ink); }
.verdict.none { background: #fde2e0; border-left-color: var(--bad); }
.provenance { font-size: 12.5px; color: var(--muted); font-family: "DejaVu Sans Mono", monospace; word-break: break-all; }
nav { font-size: 14px; margin: 14px 0; }
nav a { margin-right: 14px; color: #1f4e99; }
table { border-collapse: collapse; margin: 8px 0 16px; font-size: 13.5px; }
th, td { border: 1px solid var(--rule); padding: 3px 8px; text-align: right; vertical-align: top; }
th { background: #f1f1f1; font-weight: bold; text-align: center; }
td.l, th.l { text-align: left; }
tr.chosen td { background: var(--hi); font-weight: bold; }
tr.infeasible td { color: #777; background: repeating-linear-gradient(135deg, #fff 0 6px, #f0f0f0 6px 9px); }
td.zero { color: var(--bad); font-weight: bold; }
td.moved { font-weight: bold; }
td.pass { color: var(--good); font-weight: bold; }
td.fail { color: var(--bad); font-weight: bold; }
.settings { columns: 2; column-gap: 28px; font-size: 13px; }
.settings div { break-inside: avoid; border-bottom: 1px dotted var(--rule); padding: 1px 0; }
.settings code { color: var(--muted); }
figure { margin: 10px 0 22px; }
figure img { max-width: 100%; height: auto; display: block; border: 1px solid #e4e4e4; }
figcaption { font-size: 13px; color: var(--muted); margin-top: 4px; }
.pair { display: grid; grid-template-columns: minmax(0, 460px) minmax(0, 1fr); gap: 16px; align-items: start; }
.grid2 { display: grid; grid-template-columns: minmax(0, 1fr) minmax(0, 1fr); gap: 12px; align-items: start; }
.pair figure, .grid2 figure { margin: 6px 0 14px; }
details { margin: 8px 0; border: 1px solid var(--rule); padding: 6px 12px; }
details > summary { cursor: pointer; font-weight: bold; }
.warn { color: var(--bad); }
.note { font-size: 13px; color: var(--muted); }
@media print { body { max-width: none; padding: 0; } h2 { break-before: page; } figure { break-inside: avoid; } }
)css";

// Opens every <details> before printing, so that the printed report holds every figure.
const char* kPrintScript =
    "window.addEventListener('beforeprint',function(){document.querySelectorAll('details')"
    ".forEach(function(d){d.open=true;});});";

// The "Validation in physics" section from the run's validation.json (issue 8;
// docs/validation.md has the format).
using json = nlohmann::json;
std::string validation_html(const json& v, const std::string& figure) {
  std::ostringstream o;
  auto val = [](const json& j, const char* f) { return j.is_number() ? num(f, j.get<double>()) : std::string("—"); };
  auto yes_no = [](const json& g, const char* key) {
    return g.contains(key) && g.at(key).is_boolean() ? std::string(g.at(key).get<bool>() ? "yes" : "no") : std::string("—");
  };
  const int k = v.value("samples", 0);
  o << "<section class=\"validation\" id=\"validation\">\n<h2>Validation in physics (MuJoCo)</h2>\n";
  const json& ts = v.at("settings").at("trial");
  const json& ps = v.at("settings").at("physics");
  o << "<p>d<sub>f</sub> = " << (val(v.at("d_f"), "%g")) << " mm. Each grasp: " << ts.value("cycles", 0)
    << " pick-and-place cycles (lift " << (val(ts.at("lift"), "%g")) << " mm, carry "
    << (val(ts.at("carry"), "%g")) << " mm at up to " << (val(ts.at("max_acceleration"), "%g"))
    << " m/s²), then " << (val(ts.at("load"), "%g")) << " N along −z at the point farthest from the grasp "
    << "triangle for " << (val(ts.at("load_time"), "%g")) << " s; grip " << (val(ps.at("grip_force"), "%g"))
    << " N per finger. It holds when the part never moves more than " << (val(ts.at("slip_limit"), "%g"))
    << " mm or " << (val(ts.at("rotation_limit"), "%g")) << "° in the hand. Simulated robustness: the share of "
    << plural(static_cast<std::size_t>(std::max(k, 0)), "pose") << " perturbed as for Q<sub>r</sub> (the same draws) that "
    << (k == 1 ? "holds" : "hold") << ".</p>\n";
  o << "<table class=\"validation\">\n<thead><tr><th>part</th><th>grasp</th><th>θ (rad)</th><th>y<sub>o</sub> (mm)</th>"
    << "<th>Q<sub>net</sub></th><th>Q<sub>r</sub></th><th>ε</th><th>holds</th><th>slip (mm)</th><th>rotation (°)</th>"
    << "<th>fails in</th><th>sim. robustness</th><th>rank Q<sub>net</sub> / Q<sub>r</sub> / ε / sim</th>"
    << "<th>every tip bore: at the grip / at F<sub>req</sub></th><th>F<sub>req</sub> (N)</th><th>least holding force (N)</th><th>at rest from (N)</th></tr>"
    << "</thead>\n<tbody>\n";
  for (const json& p : v.at("parts")) {
    const std::string name = p.at("name").get<std::string>();
    if (!p.at("skipped").is_null()) {
      o << "<tr><td>" << esc(name) << "</td><td colspan=\"16\">skipped: " << esc(p.at("skipped").get<std::string>())
        << "</td></tr>\n";
      continue;
    }
    for (const json& g : p.at("grasps")) {
      const json& n = g.at("nominal");
      const bool ok = n.at("success").get<bool>();
      const json& r = g.at("ranks");
      o << "<tr><td>" << esc(name) << "</td><td>" << esc(g.at("role").get<std::string>());
      if (!g.at("same_as").is_null()) o << " (= " << esc(g.at("same_as").get<std::string>()) << ")";
      o << "</td><td>" << val(g.at("theta"), "%.2f") << "</td><td>" << val(g.at("y_o"), "%+.0f") << "</td><td>"
        << val(g.at("q_net"), "%.3f") << "</td><td>" << val(g.at("q_r"), "%.2f") << "</td><td>"
        << val(g.at("epsilon"), "%.4f") << "</td><td class=\"" << (ok ? "pass" : "fail") << "\">"
        << (ok ? "yes" : "no") << "</td><td>" << val(n.at("slip_mm"), "%.2f") << "</td><td>"
        << val(n.at("rotation_deg"), "%.2f") << "</td><td>"
        << (n.at("failed_phase").is_null() ? std::string("—") : esc(n.at("failed_phase").get<std::string>()))
        << "</td><td>" << g.at("perturbed_successes").get<int>() << "/" << g.at("perturbed").size() << " ("
        << val(g.at("sim_robustness"), "%.2f") << ")</td><td>" << r.at("q_net").get<int>() << " / "
        << r.at("q_r").get<int>() << " / " << r.at("epsilon").get<int>() << " / " << r.at("sim").get<int>() << "</td><td>"
        << yes_no(g, "every_tip_bore") << " / " << yes_no(g, "every_tip_bore_at_f_req")
        << "</td><td>"
        << (g.contains("measures") ? val(g.at("measures").at("f_req"), "%.1f") : std::string("—")) << "</td><td>"
        << (g.contains("least_holding_force") ? val(g.at("least_holding_force"), "%g") : std::string("—")) << "</td><td>"
        << (g.contains("least_resting_force") ? val(g.at("least_resting_force"), "%g") : std::string("—"))
        << "</td></tr>\n";
    }
  }
  o << "</tbody>\n</table>\n";
  if (v.contains("summary") && v.at("summary").contains("agreement")) {
    o << "<p>Pairs of grasps on one part ordered the same way by the measure and by the share of trials that held "
         "(concordant / discordant / tied):";
    for (const auto& [name, a] : v.at("summary").at("agreement").items()) {
      o << " " << (name == "epsilon" ? std::string("ε") : name == "q_net" ? std::string("Q<sub>net</sub>") : name == "q_r" ? std::string("Q<sub>r</sub>") : esc(name)) << " "
        << a.at("concordant").get<int>() << " / " << a.at("discordant").get<int>() << " / " << a.at("tied").get<int>()
        << ";";
    }
    o << "</p>\n";
  }
  if (v.contains("agreement") && v.at("agreement").is_object()) {
    const json& a = v.at("agreement");
    const json& ms = a.at("measures");
    const bool least = !ms.empty() && ms[0].at("least_force").is_object();
    auto cell = [&](const json& t) {
      if (!t.is_object() || !t.at("tau_b").is_number()) return std::string("<td>—</td><td>—</td>");
      std::string ci = "—";
      if (t.at("ci").is_array()) ci = num("%+.2f", t.at("ci")[0].get<double>()) + " … " + num("%+.2f", t.at("ci")[1].get<double>());
      return "<td>" + num("%+.2f", t.at("tau_b").get<double>()) + "</td><td>" + ci + "</td>";
    };
    static const std::map<std::string, std::string> names{
        {"q_fc", "Q<sub>fc</sub>"}, {"q_com", "Q<sub>com</sub>"}, {"q_r_lines", "Q<sub>r</sub> (lines)"},
        {"q_r_contact_check", "Q<sub>r</sub> (contact check)"}, {"q_v", "Q<sub>v</sub>"},
        {"q_net", "Q<sub>net</sub> (the run's)"}, {"q_net_paper", "Q<sub>net</sub> (paper weights)"}, {"epsilon", "ε"},
        {"f_req", "F<sub>req</sub> (lower is better)"}, {"q_hold", "Q<sub>hold</sub>"}};
    o << "<h3>Which measure predicts the trials</h3>\n<p>Over " << a.at("grasps").get<int>()
      << " simulated grasps of every part: Kendall's τ-b (with ties) of each measure against the share of the k + 1 "
         "trials that held"
      << (least ? " and against the least holding force" : "")
      << ", oriented so that +1 means the measure orders the grasps as the simulation does (F<sub>req</sub> and the "
         "least force count lower as better), with a percentile bootstrap 95 % interval ("
      << a.at("bootstrap").at("resamples").get<int>() << " resamples).</p>\n";
    o << figure;
    o << "<table class=\"validation\">\n<thead><tr><th>measure</th><th>τ-b vs share held</th><th>95 % interval</th>"
      << (least ? "<th>τ-b vs least holding force</th><th>95 % interval</th>" : "") << "<th>n</th></tr></thead>\n<tbody>\n";
    for (const json& m : ms) {
      const std::string k = m.at("measure").get<std::string>();
      const auto it = names.find(k);
      o << "<tr><td>" << (it == names.end() ? esc(k) : it->second) << "</td>" << cell(m.at("share_held"))
        << (least ? cell(m.at("least_force")) : std::string()) << "<td>" << m.at("share_held").at("n").get<int>()
        << "</td></tr>\n";
    }
    o << "</tbody>\n</table>\n";
    const json& fr = a.at("f_req_vs_least_force");
    if (fr.is_object()) {
      o << "<p>The least holding force against F<sub>req</sub> over " << fr.at("n").get<int>() << " grasps ("
        << fr.at("left_out").get<int>() << " left out: no finite F<sub>req</sub> or no force up to the search's top "
        << "held): Pearson " << val(fr.at("pearson"), "%.3f") << ", median ratio (simulated / F<sub>req</sub>) "
        << val(fr.at("median_ratio"), "%.3f") << ", 10th–90th percentile " << val(fr.at("ratio_p10"), "%.3f") << "–"
        << val(fr.at("ratio_p90"), "%.3f") << ".</p>\n";
      if (fr.contains("rest") && fr.at("rest").at("n").get<int>() > 0) {
        const json& r = fr.at("rest");
        o << "<p>The least force at which the part comes to rest under the load (past the slip and rotation limits or "
          << "not) against F<sub>req</sub> over " << r.at("n").get<int>() << " grasps: Pearson "
          << val(r.at("pearson"), "%.3f") << ", median ratio " << val(r.at("median_ratio"), "%.3f")
          << ", 10th–90th percentile " << val(r.at("ratio_p10"), "%.3f") << "–" << val(r.at("ratio_p90"), "%.3f")
          << ".</p>\n";
      }
      // Split by the nominal trial's tips (F_req takes every tip: where the close left one bearing
      // nothing, the simulated grasp is not the one F_req is of).
      if (fr.contains("tips") && fr.at("tips").at("at_f_req").at("a_tip_off").at("resting").at("n").get<int>() > 0) {
        const json& t = fr.at("tips").at("at_f_req");
        o << "<p>Where the close at F<sub>req</sub> left a tip bearing nothing (the table's \"every tip bore … at "
             "F<sub>req</sub>\": no), F<sub>req</sub>, which takes every tip, is not the simulated grasp's. Split so:";
        for (const auto& [key, what] : {std::pair<const char*, const char*>{"every_tip_bore", "every tip bore"},
                                        {"a_tip_off", "a tip bore nothing"}}) {
          const json& h = t.at(key).at("holding");
          const json& x = t.at(key).at("resting");
          o << " " << what << ", " << x.at("n").get<int>() << " grasps: holding force Pearson "
            << val(h.at("pearson"), "%.3f") << ", median ratio " << val(h.at("median_ratio"), "%.3f")
            << "; resting force Pearson " << val(x.at("pearson"), "%.3f") << ", median ratio "
            << val(x.at("median_ratio"), "%.3f") << (std::string(key) == "every_tip_bore" ? ";" : ".");
        }
        o << "</p>\n";
      }
    }
  }
  o << "</section>\n";
  return o.str();
}

}  // namespace

// The opening of design di's table row: its class (chosen, infeasible) and its d_f cell, and for a
// run beyond d_f (issue 17 §1) a cell per further parameter (design_header's).
std::string design_row(const ReportData& d, std::size_t di) {
  const DesignRecord& ds = d.designs[di];
  const bool chosen = d.chosen && *d.chosen == di;
  std::string r = std::string("<tr") + (chosen ? " class=\"chosen\"" : ds.feasible_for_set ? "" : " class=\"infeasible\"") +
                  "><td>" + g(ds.d_f) + "</td>";
  if (d.finger_settings.beyond_d_f()) {
    const Design& p = ds.params;
    r += "<td>" + g(p.offset) + "</td><td>" + std::to_string(p.tips_1) + "</td><td>" + (p.tips_1 == 2 ? g(p.d_1) : "–") +
         "</td><td>" + g(p.tip_depth) + "</td>";
  }
  return r;
}

// The header cells design_row's cells go under.
std::string design_header(const ReportData& d) {
  std::string h = "<th>d<sub>f</sub> (mm)</th>";
  if (d.finger_settings.beyond_d_f()) {
    h += "<th>offset (mm)</th><th>tips on finger 1</th><th>d<sub>1</sub> (mm)</th><th>h<sub>t</sub> (mm)</th>";
  }
  return h;
}

// A design in the text: "d<sub>f</sub> = 31 mm", with its further parameters beyond d_f.
std::string design_words(const DesignRecord& ds) {
  std::string s = esc(ds.label.empty() ? "d_f = " + g(ds.d_f) + " mm" : ds.label);
  for (const auto& [a, b] : {std::pair<std::string, std::string>{"d_f", "d<sub>f</sub>"}, {"d_1", "d<sub>1</sub>"},
                             {"h_t", "h<sub>t</sub>"}}) {
    const auto k = s.find(a);
    if (k != std::string::npos) s.replace(k, a.size(), b);
  }
  return s;
}

namespace {

// The <figure> of a drawn figure by name (its PNG inline), or "" when the run has none.
class FigureHtml {
 public:
  FigureHtml(const std::vector<Figure>& figures, const std::vector<std::string>& png) : figures_(figures), png_(png) {
    for (std::size_t i = 0; i < figures.size(); ++i) index_.emplace(figures[i].name, i);
  }
  std::string operator()(const std::string& name) const {
    const auto it = index_.find(name);
    if (it == index_.end()) return "";
    const Figure& f = figures_[it->second];
    char size[64];
    std::snprintf(size, sizeof size, " width=\"%d\" height=\"%d\"", static_cast<int>(std::lround(f.width)),
                  static_cast<int>(std::lround(f.height)));
    return "<figure id=\"fig-" + esc(f.name) + "\"><img alt=\"" + plain(f.caption) + "\"" + size +
           " src=\"data:image/png;base64," + base64(png_[it->second]) + "\"><figcaption>" + rich(f.caption) +
           " <span class=\"note\">(figures/" + esc(f.name) + ".svg, .png)</span></figcaption></figure>\n";
  }

 private:
  const std::vector<Figure>& figures_;
  const std::vector<std::string>& png_;
  std::map<std::string, std::size_t> index_;
};

// The chosen grasps (paper Table 12).
void chosen_table_html(Html& h, const ReportData& d) {
  const std::size_t np = d.parts.size();
  if (d.chosen) {
    const DesignRecord& c = d.designs[*d.chosen];
    h << "<h3>Best grasp on each part with the chosen fingertip (paper Table 12)</h3>\n";
    // physical: the hold check's least grip force and Q_hold (SPEC §11.3).
    bool hold = false;
    for (const PartDesignRecord& p : c.parts) hold = hold || (p.best && p.best->f_req);
    h << "<table>\n<tr><th class=\"l\">part</th><th>θ (rad)</th><th>y<sub>o</sub> (mm)</th><th>Q<sub>fc</sub></th>"
         "<th>Q<sub>com</sub></th><th>Q<sub>r</sub></th><th>Q<sub>v</sub></th><th>Q<sub>net</sub></th><th>ε</th>"
         "<th>M<sub>G</sub> (N·mm)</th>"
      << (hold ? "<th>F<sub>req</sub> (N)</th><th>Q<sub>hold</sub></th>" : "") << "<th>feasible grasps</th></tr>\n";
    for (std::size_t pi = 0; pi < np; ++pi) {
      const auto& b = c.parts[pi].best;
      if (!b) continue;
      h << "<tr><td class=\"l\">" << esc(d.parts[pi].name) << "</td><td>" << num("%.2f", b->theta) << "</td><td>"
        << signed_g(b->y_o) << "</td><td>" << num("%.3f", b->q_fc) << "</td><td>" << num("%.3f", b->q_com) << "</td><td>"
        << num("%.2f", b->q_r) << "</td><td>" << num("%.3f", b->q_v) << "</td><td><b>" << num("%.3f", b->q_net)
        << "</b></td><td>" << (b->epsilon ? num("%.4f", *b->epsilon) : std::string("–")) << "</td><td>"
        << num("%.2f", b->m_g) << "</td><td>";
      if (hold) {
        h << (b->f_req ? num("%.1f", *b->f_req) : std::string("–")) << "</td><td>"
          << (b->q_hold ? num("%.3f", *b->q_hold) : std::string("–")) << "</td><td>";
      }
      h << std::to_string(c.parts[pi].feasible) << "</td></tr>\n";
    }
    h << "</table>\n";
  }
}

// Parts and their load warnings.
void parts_html(Html& h, const ReportData& d) {
  h << "<h3>Parts</h3>\n<table>\n<tr><th class=\"l\">part</th><th class=\"l\">file</th><th>units, up, rotate (°)</th>"
       "<th>mass (g)</th><th>µ</th>"
       "<th>volume (cm³)</th><th>box in O (mm)</th><th>contact plane z<sub>c</sub> (mm)</th><th>warnings</th></tr>\n";
  std::size_t n_warn = 0;
  for (const PartData& p : d.parts) {
    const Vec3 e = p.bbox_max - p.bbox_min;
    h << "<tr><td class=\"l\">" << esc(p.name) << "</td><td class=\"l\">" << esc(p.file) << "</td><td>"
      << esc(p.units) << (p.scale != 1.0 ? " × " + g(p.scale) : std::string()) << ", " << esc(p.up) << ", "
      << g(p.rotate_deg.x()) << " " << g(p.rotate_deg.y()) << " "
      << g(p.rotate_deg.z()) << "</td><td>" << num("%.1f", p.mass_g) << "</td><td>" << g(p.friction) << "</td><td>" << num("%.2f", p.volume / 1000) << "</td><td>"
      << num("%.1f", e.x()) << " × " << num("%.1f", e.y()) << " × " << num("%.1f", e.z()) << "</td><td>"
      << num("%.2f", p.z_c) << "</td><td" << (p.warnings.empty() ? "" : " class=\"zero\"") << ">"
      << std::to_string(p.warnings.size()) << "</td></tr>\n";
    n_warn += p.warnings.size();
  }
  h << "</table>\n";
  if (n_warn == 0) {
    h << "<p class=\"note\">No warnings were raised while loading the parts.</p>\n";
  } else {
    h << "<p class=\"warn\"><b>Warnings raised while loading the parts:</b></p>\n<ul>\n";
    for (const PartData& p : d.parts) {
      for (const WarningRecord& w : p.warnings) {
        h << "<li class=\"warn\"><b>" << esc(p.name) << "</b> [" << esc(w.code) << "]: " << esc(w.message) << "</li>\n";
      }
    }
    h << "</ul>\n";
  }
}

// The job's settings, and the finger the figures draw.
void settings_html(Html& h, const ReportData& d) {
  h << "<h3 id=\"settings\">Job settings</h3>\n<div class=\"settings\">\n";
  for (const auto& [key, value] : d.settings) {
    const std::string unit = value == "not set" ? std::string() : unit_of(key);
    h << "<div><code>" << esc(key) << "</code> = " << esc(value) << (unit.empty() ? "" : " " + esc(unit)) << "</div>\n";
  }
  h << "</div>\n<p class=\"note\">Fingers are drawn with tip depth h<sub>t</sub> = " << g(d.finger.tip_depth)
    << " mm, tip radius " << g(d.finger.tip_radius) << " mm, base " << g(d.finger.base_length) << " mm long and "
    << g(d.finger.base_width) << " mm thick (docs/fingers.md).</p>\n";
}

// The header: the answer, provenance, the page's navigation, the chosen grasps, the parts
// and the settings.
void header_html(Html& h, const ReportData& d) {
  const std::size_t np = d.parts.size(), nd = d.designs.size();
  std::size_t n_feasible_designs = 0;
  for (const DesignRecord& ds : d.designs) n_feasible_designs += ds.feasible_for_set ? 1 : 0;
  h << "<header>\n<h1>fingerforge design report</h1>\n";
  if (d.chosen) {
    const DesignRecord& c = d.designs[*d.chosen];
    h << "<p class=\"verdict\">Chosen fingertip: <b>" << design_words(c) << "</b>, fingertip score FS = <b>"
      << num("%.4f", *c.score) << "</b>, grasping " << (np == 1 ? std::string("the part") : "all " + plural(np, "part"))
      << "; " << std::to_string(n_feasible_designs) << " of " << plural(nd, "design")
      << (n_feasible_designs == 1 ? " grasps" : " grasp") << " every part.</p>\n";
  } else {
    h << "<p class=\"verdict none\">No fingertip design grasps every part. " << esc(d.why_none) << "</p>\n";
  }
  {
    const store::RunRecord& r = d.run;
    h << "<p class=\"provenance\">fingerforge " << esc(r.version) << " · git " << esc(r.git_revision) << " · run "
      << std::to_string(r.id) << " · started " << esc(r.started) << " · finished " << esc(r.finished) << " · seed "
      << std::to_string(r.seed) << " · job " << esc(r.job_path.empty() ? std::string("(built in code)") : r.job_path)
      << " · store " << esc(d.db_path) << " · " << plural(d.computed_rows, "row") << " computed, "
      << std::to_string(d.reused_rows) << " reused</p>\n";
  }
  h << "<nav><a href=\"#fs\">Fingertip score</a><a href=\"#chosen\">Chosen grasps</a><a href=\"#measures\">Measures and "
       "sensitivity</a><a href=\"#comparison\">Q<sub>net</sub> vs ε</a>" +
       std::string(d.verify_json ? "<a href=\"#verify\">Verified design</a>" : "") +
       std::string(d.validation_json ? "<a href=\"#validation\">Validation</a>" : "") +
       "<a href=\"#counts\">Feasible counts</a><a "
       "href=\"#parts\">Every design, per part</a><a href=\"#settings\">Settings</a></nav>\n";
  chosen_table_html(h, d);
  parts_html(h, d);
  settings_html(h, d);
  h << "</header>\n";
}

// Fingertip score (paper Figs. 19–20, Tables 10–11).
void fingertip_score_html(Html& h, const ReportData& d, const FigureHtml& fig) {
  const std::size_t np = d.parts.size();
  const std::size_t nd = d.designs.size();
  if (d.finger_settings.beyond_d_f()) {
    // A design space beyond d_f (issue 17 §5): a heat map per pair of the parameters it varies.
    h << "<section id=\"fs\">\n<h2>Fingertip score over the design space</h2>\n<p>"
      << plural(nd, "design") << ": each map shows, for a pair of design parameters, the best FS over the others; "
         "the table lists every design.</p>\n";
    const char* keys[] = {"d_f", "offset", "tips_1", "d_1", "tip_depth"};
    for (std::size_t a = 0; a < 5; ++a) {
      for (std::size_t b = a + 1; b < 5; ++b) h << fig(std::string("fs_map_") + keys[a] + "_" + keys[b]);
    }
  } else {
    h << "<section id=\"fs\">\n<h2>Fingertip score against d<sub>f</sub></h2>\n" << fig("fs_vs_df");
  }
  if (d.optimiser) {  // optimiser: nlopt (issue 17 §3)
    const OptimiserData& o = *d.optimiser;
    h << "<p>The designs were chosen by NLopt's " << esc(o.algorithm) << " and then " << esc(o.polish) << ": "
      << plural(o.trace.size(), "design") << " evaluated (at most " << std::to_string(o.max_evaluations) << ") of the "
      << num("%.0f", o.grid_designs) << " the job's ranges give on their steps.</p>\n"
      << fig("fs_vs_evaluations");
  }
  h << "<table>\n<tr>" << design_header(d);
  for (const PartData& p : d.parts) h << "<th>" << esc(p.name) << "<br>best Q<sub>net</sub></th>";
  h << "<th>FS</th><th class=\"l\">note</th></tr>\n";
  for (std::size_t di = 0; di < nd; ++di) {
    const DesignRecord& ds = d.designs[di];
    h << design_row(d, di);
    for (std::size_t pi = 0; pi < np; ++pi) {
      const auto& b = ds.parts[pi].best;
      h << (b ? "<td>" + num("%.3f", b->q_net) : std::string("<td class=\"zero\">none")) << "</td>";
    }
    h << "<td>" << (ds.score ? num("%.4f", *ds.score) : std::string("–")) << "</td><td class=\"l\">"
      << (d.chosen && *d.chosen == di ? std::string("chosen") : ds.feasible_for_set ? std::string() : "infeasible: " + esc(ds.why_infeasible))
      << "</td></tr>\n";
  }
  h << "</table>\n</section>\n";
}

// The chosen design's grasp on every part, with its pose map, and the printable fingers.
void chosen_html(Html& h, const ReportData& d, const FigureHtml& fig) {
  const std::size_t np = d.parts.size();
  h << "<section id=\"chosen\">\n<h2>Grasps on the chosen design</h2>\n";
  if (d.chosen) {
    h << "<p>Each part's best grasp on " << design_words(d.designs[*d.chosen])
      << ": the cross-section at the contact plane (frame O, COM at the origin), both fingers to scale at their "
         "closed positions, the contacts with their inward normals and friction cones; beside it, every pose of the "
         "grid coloured by Q<sub>net</sub> or by the check that rejected it.</p>\n";
    for (std::size_t pi = 0; pi < np; ++pi) {
      h << "<h3>" << esc(d.parts[pi].name) << "</h3>\n<div class=\"pair\">\n"
        << fig("chosen_" + file_stem(d.parts[pi].name))
        << fig("map_" + file_stem(d.parts[pi].name) + "_" + record_stem(d.designs[*d.chosen])) << "</div>\n";
    }
    // The printable fingers (issue 6) as fingerforge wrote them for this run.
    h << "<h3 id=\"fingers\">The printable fingers</h3>\n";
    if (const auto& f = d.finger_files) {
      h << "<figure id=\"fig-fingers\"><img alt=\"The two printable fingers of the chosen design\" "
           "src=\"data:image/png;base64,"
        << base64(f->preview_png) << "\"><figcaption>Finger 1 (one tip) and finger 2 (two tips " << g(f->d_f)
        << " mm apart), tips " << g(f->tip_depth) << " mm proud of the base face, " << esc(f->mount)
        << " mount; solids of " << num("%.1f", f->volume[0]) << " and " << num("%.1f", f->volume[1])
        << " mm³; measured on the exported mesh: tip distance " << num("%.4f", f->measured_tip_distance)
        << " mm, tip depth " << num("%.4f", f->measured_tip_depth)
        << " mm. <span class=\"note\">(fingers/finger1.step, .stl, .3mf; finger2 likewise; "
           "docs/fingers.md)</span></figcaption></figure>\n";
    } else {
      h << "<p class=\"note\">This run did not write the fingers (design --no-fingers, or they could not be "
           "built); <code>fingerforge finger --d-f "
        << g(d.designs[*d.chosen].d_f) << "</code> writes them.</p>\n";
    }
  } else {
    h << "<p>No design is feasible for every part; the grasps of every design are under "
         "<a href=\"#parts\">Every design, per part</a>.</p>\n";
  }
  h << "</section>\n";
}

// Measures and weight sensitivity.
void measures_html(Html& h, const ReportData& d, const FigureHtml& fig) {
  const std::size_t np = d.parts.size();
  h << "<section id=\"measures\">\n<h2>Measures and weight sensitivity</h2>\n" << fig("measures") << fig("sensitivity");
  if (d.sensitivity) {
    const SensitivityData& s = *d.sensitivity;
    const bool hold = d.weights.hold.value_or(0.0) > 0;  // Q_hold's weight, shown when the search gave it one
    h << "<table>\n<tr><th class=\"l\">variant</th><th>w<sub>fc</sub></th><th>w<sub>com</sub></th><th>w<sub>r</sub></th>"
         "<th>w<sub>v</sub></th>"
      << (hold ? "<th>w<sub>hold</sub></th>" : "") << "<th>chosen d<sub>f</sub> (mm)</th><th>FS</th>";
    for (const PartData& p : d.parts) h << "<th>" << esc(p.name) << "<br>θ, y<sub>o</sub></th>";
    h << "</tr>\n<tr class=\"chosen\"><td class=\"l\">search weights</td><td>" << g(d.weights.fc) << "</td><td>"
      << g(d.weights.com) << "</td><td>" << g(d.weights.r) << "</td><td>" << g(d.weights.v) << "</td><td>"
      << (hold ? g(d.weights.hold.value_or(0.0)) + "</td><td>" : std::string())
      << (d.chosen ? g(d.designs[*d.chosen].d_f) : std::string("none")) << "</td><td>"
      << (d.chosen ? num("%.4f", *d.designs[*d.chosen].score) : std::string("–")) << "</td>";
    for (std::size_t pi = 0; pi < np; ++pi) {
      const auto* b = d.chosen && d.designs[*d.chosen].parts[pi].best ? &*d.designs[*d.chosen].parts[pi].best : nullptr;
      h << "<td>" << (b ? num("%.1f", b->theta) + ", " + signed_g(b->y_o) : std::string("–")) << "</td>";
    }
    h << "</tr>\n";
    for (const SensitivityVariantRecord& v : s.variants) {
      const bool moved_design = v.chosen != d.chosen;
      h << "<tr><td class=\"l\">w<sub>" << esc(v.weight) << "</sub> " << (v.delta < 0 ? "&minus; " : "+ ")
        << g(std::abs(v.delta)) << "</td><td>" << num("%.3f", v.weights.fc) << "</td><td>" << num("%.3f", v.weights.com)
        << "</td><td>" << num("%.3f", v.weights.r) << "</td><td>" << num("%.3f", v.weights.v) << "</td>"
        << (hold ? "<td>" + num("%.3f", v.weights.hold.value_or(0.0)) + "</td>" : std::string()) << "<td"
        << (moved_design ? " class=\"moved\"" : "") << ">"
        << (v.chosen ? g(d.designs[*v.chosen].d_f) : std::string("none")) << (moved_design ? " (moved)" : "")
        << "</td><td>" << (v.chosen && v.score[*v.chosen] ? num("%.4f", *v.score[*v.chosen]) : std::string("–")) << "</td>";
      for (std::size_t pi = 0; pi < np; ++pi) {
        if (pi < v.parts.size()) {
          const SensitivityPartRecord& p = v.parts[pi];
          h << "<td" << (p.moved ? " class=\"moved\"" : "") << ">" << num("%.1f", p.theta) << ", " << signed_g(p.y_o)
            << (p.moved ? " *" : "") << "</td>";
        } else {
          h << "<td>–</td>";
        }
      }
      h << "</tr>\n";
    }
    h << "</table>\n<p class=\"note\">Each weight moved by " << g(s.step)
      << " where it stays in [0, 1], the other three scaled by one factor to keep the sum 1. Bold: the chosen design "
         "moved; * : the part's best grasp differs from the search weights' best on that design.";
    for (const SkippedVariantRecord& k : s.skipped) {
      h << " Skipped w<sub>" << esc(k.weight) << "</sub> " << (k.delta < 0 ? "&minus; " : "+ ") << g(std::abs(k.delta))
        << ": " << esc(k.reason) << ".";
    }
    h << "</p>\n";
  } else {
    h << "<p class=\"note\">This run was stored before fingerforge computed the sensitivity table.</p>\n";
  }
  h << "</section>\n";
}

// Q_net against the ε ranking (paper Table 13).
void comparison_html(Html& h, const ReportData& d) {
  const std::size_t np = d.parts.size();
  h << "<section id=\"comparison\">\n<h2>Q<sub>net</sub> against the ε ranking (paper Table 13)</h2>\n";
  if (d.comparison) {
    const ComparisonData& c = *d.comparison;
    h << "<p>On the chosen design, each part's top three grasps by Q<sub>net</sub> and by the Ferrari–Canny ε of "
         "Honarpardaz et al., with the moment of the part's weight about the gripping axis, M<sub>G</sub> = m·g·|y<sub>o</sub>| "
         "(g = "
      << g(d.gravity) << " m/s²).</p>\n<table>\n<tr><th class=\"l\" rowspan=\"2\">part</th><th rowspan=\"2\">rank</th>"
      << "<th colspan=\"5\">by Q<sub>net</sub> (this method)</th><th colspan=\"5\">by ε</th></tr>\n<tr>";
    for (int k = 0; k < 2; ++k) {
      h << "<th>θ (rad)</th><th>y<sub>o</sub> (mm)</th><th>Q<sub>net</sub></th><th>ε</th><th>M<sub>G</sub> (N·mm)</th>";
    }
    h << "</tr>\n";
    for (std::size_t pi = 0; pi < c.parts.size() && pi < np; ++pi) {
      const ComparisonPart& cp = c.parts[pi];
      const std::size_t rows = std::max(cp.by_q_net.size(), cp.by_epsilon.size());
      for (std::size_t i = 0; i < rows; ++i) {
        h << "<tr>";
        if (i == 0) h << "<td class=\"l\" rowspan=\"" << std::to_string(rows) << "\">" << esc(d.parts[pi].name) << "</td>";
        h << "<td>" << std::to_string(i + 1) << "</td>";
        for (const auto* v : {&cp.by_q_net, &cp.by_epsilon}) {
          if (i < v->size()) {
            const RankedRow& r = (*v)[i];
            h << "<td>" << num("%.1f", r.theta) << "</td><td>" << signed_g(r.y_o) << "</td><td>" << num("%.3f", r.q_net)
              << "</td><td>" << num("%.4f", r.epsilon) << "</td><td>" << num("%.2f", r.m_g) << "</td>";
          } else {
            h << "<td colspan=\"5\">–</td>";
          }
        }
        h << "</tr>\n";
      }
    }
    h << "<tr class=\"chosen\"><td class=\"l\" colspan=\"2\">mean M<sub>G</sub></td><td colspan=\"4\"></td><td>"
      << num("%.2f", c.mean_m_g_q_net) << "</td><td colspan=\"4\"></td><td>" << num("%.2f", c.mean_m_g_epsilon)
      << "</td></tr>\n</table>\n";
    if (c.mean_m_g_epsilon > 0) {
      h << "<p>The Q<sub>net</sub> grasps hold the weight with a mean moment "
        << num("%.0f", 100 * (1 - c.mean_m_g_q_net / c.mean_m_g_epsilon)) << "% "
        << (c.mean_m_g_q_net <= c.mean_m_g_epsilon ? "smaller" : "larger (a negative saving)")
        << " than the ε grasps (the paper reports 34% smaller).</p>\n";
    }
  } else {
    h << "<p>No chosen design, so no comparison.</p>\n";
  }
  h << "</section>\n";
}

// "Verified in physics" from the run's verify.json (design --verify; docs/validation.md): the
// analytic and the verified choice, and each candidate design's tried grasps.
std::string verify_html(const json& file) {
  std::ostringstream o;
  const json& v = file.at("verification");
  const json& s = v.at("settings");
  auto val = [](const json& j, const char* f) { return j.is_number() ? num(f, j.get<double>()) : std::string("—"); };
  o << "<section class=\"verify\" id=\"verify\">\n<h2>Verified in physics (design --verify)</h2>\n";
  const json& a = v.at("analytic");
  const json& c = v.at("verified");
  o << "<p>The top " << s.at("grasps").get<int>() << " grasps of every part on the designs within "
    << num("%g", 100 * s.at("within").get<double>()) << " % of the best FS (at most " << s.at("max_designs").get<int>()
    << ") were each tried once in MuJoCo: " << s.at("cycles").get<int>() << " pick-and-place cycles, then "
    << val(s.at("load"), "%g") << " N at the load point, gripped with " << val(s.at("grip_force"), "%g")
    << " N per finger. The design is chosen by the number of parts with a grasp that held, then by FS: d<sub>f</sub> = "
    << val(c.at("d_f"), "%g") << " mm (FS " << val(c.at("fs"), "%.4f") << ", "
    << plural(c.at("parts_held").get<std::size_t>(), "part") << " held)";
  if (a.at("d_f") != c.at("d_f")) {
    o << " where the analytic choice was d<sub>f</sub> = " << val(a.at("d_f"), "%g") << " mm (FS "
      << val(a.at("fs"), "%.4f") << ", " << plural(a.at("parts_held").get<std::size_t>(), "part") << " held)";
  } else {
    o << ", the analytic choice";
  }
  o << ". Each part's verified grasp is its best by Q<sub>net</sub> among those that held.</p>\n";
  o << "<table class=\"verify\">\n<thead><tr><th>d<sub>f</sub> (mm)</th><th>FS</th><th>part</th><th>θ (rad)</th>"
    << "<th>y<sub>o</sub> (mm)</th><th>Q<sub>net</sub></th><th>holds</th><th>slip (mm)</th><th>rotation (°)</th>"
    << "<th>fails in</th></tr></thead>\n<tbody>\n";
  for (const json& d : v.at("designs")) {
    const bool chosen = d.at("d_f") == c.at("d_f");
    for (const json& p : d.at("parts")) {
      const std::string name = esc(p.at("name").get<std::string>());
      const std::string lead = "<tr" + std::string(chosen ? " class=\"chosen\"" : "") + "><td>" + val(d.at("d_f"), "%g") +
                               (chosen ? " (chosen)" : "") + "</td><td>" + val(d.at("fs"), "%.4f") + "</td><td>" + name;
      if (!p.at("skipped").is_null()) {
        o << lead << "</td><td colspan=\"7\">not simulated: " << esc(p.at("skipped").get<std::string>()) << "</td></tr>\n";
        continue;
      }
      const json& gs = p.at("grasps");
      for (std::size_t i = 0; i < gs.size(); ++i) {
        const json& g = gs[i];
        const bool ok = g.at("held").get<bool>();
        const bool verified = p.at("verified").is_number() && p.at("verified").get<std::size_t>() == i;
        o << lead << (verified ? " (verified)" : "") << "</td><td>" << val(g.at("theta"), "%.2f") << "</td><td>"
          << val(g.at("y_o"), "%+.0f") << "</td><td>" << val(g.at("q_net"), "%.3f") << "</td><td class=\""
          << (ok ? "pass" : "fail") << "\">" << (ok ? "yes" : "no") << "</td><td>" << val(g.at("slip_mm"), "%.2f")
          << "</td><td>" << val(g.at("rotation_deg"), "%.2f") << "</td><td>"
          << (g.at("failed_phase").is_null() ? std::string("—") : esc(g.at("failed_phase").get<std::string>()))
          << "</td></tr>\n";
      }
    }
  }
  o << "</tbody>\n</table>\n";
  for (const json& p : v.at("parts")) {
    if (!p.at("note").is_null()) {
      o << "<p class=\"warn\">" << esc(p.at("name").get<std::string>()) << ": " << esc(p.at("note").get<std::string>());
      if (p.contains("failed_phase") && !p.at("failed_phase").is_null()) {
        o << " (its best grasp failed in " << esc(p.at("failed_phase").get<std::string>()) << ")";
      }
      o << "; its grasp is the analytic best.</p>\n";
    } else if (p.value("rank", 1) > 1) {
      // The sections above draw each design's analytic best; this part's grasp to use is another.
      o << "<p class=\"warn\">" << esc(p.at("name").get<std::string>()) << ": its analytic best grasp failed; use the "
        << "verified grasp θ = " << val(p.at("theta"), "%.2f") << " rad, y<sub>o</sub> = " << val(p.at("y_o"), "%+.0f")
        << " mm (its rank " << p.at("rank").get<int>() << " by Q<sub>net</sub>), not the one drawn under Chosen grasps.</p>\n";
    }
  }
  o << "</section>\n";
  return o.str();
}

// A section drawn from a stored JSON attachment by `draw`; when the text is not what `draw`
// reads, the section says so instead.
void attachment_section_html(Html& h, const std::optional<std::string>& text, const char* id, const char* title,
                             const char* file, const std::function<std::string(const json&)>& draw) {
  if (!text) return;
  try {
    h << draw(json::parse(*text));
  } catch (const json::exception& e) {
    h << "<section class=\"" << id << "\" id=\"" << id << "\">\n<h2>" << title << "</h2>\n<p class=\"warn\">The run's "
      << file << " could not be read: " << esc(e.what()) << "</p>\n</section>\n";
  }
}

// Verified in physics, when the run was designed with --verify.
void verify_section_html(Html& h, const ReportData& d) {
  attachment_section_html(h, d.verify_json, "verify", "Verified in physics (design --verify)", "verify.json", verify_html);
}

// Validation in physics, when the run was validated (fingerforge validate).
void validation_section_html(Html& h, const ReportData& d, const FigureHtml& fig) {
  const std::string agreement = fig("validation_agreement");
  attachment_section_html(h, d.validation_json, "validation", "Validation in physics (MuJoCo)", "validation.json",
                          [&](const json& v) { return validation_html(v, agreement); });
}

// Feasible grasps per design (paper Table 4) and the rejections.
void counts_html(Html& h, const ReportData& d) {
  const std::size_t np = d.parts.size();
  const std::size_t nd = d.designs.size();
  h << "<section id=\"counts\">\n<h2>Feasible grasps per design (paper Table 4)</h2>\n<table>\n<tr>" << design_header(d);
  for (const PartData& p : d.parts) h << "<th>" << esc(p.name) << "</th>";
  h << "<th>feasible for the set</th></tr>\n";
  for (std::size_t di = 0; di < nd; ++di) {
    const DesignRecord& ds = d.designs[di];
    h << design_row(d, di);
    for (std::size_t pi = 0; pi < np; ++pi) {
      const PartDesignRecord& pr = ds.parts[pi];
      std::string tip;
      for (const Check c : d.checks) {
        tip += std::string(c != Check::no_contact ? ", " : "") + check_label(c) + " " + std::to_string(at(pr.rejected, c));
      }
      h << "<td" << (pr.feasible == 0 ? " class=\"zero\"" : "") << " title=\"rejected: " << esc(tip) << "\">"
        << std::to_string(pr.feasible) << "</td>";
    }
    h << "<td>" << (ds.feasible_for_set ? "yes" : "no") << "</td></tr>\n";
  }
  h << "</table>\n<p class=\"note\">Out of " << plural(d.pose_count(), "pose") << " per part and design ("
    << std::to_string(d.theta.size()) << " θ × " << std::to_string(d.y_o.size())
    << " y<sub>o</sub>). Why the others were rejected, in the order of the checks:</p>\n";
  h << "<table>\n<tr><th class=\"l\">part</th><th>d<sub>f</sub> (mm)</th>";
  for (const Check c : d.checks) h << "<th>" << esc(check_label(c)) << "</th>";
  h << "<th>feasible</th></tr>\n";
  for (std::size_t pi = 0; pi < np; ++pi) {
    for (std::size_t di = 0; di < nd; ++di) {
      if (!(d.chosen && *d.chosen == di) && di != 0 && di + 1 != nd) continue;  // first, chosen and last designs
      const PartDesignRecord& pr = d.designs[di].parts[pi];
      h << "<tr" << (d.chosen && *d.chosen == di ? " class=\"chosen\"" : "") << "><td class=\"l\">" << esc(d.parts[pi].name)
        << "</td><td>" << g(d.designs[di].d_f) << "</td>";
      for (const Check c : d.checks) h << "<td>" << std::to_string(at(pr.rejected, c)) << "</td>";
      h << "<td>" << std::to_string(pr.feasible) << "</td></tr>\n";
    }
  }
  h << "</table>\n<p class=\"note\">Rows: the smallest, the chosen and the largest design; every design's counts are in "
       "the tooltips above and in feasible_counts.csv.</p>\n</section>\n";
}

// Every design, per part (paper Figs. 16–18).
void every_design_html(Html& h, const ReportData& d, const FigureHtml& fig) {
  const std::size_t np = d.parts.size();
  const std::size_t nd = d.designs.size();
  const std::vector<std::size_t> drawn = drawn_designs(d);
  h << "<section id=\"parts\">\n<h2>Every design, per part (paper Figs. 16–18)</h2>\n<p>For each part and design: the "
       "best and the worst feasible grasp, and the map of every pose. Open a part to see its designs.";
  if (drawn.size() < nd) {
    h << " Of the run's " << plural(nd, "design") << ", the chosen and the best by FS are drawn, " << std::to_string(drawn.size())
      << " in all; the fingertip score's table lists every design.";
  }
  h << "</p>\n";
  for (std::size_t pi = 0; pi < np; ++pi) {
    std::size_t with = 0;
    for (const DesignRecord& ds : d.designs) with += ds.parts[pi].best ? 1 : 0;
    h << "<details id=\"part-" << esc(file_stem(d.parts[pi].name)) << "\"><summary>" << esc(d.parts[pi].name) << ": "
      << std::to_string(with) << " of " << plural(nd, "design") << (with == 1 ? " has" : " have")
      << " a feasible grasp</summary>\n";
    for (const std::size_t di : drawn) {
      const std::string stem = file_stem(d.parts[pi].name) + "_" + record_stem(d.designs[di]);
      h << "<h3>" << esc(d.parts[pi].name) << ", " << design_words(d.designs[di])
        << (d.chosen && *d.chosen == di ? " (chosen)" : "") << "</h3>\n"
        << "<div class=\"grid2\">\n" << fig("grasp_" + stem) << fig("map_" + stem) << "</div>\n";
    }
    h << "</details>\n";
  }
  h << "</section>\n";
}

}  // namespace

std::string report_html(const ReportData& d, const std::vector<Figure>& figures, const std::vector<std::string>& png) {
  const FigureHtml fig(figures, png);
  const std::size_t np = d.parts.size();
  Html h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>fingerforge report: "
    << (d.chosen ? "d_f = " + g(d.designs[*d.chosen].d_f) + " mm for " + plural(np, "part")
                 : std::string("no feasible design"))
    << "</title>\n<style>" << kStyle << "</style>\n<script>" << kPrintScript << "</script>\n</head>\n<body>\n";
  header_html(h, d);
  fingertip_score_html(h, d, fig);
  chosen_html(h, d, fig);
  measures_html(h, d, fig);
  comparison_html(h, d);
  verify_section_html(h, d);
  validation_section_html(h, d, fig);
  counts_html(h, d);
  every_design_html(h, d, fig);
  h << "</body>\n</html>\n";
  return h.str();
}

}  // namespace fingerforge::report
