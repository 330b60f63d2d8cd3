// The weight-sensitivity table (issue 5 item 2): the search's choice under each weight
// moved by ±0.1, from the outcomes already computed.
#include "fingerforge/design/sensitivity.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "fingerforge/core/design_json.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/rules.hpp"

namespace fingerforge {

namespace {

constexpr double kSlack = 1e-9;  // the weights' own tolerance (SPEC §6)


double& weight_ref(QualityWeights& w, int i) {
  switch (i) {
    case 0: return w.fc;
    case 1: return w.com;
    case 2: return w.r;
    case 3: return w.v;
    default:
      if (!w.hold) w.hold = 0.0;
      return *w.hold;
  }
}

// The weights that are moved: the paper's four, and Q_hold's when the search gave it weight
// (physical, SPEC §11.3). With w_hold = 0 it stays 0 under every rescale.
int moved_weights(const QualityWeights& base) { return base.hold.value_or(0.0) > 0 ? kNumWeights : kNumWeights - 1; }

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// The best feasible pose of one part and design under `w`; SPEC §7's order.
std::optional<SensitivityGrasp> best_under(const SearchResult& r, std::size_t pi, std::size_t di,
                                           const QualityWeights& w) {
  std::optional<SensitivityGrasp> best;
  Measures best_m;
  r.outcomes.for_each_feasible(pi, di, [&](std::size_t k, const PoseOutcome& o) {
    Measures m = o.m;
    m.q_net = q_net(w, m);
    const double t = o.theta_at(r.grid.theta_of(k)), y = r.grid.y_o_of(k);
    if (!best || ranks_above(m, GraspPose{t, y}, best_m, GraspPose{best->theta, best->y_o})) {
      best = SensitivityGrasp{k, t, y, m.q_net};
      best_m = m;
    }
  });
  return best;
}

}  // namespace

const char* weight_key(int weight) {
  static const char* const keys[kNumWeights] = {"fc", "com", "r", "v", "hold"};
  FF_ASSERT(weight >= 0 && weight < kNumWeights, "weight index out of range");
  return keys[weight];
}

double weight_value(const QualityWeights& w, int weight) {
  QualityWeights c = w;
  return weight_ref(c, weight);
}

WeightSensitivity weight_sensitivity(const SearchResult& r, const QualityWeights& base, double step) {
  WeightSensitivity s;
  s.step = step;
  s.base = base;
  const std::size_t nd = r.designs.size();
  const std::size_t np = r.outcomes.parts();
  FF_ASSERT(r.summaries.size() == nd, "weight_sensitivity needs the summaries (run_search or summarize)");
  for (int wi = 0; wi < moved_weights(base); ++wi) {
    for (const double delta : {-step, step}) {
      const double old_w = weight_value(base, wi);
      double new_w = old_w + delta;
      if (new_w < -kSlack || new_w > 1.0 + kSlack) {
        s.skipped.push_back({wi, delta, "w_" + std::string(weight_key(wi)) + (delta < 0 ? " - " : " + ") +
                                            num(std::abs(delta)) + " = " + num(new_w) + " leaves [0, 1]"});
        continue;
      }
      new_w = std::min(1.0, std::max(0.0, new_w));
      double others = 0.0;
      for (int j = 0; j < kNumWeights; ++j) {
        if (j != wi) others += weight_value(base, j);
      }
      if (!(others > kSlack)) {
        s.skipped.push_back({wi, delta, "the other weights are all 0"});
        continue;
      }
      WeightVariant v;
      v.weight = wi;
      v.delta = delta;
      v.weights = base;
      const double factor = (1.0 - new_w) / others;
      for (int j = 0; j < kNumWeights; ++j) weight_ref(v.weights, j) = j == wi ? new_w : weight_value(base, j) * factor;

      v.score.assign(nd, std::nullopt);
      std::vector<std::vector<std::optional<SensitivityGrasp>>> best(nd);
      for (std::size_t di = 0; di < nd; ++di) {
        best[di].resize(np);
        if (!r.summaries[di].feasible_for_set) continue;
        double sum = 0.0;
        for (std::size_t pi = 0; pi < np; ++pi) {
          best[di][pi] = best_under(r, pi, di, v.weights);
          FF_ASSERT(best[di][pi].has_value(), "a design feasible for the set has a grasp on every part");
          sum += best[di][pi]->q_net;
        }
        v.score[di] = sum / static_cast<double>(np);
      }
      // SPEC §7: max FS rounded to 9 decimals, ties to the smaller d_f (design_precedes).
      for (std::size_t di = 0; di < nd; ++di) {
        if (!v.score[di]) continue;
        if (!v.chosen || round9(*v.score[di]) > round9(*v.score[*v.chosen]) ||
            (round9(*v.score[di]) == round9(*v.score[*v.chosen]) && design_precedes(r.designs[di], r.designs[*v.chosen]))) {
          v.chosen = di;
        }
      }
      if (v.chosen) {
        for (std::size_t pi = 0; pi < np; ++pi) {
          const SensitivityGrasp& g = *best[*v.chosen][pi];
          v.best.push_back(g);
          const auto& base_best = r.summaries[*v.chosen].parts[pi].best;
          v.best_moved.push_back(!base_best || *base_best != g.pose);
        }
      }
      s.variants.push_back(std::move(v));
    }
  }
  return s;
}

nlohmann::json sensitivity_json(const WeightSensitivity& s, const SearchResult& r,
                                const std::vector<std::string>& part_names) {
  // The designs' parameters beyond d_f, as result.json's designs carry them (docs/design.md "The
  // design space"): when any design is not the paper's finger or the h_t differ.
  bool beyond = false;
  for (const Design& d : r.designs) {
    beyond = beyond || !d.paper_layout() || d.tip_depth != r.designs.front().tip_depth;
  }
  using nlohmann::json;
  const bool hold = s.base.hold.value_or(0.0) > 0;  // Q_hold's weight only when the search gave it one
  const auto weights = [hold](const QualityWeights& w) {
    json j{{"fc", w.fc}, {"com", w.com}, {"r", w.r}, {"v", w.v}};
    if (hold) j["hold"] = w.hold.value_or(0.0);
    return j;
  };
  json variants = json::array();
  for (const WeightVariant& v : s.variants) {
    json scores = json::array();
    for (const auto& f : v.score) scores.push_back(f ? json(*f) : json(nullptr));
    json parts = json::array();
    for (std::size_t pi = 0; pi < v.best.size(); ++pi) {
      const SensitivityGrasp& g = v.best[pi];
      parts.push_back({{"name", pi < part_names.size() ? part_names[pi] : std::string()},
                       {"theta", g.theta},
                       {"y_o", g.y_o},
                       {"q_net", g.q_net},
                       {"moved", static_cast<bool>(v.best_moved[pi])}});
    }
    json e{{"weight", weight_key(v.weight)}, {"delta", v.delta}, {"weights", weights(v.weights)}, {"fs", scores},
           {"parts", parts}};
    e["chosen"] = v.chosen ? json{{"d_f", r.designs[*v.chosen].d_f}, {"fs", *v.score[*v.chosen]}} : json(nullptr);
    if (v.chosen && beyond) {
      e["chosen"]["design"] = design_to_json(r.designs[*v.chosen]);
    }
    variants.push_back(std::move(e));
  }
  json skipped = json::array();
  for (const SkippedVariant& k : s.skipped) {
    skipped.push_back({{"weight", weight_key(k.weight)}, {"delta", k.delta}, {"reason", k.reason}});
  }
  return json{{"step", s.step}, {"base", weights(s.base)}, {"variants", variants}, {"skipped", skipped}};
}

}  // namespace fingerforge
