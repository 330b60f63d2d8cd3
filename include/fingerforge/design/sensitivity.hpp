#pragma once
// How the answer moves when one quality weight changes (issue 5, item 2): each weight of
// Q_net (SPEC §6) moved by ±step where it stays inside [0, 1], the other three scaled by one
// common factor so that the four still sum to 1; a variant is skipped where the other three
// are all 0 (nothing to rescale). For each variant, the best grasp of every part on every
// design, the fingertip score FS and the chosen design are found again from the search's
// outcomes with SPEC §7's rules (ranks_above, FS ties to the smaller d_f). Feasibility does
// not depend on the weights, so no pose is evaluated again.
#include <array>
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/core/settings.hpp"
#include "fingerforge/design/search.hpp"

namespace fingerforge {

inline constexpr int kNumWeights = 5;  // fc, com, r, v and physical's hold
// "fc", "com", "r", "v", "hold": the job keys quality.weights.* in Q_net's order. hold is moved
// only when the search gave it weight.
[[nodiscard]] const char* weight_key(int weight);
[[nodiscard]] double weight_value(const QualityWeights& w, int weight);


struct SensitivityGrasp {
  std::size_t pose = 0;                 // index into the search's PoseGrid
  double theta = 0.0, y_o = 0.0;        // rad, mm
  double q_net = 0.0;                   // under the variant's weights
};

struct WeightVariant {
  int weight = 0;                       // 0 fc, 1 com, 2 r, 3 v, 4 hold: the weight that moved
  double delta = 0.0;                   // +step or −step
  QualityWeights weights;               // all four after the move and the rescale
  // Per design (job order): FS under these weights, nullopt where the design is not
  // feasible for every part.
  std::vector<std::optional<double>> score;  // FS per design
  std::optional<std::size_t> chosen;    // design index
  // Per part: the best grasp on the variant's chosen design (empty when none is chosen).
  std::vector<SensitivityGrasp> best;
  // Per part: whether that best grasp differs from the best grasp of the search's
  // weights on the same design (false when none is chosen).
  std::vector<bool> best_moved;
};

struct SkippedVariant {
  int weight = 0;
  double delta = 0.0;
  std::string reason;                   // "w_fc + 0.1 = 1.05 leaves [0, 1]", "the other weights are all 0"
};

struct WeightSensitivity {
  double step = 0.1;
  QualityWeights base;
  std::vector<WeightVariant> variants;  // fc −, fc +, com −, com +, … in that order, skips left out
  std::vector<SkippedVariant> skipped;
};

// From a search's outcomes and summaries (`result.summaries` must be filled: run_search
// or summarize). `base` are the weights the search used.
[[nodiscard]] WeightSensitivity weight_sensitivity(const SearchResult& result, const QualityWeights& base,
                                                   double step = 0.1);

// The "sensitivity" object of result.json (docs/result-json.md). `part_names` in job order.
[[nodiscard]] nlohmann::json sensitivity_json(const WeightSensitivity& s, const SearchResult& result,
                                              const std::vector<std::string>& part_names);

}  // namespace fingerforge
