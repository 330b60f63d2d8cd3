#pragma once
// `design --verify` (issue 15 §6, docs/validation.md "design --verify"): after the analytic
// search, the top K grasps of every part on the best few designs are each tried once in
// physics (the pipeline runs the trials), and the design is chosen by that result: first the
// number of parts with a grasp that held, then FS. This is the physics-free half: which
// designs and grasps to try, and the choice from their outcomes, so that the choice is tested
// on injected outcomes.
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/design/search.hpp"

namespace fingerforge {

struct VerifySettings {
  int grasps = 3;          // K: the top grasps by Q_net of every part on every candidate design
  double within = 0.05;    // candidates: designs whose FS is within this share of the best FS …
  int max_designs = 5;     // … at most this many, best FS first
  void validate(const std::string& field) const;  // InputError naming field.grasps etc.
};

// One grasp's nominal trial (or why it was not tried).
struct VerifiedGrasp {
  std::size_t pose = 0;              // index into the run's pose grid
  double theta = 0, y_o = 0, q_net = 0;
  bool simulated = false;            // false: not tried (see VerifiedPart::skipped)
  bool held = false;
  std::string failed_phase;          // "" when it held
  double slip_mm = 0, rotation_deg = 0;
  int tip_contacts = 0;
  // Every tip of both fingers bore on the part when the load began (sim::every_tip_bears):
  // the grasp the trial made is the planned one. nullopt: reused from a verify.json without it.
  std::optional<bool> every_tip_bore;
  bool reused = false;               // taken from an earlier run's verify.json
  std::string key;                   // what determines the trial (hex), the cache key
};

struct VerifiedPart {
  std::string name;
  std::vector<VerifiedGrasp> grasps;  // the top K by Q_net (SPEC §7's ranking), best first
  std::string skipped;                // why none was tried (a point cloud), else ""
  // The verified grasp: the best by Q_net of those that held, else the analytic best (0).
  std::size_t chosen = 0;
  bool held = false;                  // some grasp held
};

struct VerifiedDesign {
  std::size_t design = 0;             // index into the run's designs
  double d_f = 0, fs = 0;
  Design params;  // the design's parameters (issue 17 §1); d_f is params.d_f
  std::string label;  // design_label(params, the job's finger), set by the pipeline; empty: "d_f = … mm"
  std::vector<VerifiedPart> parts;    // job order
  int parts_held = 0;
};

struct Verification {
  VerifySettings settings;
  double grip_force = 0, load = 0;    // N: the run's gripper.force and hold.load
  int cycles = 0;                     // pick-and-place cycles of each trial
  std::size_t analytic = 0;           // the search's chosen design (index)
  std::size_t chosen = 0;             // the verified choice (index)
  std::vector<VerifiedDesign> designs;  // the candidates, best FS first
  std::size_t trials = 0, simulated = 0, reused = 0;
  [[nodiscard]] const VerifiedDesign& chosen_design() const;
};

// The candidate designs: feasible for the set, FS ≥ (1 − within)·best FS (rounded to 9
// decimals), best FS first (ties: SPEC §7's smaller d_f), at most max_designs. The analytic
// choice is always first. Empty when no design was chosen.
[[nodiscard]] std::vector<std::size_t> verify_candidates(const SearchResult& r, const VerifySettings& s);
// Part `part`'s top k feasible grasps on design `design` by SPEC §7's ranking (ranks_above).
[[nodiscard]] std::vector<std::size_t> top_grasps(const SearchResult& r, std::size_t part, std::size_t design,
                                                  int k);
// The designs and grasps to try, with each grasp's pose and Q_net and nothing simulated.
[[nodiscard]] Verification plan_verification(const SearchResult& r, const std::vector<std::string>& part_names,
                                             const VerifySettings& s);
// From the grasps' outcomes: each part's verified grasp and whether it held, each design's
// parts_held, and `chosen`: the most parts held, then the higher FS (rounded to 9 decimals),
// then the smaller d_f.
void choose_verified(Verification& v);

// result.json's "verify" (docs/result-json.md): the settings, the analytic and the verified
// choice, each candidate's grasps and outcomes, and the verified grasp per part.
[[nodiscard]] nlohmann::json verification_json(const Verification& v);

// "verified design: d_f = … (analytic choice …)" and a line per part of the verified design.
[[nodiscard]] std::string verification_text(const Verification& v);

}  // namespace fingerforge
