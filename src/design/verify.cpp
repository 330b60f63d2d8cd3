// design --verify's plan and choice, without physics (design/verify.hpp).
#include "fingerforge/design/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/text.hpp"

namespace fingerforge {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

void VerifySettings::validate(const std::string& f) const {
  if (grasps < 1) throw InputError(f + ".grasps: expected a whole number ≥ 1 (grasps per part), found " + std::to_string(grasps));
  if (!(std::isfinite(within) && within >= 0 && within < 1)) {
    throw InputError(f + ".within: expected a share of the best FS in [0, 1), found " + fmt("%g", within));
  }
  if (max_designs < 1) {
    throw InputError(f + ".max_designs: expected a whole number ≥ 1, found " + std::to_string(max_designs));
  }
}

const VerifiedDesign& Verification::chosen_design() const {
  for (const VerifiedDesign& d : designs)
    if (d.design == chosen) return d;
  return designs.front();
}

std::vector<std::size_t> verify_candidates(const SearchResult& r, const VerifySettings& s) {
  std::vector<std::size_t> c;
  if (!r.chosen) return c;
  const double best = r.summaries[*r.chosen].score;
  const std::int64_t floor = round9((1.0 - s.within) * best);
  for (std::size_t di = 0; di < r.summaries.size(); ++di) {
    const DesignSummary& ds = r.summaries[di];
    if (ds.feasible_for_set && round9(ds.score) >= floor) c.push_back(di);
  }
  std::stable_sort(c.begin(), c.end(), [&](std::size_t a, std::size_t b) {
    const DesignSummary& x = r.summaries[a];
    const DesignSummary& y = r.summaries[b];
    if (round9(x.score) != round9(y.score)) return round9(x.score) > round9(y.score);
    return design_precedes(x.design, y.design);
  });
  if (c.size() > static_cast<std::size_t>(s.max_designs)) c.resize(static_cast<std::size_t>(s.max_designs));
  return c;
}

std::vector<std::size_t> top_grasps(const SearchResult& r, std::size_t part, std::size_t design, int k) {
  struct Entry {
    std::size_t pose;
    Measures m;
    GraspPose at;  // the evaluated pose (a solved θ when theta_solve moved it)
  };
  std::vector<Entry> all;
  r.outcomes.for_each_feasible(part, design, [&](std::size_t pose, const PoseOutcome& o) {
    all.push_back({pose, o.m, pose_of(r.grid, pose, o)});
  });
  const std::size_t n = std::min(all.size(), static_cast<std::size_t>(std::max(k, 0)));
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end(),
                    [&](const Entry& a, const Entry& b) { return ranks_above(a.m, a.at, b.m, b.at); });
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(all[i].pose);
  return out;
}

Verification plan_verification(const SearchResult& r, const std::vector<std::string>& part_names,
                               const VerifySettings& s) {
  s.validate("verify");
  Verification v;
  v.settings = s;
  if (!r.chosen) return v;
  v.analytic = v.chosen = *r.chosen;
  for (const std::size_t di : verify_candidates(r, s)) {
    VerifiedDesign d;
    d.design = di;
    d.params = r.designs[di];
    d.d_f = d.params.d_f;
    d.fs = r.summaries[di].score;
    for (std::size_t pi = 0; pi < part_names.size(); ++pi) {
      VerifiedPart p;
      p.name = part_names[pi];
      for (const std::size_t k : top_grasps(r, pi, di, s.grasps)) {
        VerifiedGrasp g;
        g.pose = k;
        const PoseOutcome o = r.outcomes.at(pi, di, k);
        g.theta = o.theta_at(r.grid.theta_of(k));
        g.y_o = r.grid.y_o_of(k);
        g.q_net = o.m.q_net;
        p.grasps.push_back(g);
      }
      d.parts.push_back(std::move(p));
    }
    v.designs.push_back(std::move(d));
  }
  return v;
}

void choose_verified(Verification& v) {
  const VerifiedDesign* best = nullptr;
  for (VerifiedDesign& d : v.designs) {
    d.parts_held = 0;
    for (VerifiedPart& p : d.parts) {
      p.chosen = 0;
      p.held = false;
      // The grasps are best Q_net first, so the first that held is the best of those.
      for (std::size_t i = 0; i < p.grasps.size(); ++i) {
        if (p.grasps[i].simulated && p.grasps[i].held) {
          p.chosen = i;
          p.held = true;
          break;
        }
      }
      d.parts_held += p.held ? 1 : 0;
    }
    if (!best || d.parts_held > best->parts_held ||
        (d.parts_held == best->parts_held &&
         (round9(d.fs) > round9(best->fs) || (round9(d.fs) == round9(best->fs) && design_precedes(d.params, best->params))))) {
      best = &d;
    }
  }
  if (best) v.chosen = best->design;
}

