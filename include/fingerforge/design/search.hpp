#pragma once
// The pose × design search (SPEC §2–4, §6 Q_r, §7, §8): contacts of every grasp pose on
// every part for every fingertip design, the feasibility checks in SPEC §4 order, the four
// measures, the best grasp per part and design, the fingertip score and the chosen design.
// Pure functions of (job, seed): the same on any thread count.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/contact/finger_sweep.hpp"
#include "fingerforge/contact/point_band.hpp"
#include "fingerforge/contact/section.hpp"
#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/grasp_pose.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/grasp/quality.hpp"

namespace fingerforge {

// The outcome of SPEC §4's checks; the first that fails rejects. `paper` applies 1, 2, 3, 4,
// 5; `physical` replaces the finger-base check 3 by the finger collision of §11.2.
enum class Check : std::uint8_t {
  feasible = 0,
  no_contact = 1,
  contact_feasibility = 2,
  base_collision = 3,
  stroke = 4,
  force_closure = 5,
  finger_collision = 6,
};
inline constexpr int kNumRejections = 6;       // the size of a rejection count array (Check − 1)
[[nodiscard]] const char* check_name(Check c);  // "feasible", "no_contact", …
// The rejections a method can record, in the order its checks run.
[[nodiscard]] std::vector<Check> method_checks(Method m);

// The discrete pose space, θ-major: pose index = θ index × |y_o| + y_o index.
struct PoseGrid {
  std::vector<double> theta;  // rad
  std::vector<double> y_o;    // mm
  [[nodiscard]] std::size_t size() const { return theta.size() * y_o.size(); }
  [[nodiscard]] double theta_of(std::size_t pose) const { return theta[pose / y_o.size()]; }
  [[nodiscard]] double y_o_of(std::size_t pose) const { return y_o[pose % y_o.size()]; }
};
[[nodiscard]] PoseGrid make_grid(const GraspSpaceSettings& space);

// A part ready for the search: loaded, framed, cut at the contact plane. Immutable; not
// copyable once indexed (the index points into the section), but movable.
struct PreparedPart {
  PreparedPart() = default;
  PreparedPart(PreparedPart&& other) noexcept { *this = std::move(other); }
  PreparedPart& operator=(PreparedPart&& other) noexcept;
  PreparedPart(const PreparedPart& other) { *this = other; }
  PreparedPart& operator=(const PreparedPart& other);

  PartSpec spec;
  Part part;
  double z_c = 0.0;                 // contact plane z in O (mm)
  Section section;                  // meshes: the exact cross-section at z_c
  SectionIndex section_index;       // over `section`: single queries at arbitrary θ (Q_r)
  PointBand band;                   // point clouds: the points within r_pc of the plane
  SweepIndex sweep;                 // physical: the part over the fingers' height band (§11.2)
  [[nodiscard]] bool is_cloud() const { return part.is_point_cloud; }
  // Outward normal of a hit face (mesh) or point (cloud).
  [[nodiscard]] Vec3 n_out(std::uint32_t id) const;
  std::uint64_t part_key = 0;       // FNV-1a of the name (SPEC §6)
  grasp::QualitySettings quality;   // µ, box, d_f,max, ε settings
  std::optional<grasp::QualityModel> model;
};

// Loads the part and checks that the contact depth lies inside it. InputError otherwise,
// naming the part and the field.
[[nodiscard]] PreparedPart prepare_part(const PartSpec& spec, const Job& job);
[[nodiscard]] PreparedPart prepare_part(const PartSpec& spec, Part part, const Job& job);

struct Measures {
  double q_fc = 0, q_com = 0, q_r = 0, q_v = 0, q_net = 0;
  double v = 0;                     // Π σ_i
};

// One (part, design, pose): what the checks found and, when feasible, the measures.
struct PoseOutcome {
  Check check = Check::no_contact;
  std::array<double, 3> s{};                 // s_1, s_2, s_3 along x_g (valid unless no_contact)
  std::array<std::uint32_t, 3> face{};       // the hit faces (meshes) or points (clouds)
  // paper: the finger-base depth of check 3; physical: the larger finger-collision depth h_j of
  // §11.2 (valid from check 3 on). `finger` is the j of that h_j (1 or 2; 0 under paper).
  double h = 0.0;
  std::uint8_t finger = 0;
  Measures m;                                // valid when feasible
  [[nodiscard]] bool feasible() const { return check == Check::feasible; }
};

// The three contacts of a pose with contacts (inward unit normals, frame O), on the tip lines
// of `shape` (finger 1's tip, then finger 2's two: SPEC §2's CP1, CP2, CP3).
[[nodiscard]] grasp::ContactSet pose_contacts(const PreparedPart& part, const GraspPose& pose,
                                              const FingerShape& shape, const PoseOutcome& outcome);

// Per-thread scratch: the LP solver.
struct SearchWorkspace {
  explicit SearchWorkspace(grasp::LpBackend backend = grasp::LpBackend::in_house) : quality(backend) {}
  grasp::QualityWorkspace quality;
  std::uint64_t lp_solves = 0;
  std::uint64_t line_queries = 0;
};

// Every design for the poses of one θ: out[design][y_o index]. Line hits depend only on
// (θ, lateral offset) and are shared across poses and designs.
void evaluate_theta(const PreparedPart& part, const Job& job, const PoseGrid& grid, std::size_t theta_index,
                    SearchWorkspace& ws, std::vector<std::vector<PoseOutcome>>& out);

// Q_r of a feasible pose (SPEC §6): k perturbed poses from the exact random stream.
[[nodiscard]] double robustness(const PreparedPart& part, const Job& job, const GraspPose& pose,
                                const FingerShape& shape, SearchWorkspace& ws);

// Ranking with SPEC §7's tie rules: Q_net then Q_fc rounded to 9 decimals, then the pose
// order precedes() (smaller |y_o|, smaller θ, smaller signed y_o). True when a ranks above b.
[[nodiscard]] bool ranks_above(const Measures& a, const GraspPose& pose_a, const Measures& b,
                               const GraspPose& pose_b);

struct PartDesignSummary {
  std::size_t feasible = 0;
  std::array<std::size_t, kNumRejections> rejected{};  // indexed by Check − 1
  std::optional<std::size_t> best;    // pose index
  std::optional<std::size_t> worst;   // lowest Q_net (ties: lower Q_fc, then as best)
  std::optional<double> best_epsilon;
};

struct DesignSummary {
  double d_f = 0.0;
  bool feasible_for_set = false;
  double fs = 0.0;                    // mean best Q_net (only when feasible for the set)
  std::vector<PartDesignSummary> parts;
  std::string why_infeasible;         // names the part(s) and the check that rejected most
};

// Table 13's comparison for the chosen design: per part the top three by Q_net and by ε.
struct RankedGrasp {
  std::size_t pose = 0;
  double theta = 0, y_o = 0, q_net = 0, epsilon = 0, m_g = 0;
};
struct PartComparison {
  std::vector<RankedGrasp> by_q_net;
  std::vector<RankedGrasp> by_epsilon;
};
struct Comparison {
  std::vector<PartComparison> parts;
  double mean_m_g_q_net = 0.0;
  double mean_m_g_epsilon = 0.0;
};

struct SearchOptions {
  grasp::LpBackend lp = grasp::LpBackend::in_house;
  int threads = 0;                    // 0: all cores
  // Called from worker threads with (done, total) units of work; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct SearchStats {
  double search_s = 0.0;
  std::uint64_t poses = 0;            // (part, design, pose) evaluated
  std::uint64_t lp_solves = 0;
  std::uint64_t line_queries = 0;
};

// Every (part, design, pose) outcome of a run, compactly (issue 13: memory must not grow with
// the whole outcome of every pose): one byte per pose for its check, and the whole outcome of
// the feasible poses only. A rejected pose's contacts and depths are in the results store.
class OutcomeTable {
 public:
  OutcomeTable() = default;
  OutcomeTable(std::size_t parts, std::size_t designs, std::size_t thetas, std::size_t y_os);

