#pragma once
// The words of one pose's result, shared by the search (design), the results store and the
// report (report ↛ design, so they live here): the checks of SPEC §4 and §11.2, each method's
// order of them, the rule that names the check ruling a part out, the measures and outcome
// of one (part, design, pose) and its stored row; and the report's figure file names.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/settings.hpp"
#include "fingerforge/core/types.hpp"

namespace fingerforge {

// The outcome of SPEC §4's checks; the first that fails rejects. `paper` applies 1, 2, 3, 4,
// 5; `physical` replaces the finger-base check 3 by the finger collision of §11.2 and adds
// the hold check of §11.3 after 5. The values
// are stored (the poses' check column): never renumber, only append.
enum class Check : std::uint8_t {
  feasible = 0,
  no_contact = 1,
  contact_feasibility = 2,
  base_collision = 3,
  stroke = 4,
  force_closure = 5,
  finger_collision = 6,
  hold = 7,  // physical: F_req > gripper.force (SPEC §11.3)
};
inline constexpr int kNumChecks = 8;  // Check values 0 … kNumChecks − 1
// result.json's and the CSVs' key: "feasible", "no_contact", "contact_feasibility", …
[[nodiscard]] const char* check_name(Check c);
// The report's words: "feasible", "no contact", "contact feasibility", "finger-base collision", …
[[nodiscard]] const char* check_label(Check c);
// The rejections a method can record, in the order its checks run.
[[nodiscard]] std::vector<Check> method_checks(Method m);

// Rejected poses per check, indexed by the Check value (feasible's slot unused).
using RejectionCounts = std::array<std::size_t, kNumChecks>;
[[nodiscard]] inline std::size_t& at(RejectionCounts& r, Check c) { return r[static_cast<std::size_t>(c)]; }
[[nodiscard]] inline std::size_t at(const RejectionCounts& r, Check c) { return r[static_cast<std::size_t>(c)]; }

// The check that rules a part out (issue 13): the last one, in the method's order, that
// rejected any pose — it rejected every pose that passed all the checks before it. Its
// position in `order` (0 when none rejected anything).
[[nodiscard]] std::size_t decisive_check(std::span<const Check> order, const RejectionCounts& rejected);

// The four measures of a feasible grasp (SPEC §6), physical's hold measure (§11.3) and
// their weighted sum.
struct Measures {
  double q_fc = 0, q_com = 0, q_r = 0, q_v = 0, q_net = 0;
  double v = 0;                     // Π σ_i
  // physical only (0 under paper): the least grip force per finger that holds the part against
  // its weight and the test load (N; +∞ when none does), and Q_hold = clamp(1 − F_req / force, 0, 1).
  // Set from the hold check on: for feasible poses and those the hold check rejected.
  double f_req = 0, q_hold = 0;
};

// Q_net of a pose's measures under the weights w (core/rules.hpp).
[[nodiscard]] inline double q_net(const QualityWeights& w, const Measures& m) {
  return q_net(w, m.q_fc, m.q_com, m.q_r, m.q_v, m.q_hold);
}

// One (part, design, pose): what the checks found and, when feasible, the measures.
struct PoseOutcome {
  Check check = Check::no_contact;
  // The contacts' s along x_g and hit faces (meshes) or points (clouds), valid unless
  // no_contact: finger 1's tips, then finger 2's two — s_1, s_2, s_3 for SPEC §2's three
  // contacts, and with two tips on finger 1 (issue 17 §1) s_1a, s_1b, s_2, s_3.
  std::uint8_t n_contacts = 3;               // 3 or 4: how many of s and face are used
  std::array<double, 4> s{};
  std::array<std::uint32_t, 4> face{};
  // paper: the finger-base depth of check 3; physical: the larger finger-collision depth h_j of
  // §11.2 (valid from check 3 on). `finger` is the j of that h_j (1 or 2; 0 under paper).
  double h = 0.0;
  std::uint8_t finger = 0;
  Measures m;                                // valid when feasible
  // grasp_space.theta_solve (issue 17 §2): the θ the pose was evaluated at when its grid θ's
  // contacts failed contact feasibility and a θ within half a step made finger 2's tips touch
  // equally; unset for a pose evaluated at its grid θ. Everything above is of that θ.
  std::optional<double> solved_theta;
  [[nodiscard]] bool feasible() const { return check == Check::feasible; }
  // The θ of the contacts and measures: the solved θ, else the grid's.
  [[nodiscard]] double theta_at(double grid_theta) const { return solved_theta.value_or(grid_theta); }
};


// One pose as the results store holds it: its outcome, its key and its contacts.
struct PoseRow : PoseOutcome {
  // The design's parameters beyond d_f (issue 17 §1, design_key() in design/run.cpp): '' for the
  // paper's finger (one tip on finger 1 at offset 0, the job's one h_t, which the part's key holds).
  std::string design;
  std::int64_t d_q = 0, theta_q = 0, y_q = 0;  // quantised d_f (mm), θ (rad), y_o (mm): quantize6 (core/rules.hpp)
  bool has_contacts = false;                   // every check but no_contact found them
  std::array<Contact, 4> contacts{};           // frame O, inward unit normals; the first n_contacts
};

// The figure files `fingerforge report` writes into figures/ (name prefixes, .svg and .png)
// and its one PDF: what a later run or report may remove as its own.
[[nodiscard]] bool is_report_figure_file(const std::string& filename);

}  // namespace fingerforge