nlohmann::json verification_json(const Verification& v) {
  using nlohmann::json;
  const auto choice = [&](std::size_t di) {
    for (const VerifiedDesign& d : v.designs) {
      if (d.design == di) return json{{"d_f", d.d_f}, {"fs", d.fs}, {"parts_held", d.parts_held}};
    }
    return json(nullptr);
  };
  json designs = json::array();
  for (const VerifiedDesign& d : v.designs) {
    json parts = json::array();
    for (const VerifiedPart& p : d.parts) {
      json grasps = json::array();
      for (const VerifiedGrasp& g : p.grasps) {
        grasps.push_back({{"theta", g.theta},
                          {"y_o", g.y_o},
                          {"q_net", g.q_net},
                          {"simulated", g.simulated},
                          {"held", g.held},
                          {"failed_phase", g.failed_phase.empty() ? json(nullptr) : json(g.failed_phase)},
                          {"slip_mm", g.slip_mm},
                          {"rotation_deg", g.rotation_deg},
                          {"tip_contacts", g.tip_contacts},
                          {"every_tip_bore", g.every_tip_bore ? json(*g.every_tip_bore) : json(nullptr)},
                          {"key", g.key}});
      }
      parts.push_back({{"name", p.name},
                       {"skipped", p.skipped.empty() ? json(nullptr) : json(p.skipped)},
                       {"held", p.held},
                       {"verified", p.grasps.empty() ? json(nullptr) : json(p.chosen)},
                       {"grasps", grasps}});
    }
    designs.push_back({{"d_f", d.d_f}, {"fs", d.fs}, {"parts_held", d.parts_held}, {"parts", parts}});
  }
  // The grasp a designer takes for each part of the verified design.
  json chosen_parts = json::array();
  if (!v.designs.empty()) {
    for (const VerifiedPart& p : v.chosen_design().parts) {
      json e{{"name", p.name}, {"held", p.held}};
      if (p.grasps.empty()) {
        e["theta"] = e["y_o"] = e["q_net"] = nullptr;
      } else {
        const VerifiedGrasp& g = p.grasps[p.chosen];
        e["theta"] = g.theta;
        e["y_o"] = g.y_o;
        e["q_net"] = g.q_net;
        e["rank"] = p.chosen + 1;
      }
      if (!p.skipped.empty()) {
        e["note"] = "not simulated: " + p.skipped;
      } else if (!p.held) {
        const std::string phase = p.grasps.empty() ? std::string() : p.grasps[p.chosen].failed_phase;
        e["note"] = "no simulated grasp held";
        e["failed_phase"] = phase.empty() ? json(nullptr) : json(phase);
      } else {
        e["note"] = nullptr;
      }
      chosen_parts.push_back(e);
    }
  }
  return {{"settings",
           {{"grasps", v.settings.grasps},
            {"within", v.settings.within},
            {"max_designs", v.settings.max_designs},
            {"grip_force", v.grip_force},
            {"load", v.load},
            {"cycles", v.cycles}}},
          {"analytic", choice(v.analytic)},
          {"verified", choice(v.chosen)},
          {"parts", chosen_parts},
          {"designs", designs},
          {"trials", {{"total", v.trials}, {"simulated", v.simulated}, {"reused", v.reused}}}};
}

std::string verification_text(const Verification& v) {
  std::ostringstream o;
  if (v.designs.empty()) return "";
  const VerifiedDesign& c = v.chosen_design();
  const VerifiedDesign* a = nullptr;
  for (const VerifiedDesign& d : v.designs)
    if (d.design == v.analytic) a = &d;
  // A design's words: its label (with the parameters beyond d_f), else its d_f.
  auto words = [](const VerifiedDesign& d) { return d.label.empty() ? "d_f = " + fmt("%g", d.d_f) + " mm" : d.label; };
  o << "verified design: " << words(c) << ", FS = " << fmt("%.4f", c.fs) << ", "
    << c.parts_held << " of " << plural(c.parts.size(), "part") << " held by a simulated grasp";
  if (a && a != &c) {
    o << " (the analytic choice " << words(*a) << ", FS = " << fmt("%.4f", a->fs) << ", "
      << a->parts_held << " of " << a->parts.size() << ")";
  } else {
    o << " (the analytic choice)";
  }
  o << "; " << plural(v.designs.size(), "design") << " × the top " << v.settings.grasps << " grasps per part, "
    << fmt("%g", v.grip_force) << " N, " << fmt("%g", v.load) << " N load, " << plural(static_cast<std::size_t>(v.cycles), "cycle")
    << ": " << plural(v.trials, "trial") << ", " << v.simulated << " simulated, " << v.reused << " reused\n";
  std::size_t width = 12;
  for (const VerifiedPart& p : c.parts) width = std::max(width, p.name.size());
  for (const VerifiedPart& p : c.parts) {
    o << "  " << p.name << std::string(width - p.name.size() + 1, ' ');
    if (!p.skipped.empty()) {
      o << "not simulated: " << p.skipped << "\n";
      continue;
    }
    if (p.grasps.empty()) {
      o << "no grasp\n";
      continue;
    }
    const VerifiedGrasp& g = p.grasps[p.chosen];
    char buf[256];
    std::snprintf(buf, sizeof buf, "theta = %.2f rad, y_o = %+g mm: Q_net %.3f (rank %zu of %zu tried)", g.theta, g.y_o,
                  g.q_net, p.chosen + 1, p.grasps.size());
    o << buf;
    if (p.held) {
      std::snprintf(buf, sizeof buf, ", held (slip %.2f mm, %.2f deg%s)\n", g.slip_mm, g.rotation_deg,
                    g.every_tip_bore && !*g.every_tip_bore ? "; on fewer tips than planned: one bore nothing" : "");
      o << buf;
    } else {
      o << ", no simulated grasp held (the best failed in " << (g.failed_phase.empty() ? "?" : g.failed_phase) << ")\n";
    }
  }
  return o.str();
}

}  // namespace fingerforge