  [[nodiscard]] std::size_t parts() const { return np_; }
  [[nodiscard]] std::size_t designs() const { return nd_; }
  [[nodiscard]] std::size_t poses() const { return nt_ * ny_; }

  // One θ's row of one (part, design): `row` holds the y_o count outcomes. Rows of distinct
  // (part, design, θ) may be set from different threads at once.
  void set_row(std::size_t part, std::size_t design, std::size_t theta, const PoseOutcome* row);

  [[nodiscard]] Check check(std::size_t part, std::size_t design, std::size_t pose) const {
    return static_cast<Check>(checks_[(part * nd_ + design) * nt_ * ny_ + pose]);
  }
  [[nodiscard]] bool feasible(std::size_t part, std::size_t design, std::size_t pose) const {
    return check(part, design, pose) == Check::feasible;
  }
  // The whole outcome of a feasible pose; of a rejected one, only its check.
  [[nodiscard]] PoseOutcome at(std::size_t part, std::size_t design, std::size_t pose) const;
  // f(pose, outcome) for each feasible pose of (part, design), in pose order.
  template <class F>
  void for_each_feasible(std::size_t part, std::size_t design, F&& f) const {
    const std::size_t base = (part * nd_ + design) * nt_;
    for (std::size_t t = 0; t < nt_; ++t) {
      for (const auto& [y, o] : feasible_[base + t]) f(t * ny_ + y, o);
    }
  }
  // The bytes held (for the run's memory figures).
  [[nodiscard]] std::size_t bytes() const;

 private:
  std::size_t np_ = 0, nd_ = 0, nt_ = 0, ny_ = 0;
  std::vector<std::uint8_t> checks_;                                        // [part][design][pose]
  std::vector<std::vector<std::pair<std::uint32_t, PoseOutcome>>> feasible_;  // [part][design][θ]: (y_o index, outcome)
};

struct SearchResult {
  PoseGrid grid;
  std::vector<double> designs;                              // d_f, in job order
  OutcomeTable outcomes;
  std::vector<DesignSummary> summaries;                     // per design
  std::optional<std::size_t> chosen;                        // design index
  std::string why_none;
  Comparison comparison;                                    // for the chosen design
  SearchStats stats;
};

// Runs the search over prepared parts. `parts` must outlive the result's use of it.
[[nodiscard]] SearchResult run_search(const std::vector<PreparedPart>& parts, const Job& job,
                                      const SearchOptions& options = {});

// The summaries, chosen design and comparison from outcomes already computed (by this
// process or read back from the results store).
void summarize(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& result,
               grasp::LpBackend lp = grasp::LpBackend::in_house);

}  // namespace fingerforge
