// The weight-sensitivity table (design/sensitivity.hpp), which the report draws: the
// variants, their skips, and the choice under each against a slow, obviously-correct
// recomputation on seeded random outcomes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "fingerforge/design/sensitivity.hpp"

namespace fingerforge {
namespace {

// A search result over `np` parts, `nd` designs and a θ × y grid with random measures;
// about a third of the poses rejected. Summaries as summarize() would fill them for the
// base weights (best by ranks_above, FS the mean, feasible for the set when every part has
// a grasp).
SearchResult random_result(std::mt19937_64& rng, std::size_t np, std::size_t nd, const QualityWeights& w,
                           bool coarse = false) {
  SearchResult r;
  r.grid.theta = {0.0, 0.1, 0.2, 0.3};
  r.grid.y_o = {-2, -1, 0, 1, 2};
  for (std::size_t i = 0; i < nd; ++i) r.designs.push_back(Design{.d_f = 5.0 + 2.0 * static_cast<double>(i)});
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<std::vector<PoseOutcome>>> dense(
      np, std::vector<std::vector<PoseOutcome>>(nd, std::vector<PoseOutcome>(r.grid.size())));
  for (auto& part : dense) {
    for (auto& design : part) {
      for (PoseOutcome& o : design) {
        if (u(rng) < 0.35) {
          o.check = Check::contact_feasibility;
          continue;
        }
        o.check = Check::feasible;
        // Coarse values make ties in Q_net, so the tie rules matter.
        auto q = [&] { return coarse ? std::round(u(rng) * 4) / 4 : u(rng); };
        o.m.q_fc = q();
        o.m.q_com = q();
        o.m.q_r = std::round(u(rng) * 10) / 10;
        o.m.q_v = q();
        o.m.q_net = q_net(w, o.m);
      }
    }
  }
  const std::size_t nt = r.grid.theta.size(), ny = r.grid.y_o.size();
  r.outcomes = OutcomeTable(np, nd, nt, ny);
  for (std::size_t pi = 0; pi < np; ++pi) {
    for (std::size_t di = 0; di < nd; ++di) {
      for (std::size_t ti = 0; ti < nt; ++ti) r.outcomes.set_row(pi, di, ti, dense[pi][di].data() + ti * ny);
    }
  }
  r.summaries.resize(nd);
  for (std::size_t di = 0; di < nd; ++di) {
    DesignSummary& ds = r.summaries[di];
    ds.design = r.designs[di];
    ds.parts.resize(np);
    bool all = true;
    double sum = 0;
    for (std::size_t pi = 0; pi < np; ++pi) {
      const auto& outs = dense[pi][di];
      for (std::size_t k = 0; k < outs.size(); ++k) {
        if (!outs[k].feasible()) continue;
        auto& best = ds.parts[pi].best;
        if (!best || ranks_above(outs[k].m, GraspPose{r.grid.theta_of(k), r.grid.y_o_of(k)}, outs[*best].m,
                                 GraspPose{r.grid.theta_of(*best), r.grid.y_o_of(*best)})) {
          best = k;
        }
      }
      if (ds.parts[pi].best) {
        sum += outs[*ds.parts[pi].best].m.q_net;
      } else {
        all = false;
      }
    }
    ds.feasible_for_set = all;
    ds.score = all ? sum / static_cast<double>(np) : 0;
  }
  return r;
}

// The slow way: sort every feasible pose by SPEC §7's keys and take the first.
std::optional<std::size_t> slow_best(const SearchResult& r, std::size_t pi, std::size_t di, const QualityWeights& w) {
  std::vector<std::size_t> k;
  for (std::size_t i = 0; i < r.grid.size(); ++i) {
    if (r.outcomes.feasible(pi, di, i)) k.push_back(i);
  }
  if (k.empty()) return std::nullopt;
  auto key = [&](std::size_t i) {
    const Measures m = r.outcomes.at(pi, di, i).m;
    const double y = r.grid.y_o_of(i);
    return std::make_tuple(-std::llround(q_net(w, m) * 1e9), -std::llround(m.q_fc * 1e9), std::abs(y),
                           r.grid.theta_of(i), y);
  };
  return *std::min_element(k.begin(), k.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
}

TEST(Sensitivity, EightVariantsForTheDefaultWeights) {
  std::mt19937_64 rng(1);
  const QualityWeights w;
  const SearchResult r = random_result(rng, 2, 3, w);
  const WeightSensitivity s = weight_sensitivity(r, w);
  ASSERT_EQ(s.variants.size(), 8u);
  EXPECT_TRUE(s.skipped.empty());
  const char* keys[] = {"fc", "fc", "com", "com", "r", "r", "v", "v"};
  for (std::size_t i = 0; i < 8; ++i) {
    const WeightVariant& v = s.variants[i];
    EXPECT_STREQ(weight_key(v.weight), keys[i]);
    EXPECT_DOUBLE_EQ(v.delta, i % 2 ? 0.1 : -0.1);
    const double moved = weight_value(v.weights, v.weight);
    EXPECT_NEAR(moved, 0.25 + v.delta, 1e-12);
    EXPECT_NEAR(v.weights.fc + v.weights.com + v.weights.r + v.weights.v, 1.0, 1e-12);
    for (int j = 0; j < 4; ++j) {
      if (j != v.weight) {
        EXPECT_NEAR(weight_value(v.weights, j), (1 - moved) / 3, 1e-12);
      }
    }
    EXPECT_EQ(v.weights.hold, 0.0);  // no weight, so not moved and never rescaled into one
  }
}

TEST(Sensitivity, SkipsWeightsThatLeaveTheRangeOrHaveNothingToRescale) {
  std::mt19937_64 rng(2);
  QualityWeights w;
  w.fc = 1.0;
  w.com = w.r = w.v = 0.0;
  const SearchResult r = random_result(rng, 2, 2, w);
  const WeightSensitivity s = weight_sensitivity(r, w);
  // fc − 0.1: the others are all 0; fc + 0.1 > 1; com, r, v − 0.1 < 0; com, r, v + 0.1 fine.
  ASSERT_EQ(s.variants.size(), 3u);
  ASSERT_EQ(s.skipped.size(), 5u);
  EXPECT_EQ(s.skipped[0].reason, "the other weights are all 0");
  EXPECT_NE(s.skipped[1].reason.find("leaves [0, 1]"), std::string::npos) << s.skipped[1].reason;
  for (const WeightVariant& v : s.variants) {
    EXPECT_GT(v.delta, 0);
    EXPECT_NEAR(v.weights.fc, 0.9, 1e-12);
    EXPECT_NEAR(weight_value(v.weights, v.weight), 0.1, 1e-12);
  }
  // 0.9 + 0.1 reaches 1 exactly: kept, the others become 0.
  QualityWeights w2;
  w2.fc = 0.9;
  w2.com = 0.1;
  w2.r = w2.v = 0.0;
  const WeightSensitivity s2 = weight_sensitivity(random_result(rng, 1, 2, w2), w2);
  const auto it = std::find_if(s2.variants.begin(), s2.variants.end(), [](const WeightVariant& v) {
    return v.weight == 0 && v.delta > 0;
  });
  ASSERT_NE(it, s2.variants.end());
  EXPECT_DOUBLE_EQ(it->weights.fc, 1.0);
  EXPECT_DOUBLE_EQ(it->weights.com, 0.0);
}

TEST(Sensitivity, StepZeroReproducesTheSearchsChoice) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const QualityWeights w;
    SearchResult r = random_result(rng, 3, 4, w, trial % 2 == 0);
    // The search's choice (SPEC §7), as summarize() makes it.
    for (std::size_t di = 0; di < r.summaries.size(); ++di) {
      const DesignSummary& ds = r.summaries[di];
      if (!ds.feasible_for_set) continue;
      if (!r.chosen || std::llround(ds.score * 1e9) > std::llround(r.summaries[*r.chosen].score * 1e9)) r.chosen = di;
    }
    const WeightSensitivity s = weight_sensitivity(r, w, 0.0);
    for (const WeightVariant& v : s.variants) {
      ASSERT_EQ(v.chosen, r.chosen) << trial;
      for (std::size_t di = 0; di < r.designs.size(); ++di) {
        EXPECT_EQ(v.score[di].has_value(), r.summaries[di].feasible_for_set);
        if (v.score[di]) {
          EXPECT_DOUBLE_EQ(*v.score[di], r.summaries[di].score);
        }
      }
      if (!v.chosen) continue;
      for (std::size_t pi = 0; pi < v.best.size(); ++pi) {
        EXPECT_EQ(v.best[pi].pose, *r.summaries[*v.chosen].parts[pi].best);
        EXPECT_FALSE(v.best_moved[pi]);
      }
    }
  }
}

TEST(Sensitivity, MatchesASlowRecomputationOnRandomOutcomes) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const QualityWeights w;
    const SearchResult r = random_result(rng, 1 + trial % 3, 1 + trial % 5, w, trial % 2 == 1);
    const WeightSensitivity s = weight_sensitivity(r, w);
    for (const WeightVariant& v : s.variants) {
      std::optional<std::size_t> chosen;
      std::vector<std::optional<double>> scores(r.designs.size());
      for (std::size_t di = 0; di < r.designs.size(); ++di) {
        double sum = 0;
        bool all = true;
        for (std::size_t pi = 0; pi < r.outcomes.parts(); ++pi) {
          const auto b = slow_best(r, pi, di, v.weights);
          if (!b) {
            all = false;
            break;
          }
          sum += q_net(v.weights, r.outcomes.at(pi, di, *b).m);
        }
        if (all) scores[di] = sum / static_cast<double>(r.outcomes.parts());
        // Max FS to 9 decimals, ties to the smaller d_f (designs ascend here).
        if (scores[di] && (!chosen || std::llround(*scores[di] * 1e9) > std::llround(*scores[*chosen] * 1e9))) chosen = di;
      }
      ASSERT_EQ(v.chosen, chosen) << trial;
      for (std::size_t di = 0; di < scores.size(); ++di) {
        ASSERT_EQ(v.score[di].has_value(), scores[di].has_value());
        if (scores[di]) {
          EXPECT_NEAR(*v.score[di], *scores[di], 1e-15);
        }
      }
      if (!chosen) {
        EXPECT_TRUE(v.best.empty());
        continue;
      }
      for (std::size_t pi = 0; pi < r.outcomes.parts(); ++pi) {
        EXPECT_EQ(v.best[pi].pose, *slow_best(r, pi, *chosen, v.weights)) << trial;
        EXPECT_EQ(v.best_moved[pi], v.best[pi].pose != *r.summaries[*chosen].parts[pi].best);
      }
    }
  }
}

TEST(Sensitivity, JsonCarriesEveryVariant) {
  std::mt19937_64 rng(5);
  const QualityWeights w;
  const SearchResult r = random_result(rng, 2, 3, w);
  const nlohmann::json j = sensitivity_json(weight_sensitivity(r, w), r, {"a", "b"});
  EXPECT_DOUBLE_EQ(j.at("step").get<double>(), 0.1);
  ASSERT_EQ(j.at("variants").size(), 8u);
  for (const auto& v : j.at("variants")) {
    EXPECT_EQ(v.at("fs").size(), 3u);
    if (!v.at("chosen").is_null()) {
      ASSERT_EQ(v.at("parts").size(), 2u);
      EXPECT_EQ(v.at("parts").at(1).at("name"), "b");
    }
  }
  EXPECT_TRUE(j.at("skipped").empty());
}

}  // namespace
}  // namespace fingerforge
