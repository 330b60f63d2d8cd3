#pragma once
// The pose × design search (SPEC §2–4, §6 Q_r, §7, §8): contacts of every grasp pose on
// every part for every fingertip design, the feasibility checks in SPEC §4 order, the four
// measures, the best grasp per part and design, the fingertip score and the chosen design.
// Pure functions of (job, seed): the same on any thread count.
#include <atomic>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "fingerforge/contact/finger_sweep.hpp"
#include "fingerforge/contact/point_band.hpp"
#include "fingerforge/contact/section.hpp"
#include "fingerforge/core/outcome.hpp"
#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/grasp_pose.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/grasp/quality.hpp"

namespace fingerforge {

// The discrete pose space, θ-major: pose index = θ index × |y_o| + y_o index.
struct PoseGrid {
  std::vector<double> theta;  // rad
  std::vector<double> y_o;    // mm
  [[nodiscard]] std::size_t size() const { return theta.size() * y_o.size(); }
  [[nodiscard]] double theta_of(std::size_t pose) const { return theta[pose / y_o.size()]; }
  [[nodiscard]] double y_o_of(std::size_t pose) const { return y_o[pose % y_o.size()]; }
};
[[nodiscard]] PoseGrid make_grid(const GraspSpaceSettings& space);
// The pose an outcome was evaluated at: the grid's (θ, y_o) of `pose`, with the solved θ when
// grasp_space.theta_solve moved it (issue 17 §2).
[[nodiscard]] inline GraspPose pose_of(const PoseGrid& grid, std::size_t pose, const PoseOutcome& o) {
  return {o.theta_at(grid.theta_of(pose)), grid.y_o_of(pose)};
}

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
  // physical: the candidates for the hold check's load point (§11.3), over the mesh's vertices
  // or the cloud's points. Shared: immutable once built.
  std::shared_ptr<const grasp::LoadPointIndex> load_points;
  [[nodiscard]] bool is_cloud() const { return part.is_point_cloud; }
  // Outward normal of a hit face (mesh) or point (cloud).
  [[nodiscard]] Vec3 n_out(std::uint32_t id) const;
  std::uint64_t part_key = 0;       // FNV-1a of the name (SPEC §6)
  grasp::QualityModelSettings quality;   // µ, box, d_f,max, ε settings
  std::optional<grasp::QualityModel> model;
};

// Loads the part and checks that the contact depth lies inside it. InputError otherwise,
// naming the part and the field.
[[nodiscard]] PreparedPart prepare_part(const PartSpec& spec, const Job& job);
[[nodiscard]] PreparedPart prepare_part(const PartSpec& spec, Part part, const Job& job);

// The contacts of a pose with contacts (inward unit normals, frame O), on the tip lines of
// `shape`: finger 1's tips, then finger 2's two (SPEC §2's CP1, CP2, CP3; with two tips on
// finger 1, issue 17 §1, CP1a, CP1b, CP2, CP3).
[[nodiscard]] std::vector<Contact> pose_contacts(const PreparedPart& part, const GraspPose& pose,
                                                 const FingerShape& shape, const PoseOutcome& outcome);

// Per-thread scratch (the Model/Workspace pattern of CONVENTIONS habit 3): the LP solver and
// one θ's line hits, kept between calls so that a θ allocates nothing once the first has run;
// and the counts the run's SearchStats sum.
struct SearchWorkspace {
  explicit SearchWorkspace(grasp::LpBackend backend = grasp::LpBackend::in_house)
      : quality(backend), hold(grasp::make_hold_solver(backend)) {}
  explicit SearchWorkspace(grasp::QualityWorkspace q)
      : quality(std::move(q)), hold(grasp::make_hold_solver(quality.lp().backend())) {}
  grasp::QualityWorkspace quality;
  std::unique_ptr<grasp::HoldSolver> hold;         // physical's hold LP (§11.3), the same backend
  grasp::HoldRequest hold_request;                 // reused: its contacts keep their storage
  grasp::HoldResult hold_result;
  std::unordered_map<double, LineHits> line_hits;  // lateral offset → hits, for the θ in hand
  // grasp_space.theta_solve: finger 2's hits at the solver's sample θs around the θ in hand, one
  // map (lateral offset → hit) per sample.
  std::vector<std::unordered_map<double, LineHit>> solve_hits;
  // … and the hits and plate extents at the solved θs (quantised to the micro-radian, so that a
  // face's one normal serves every design and y_o): (θ_q, lateral offset) → hits, (θ_q, y_o
  // index) → extent. Memoisation only: the values are those of single queries.
  struct SolvedKey {
    std::int64_t theta_q = 0;
    double x = 0.0;
    bool operator==(const SolvedKey&) const = default;
  };
  struct SolvedHash {
    std::size_t operator()(const SolvedKey& k) const noexcept {
      return std::hash<std::int64_t>()(k.theta_q) * 0x9E3779B97F4A7C15ull ^ std::hash<double>()(k.x);
    }
  };
  std::unordered_map<SolvedKey, LineHits, SolvedHash> solved_hits;
  std::unordered_map<SolvedKey, SweepExtent, SolvedHash> solved_plates;
  grasp::QualityResult quality_result;             // force closure's, kept between poses
  grasp::QualityResult4 quality_result4;           // … of four contacts (a 2 + 2 finger)
  template <int N>
  grasp::QualityResultOf<N>& quality_result_of() {
    if constexpr (N == 4) return quality_result4;
    else return quality_result;
  }
  std::vector<std::vector<PoseOutcome>> slab;       // evaluate_theta's out[design][y_o] for the loop
  std::uint64_t lp_solves = 0;
  std::uint64_t line_queries = 0;
  // LP solves that ended in numerical trouble (grasp/lp.hpp): such a pose is rejected by
  // force closure, as before, and counted here so that the run can say so.
  std::uint64_t lp_numerical_trouble = 0;
  std::uint64_t theta_solve_tries = 0, theta_solved = 0;  // SearchStats'
};

// What one (part, θ) task computes that no design changes — the oriented section, the plate
// extents, the line hits by lateral offset and those of θ solving — kept between the
// optimiser's one-design searches of one grid (issue 17 §3), which would otherwise redo it for
// every design. Memoisation only: every value is that of its single query. A memo holds at
// most kThetaMemoLimit line hits (it starts again beyond: designs off the ranges' steps bring
// new lateral offsets).
struct ThetaMemo {
  std::optional<OrientedSection> section;
  std::optional<OrientedSweep> sweep;
  std::vector<std::optional<SweepExtent>> plate;  // per y_o index
  std::unordered_map<double, LineHits> line_hits;
  std::vector<std::unordered_map<double, LineHit>> solve_hits;
  std::unordered_map<SearchWorkspace::SolvedKey, LineHits, SearchWorkspace::SolvedHash> solved_hits;
  std::unordered_map<SearchWorkspace::SolvedKey, SweepExtent, SearchWorkspace::SolvedHash> solved_plates;
};
inline constexpr std::size_t kThetaMemoLimit = 20000;

// Every design for the poses of one θ: out[design][y_o index]. Line hits depend only on
// (θ, lateral offset) and are shared across poses and designs. With `memo` (a mesh part's
// (part, θ)), what it holds is used and what is computed is added to it.
void evaluate_theta(const PreparedPart& part, const Job& job, const PoseGrid& grid, std::size_t theta_index,
                    SearchWorkspace& ws, std::vector<std::vector<PoseOutcome>>& out);
// The same for the finger shapes of the designs, built once (design_shapes): out[design] in
// their order.
void evaluate_theta(const PreparedPart& part, const Job& job, const std::vector<FingerShape>& shapes,
                    const PoseGrid& grid, std::size_t theta_index, SearchWorkspace& ws,
                    std::vector<std::vector<PoseOutcome>>& out, ThetaMemo* memo = nullptr);
// The job's finger for each design, in order.
[[nodiscard]] std::vector<FingerShape> design_shapes(const FingerSettings& finger, const std::vector<Design>& designs);

// F_req of a pose that passed checks 1–5 (SPEC §11.3): the least grip force per finger that
// holds the part against its weight and the job's test load at the load point, with the
// contacts on their fingers (CP1 on finger 1, CP2 and CP3 on finger 2). +∞ when no force holds
// (or the LP ended in numerical trouble, counted in ws.lp_numerical_trouble). Needs
// part.load_points (prepare_part builds it under physical).
[[nodiscard]] double hold_force(const PreparedPart& part, const Job& job, const Vec3& x_g,
                                const grasp::ContactSet& contacts, SearchWorkspace& ws);
// … of four contacts (CP1a, CP1b on finger 1; the load point farthest from their hull).
[[nodiscard]] double hold_force(const PreparedPart& part, const Job& job, const Vec3& x_g,
                                const grasp::ContactSet4& contacts, SearchWorkspace& ws);

// Q_r of a feasible pose (SPEC §6): k perturbed poses from the exact random stream, with the
// job's choice of SPEC §11.4's contact check (quality.robustness.contact_check, by default on
// under physical, off under paper).
[[nodiscard]] double robustness(const PreparedPart& part, const Job& job, const GraspPose& pose,
                                const FingerShape& shape, SearchWorkspace& ws);
// The same with the contact check on or off, whatever the job says: off, a perturbed pose
// counts when its three lines hit the part and it is in force closure with Q_fc ≥ α (SPEC §6);
// on, it must also pass checks 2, 3 (paper) or §11.2 (physical) and 4 there (§11.4). The same
// draws, in the same order, either way.
[[nodiscard]] double robustness(const PreparedPart& part, const Job& job, const GraspPose& pose,
                                const FingerShape& shape, SearchWorkspace& ws, bool contact_check);

// Ranking with SPEC §7's tie rules: Q_net then Q_fc rounded to 9 decimals, then the pose
// order precedes() (smaller |y_o|, smaller θ, smaller signed y_o). True when a ranks above b.
[[nodiscard]] bool ranks_above(const Measures& a, const GraspPose& pose_a, const Measures& b,
                               const GraspPose& pose_b);

// Q_r of a reported grasp both ways (SPEC §6 and §11.4): the one the job's setting chose is its
// Q_r in Q_net; the other is computed for the reported grasps only, after the search.
struct QrVariants {
  double lines = 0.0;          // contact_check off: the three lines hit, force closure, Q_fc ≥ α
  double contact_check = 0.0;  // on: and checks 2, 3 or §11.2, and 4 at the perturbed pose
};

struct PartDesignSummary {
  std::size_t feasible = 0;
  RejectionCounts rejected{};          // indexed by Check (at(rejected, c))
  std::optional<std::size_t> best;    // pose index
  std::optional<std::size_t> worst;   // lowest Q_net (ties: lower Q_fc, then as best)
  std::optional<double> best_epsilon;
  std::optional<QrVariants> best_q_r, worst_q_r;  // set with best and worst by summarize()
};

struct DesignSummary {
  Design design;                      // the design's parameters (issue 17 §1)
  bool feasible_for_set = false;
  double score = 0.0;                 // FS, the fingertip score: mean best Q_net (only when feasible for the set)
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
  std::uint64_t lp_numerical_trouble = 0;  // LP solves in numerical trouble (rejected by force closure)
  // grasp_space.theta_solve (issue 17 §2): poses that failed contact feasibility on the grid and
  // were searched for a θ, and those evaluated at a solved θ.
  std::uint64_t theta_solve_tries = 0;
  std::uint64_t theta_solved = 0;
};

// Every (part, design, pose) outcome of a run, compactly (issue 13: memory must not grow with
// the whole outcome of every pose; issue 16: nor with a byte per pose): the whole outcome of
// the feasible poses, and per (part, design) how many poses each check rejected. A rejected
// pose's check (and its contacts and depths) is in the results store; a table made with
// `pose_checks` (run_search's, which has no store) also keeps one byte per pose for it.
class OutcomeTable {
 public:
  OutcomeTable() = default;
  OutcomeTable(std::size_t parts, std::size_t designs, std::size_t thetas, std::size_t y_os, bool pose_checks = true);

  [[nodiscard]] std::size_t parts() const { return np_; }
  [[nodiscard]] std::size_t designs() const { return nd_; }
  [[nodiscard]] std::size_t poses() const { return nt_ * ny_; }

  // One θ's row of one (part, design): `row` holds the y_o count outcomes. Rows of distinct
  // (part, design, θ) may be set from different threads at once; each row once.
  void set_row(std::size_t part, std::size_t design, std::size_t theta, const PoseOutcome* row);
  // The same from its parts: the y_o count checks, and the feasible poses' (y_o index,
  // outcome) in y_o order (a rerun's reuse, without a whole outcome per rejected pose).
  void set_row(std::size_t part, std::size_t design, std::size_t theta, const Check* checks,
               std::vector<std::pair<std::uint32_t, PoseOutcome>> feasible);

  // Whether every pose's check is kept (check() may be called).
  [[nodiscard]] bool has_pose_checks() const { return pose_checks_; }
  // A pose's check: only on a table with pose checks (otherwise read it from the store).
  [[nodiscard]] Check check(std::size_t part, std::size_t design, std::size_t pose) const;
  // From the feasible outcomes, on every table.
  [[nodiscard]] bool feasible(std::size_t part, std::size_t design, std::size_t pose) const {
    return find(part, design, pose) != nullptr;
  }
  // The poses of (part, design) each check rejected; a row never set counts as no contact.
  [[nodiscard]] RejectionCounts rejected(std::size_t part, std::size_t design) const;
  [[nodiscard]] std::size_t feasible_count(std::size_t part, std::size_t design) const;
  // The whole outcome of a feasible pose; of a rejected one, only its check (on a table with
  // pose checks; an assertion otherwise).
  [[nodiscard]] PoseOutcome at(std::size_t part, std::size_t design, std::size_t pose) const;
  // f(pose, outcome) for each feasible pose of (part, design), in pose order.
  template <class F>
  void for_each_feasible(std::size_t part, std::size_t design, F&& f) const {
    const std::size_t base = (part * nd_ + design) * nt_;
    for (std::size_t t = 0; t < nt_; ++t) {
      for (const auto& [y, o] : feasible_[base + t]) f(t * ny_ + y, o);
    }
  }
  // Design `from_design` of `from` (a table of the same parts and grid) as design `to_design`.
  void copy_design(const OutcomeTable& from, std::size_t from_design, std::size_t to_design);
  // The bytes held (for the run's memory figures).
  [[nodiscard]] std::size_t bytes() const;

 private:
  // A count that rows of different θ add to from their threads; copied by value.
  struct Count {
    std::atomic<std::uint64_t> n{0};
    Count() = default;
    Count(const Count& o) : n(o.n.load(std::memory_order_relaxed)) {}
    Count& operator=(const Count& o) {
      n.store(o.n.load(std::memory_order_relaxed), std::memory_order_relaxed);
      return *this;
    }
  };
  [[nodiscard]] const PoseOutcome* find(std::size_t part, std::size_t design, std::size_t pose) const;
  void count_row(std::size_t part, std::size_t design, std::size_t theta, const RejectionCounts& row);

  std::size_t np_ = 0, nd_ = 0, nt_ = 0, ny_ = 0;
  bool pose_checks_ = true;                                                 // the constructor's pose_checks
  std::vector<std::uint8_t> checks_;                                        // [part][design][pose]; empty without pose checks
  std::vector<std::vector<std::pair<std::uint32_t, PoseOutcome>>> feasible_;  // [part][design][θ]: (y_o index, outcome)
  std::vector<Count> counts_;                                               // [part][design][check]: poses (feasible's slot: feasible)
  std::vector<std::uint8_t> row_set_;                                       // [part][design][θ]: the row was set
};

struct SearchResult {
  PoseGrid grid;
  std::vector<Design> designs;                              // design_space(job.finger): d_f innermost, in job order
  OutcomeTable outcomes;
  std::vector<DesignSummary> summaries;                     // per design
  std::optional<std::size_t> chosen;                        // design index
  std::string why_none;
  Comparison comparison;                                    // for the chosen design
  SearchStats stats;
};

// One (part, θ) of the search: the unit of its parallel loop.
struct SearchTask {
  std::size_t part = 0, theta = 0;
};

// Where a SearchLoop's tasks are evaluated when not on this process's threads (issue 19: the
// other ranks of an MPI run, fingerforge/cluster/cluster.hpp). `evaluate` must hand back, for
// every task, the slab the local loop would have computed (slab[design][y_o index]; only each
// pose's check and, for the poses the store keeps whole — feasible or rejected by the hold
// check — its whole outcome, are read) with the counts its evaluation added; on the calling
// thread, in any order. An error is rethrown to the run.
class TaskExecutor {
 public:
  virtual ~TaskExecutor() = default;
  using Done = std::function<void(std::size_t k, std::vector<std::vector<PoseOutcome>>& slab, const SearchStats& counts)>;
  // Once per run, after its parts are prepared: what the tasks will be evaluated on.
  virtual void begin(const std::vector<PreparedPart>& parts, const Job& job, grasp::LpBackend lp) = 0;
  virtual void evaluate(const std::vector<SearchTask>& tasks, const std::vector<Design>& designs, const Done& done) = 0;
  // How many tasks it evaluates at once (after begin): the search hands it at least that many.
  [[nodiscard]] virtual std::size_t lanes() const = 0;
};

// The search loop, shared by run_search and run_design (which reuses stored rows and stores
// the rest): the outcome table of a result filled by (part, θ) tasks in parallel, one
// SearchWorkspace per thread.
class SearchLoop {
 public:
  // Sets r's grid, designs (`designs`, or else the job's design space) and an outcome table for
  // `parts`; both must outlive the loop. `pose_checks`: the table keeps every pose's check
  // (OutcomeTable; false where a store holds them, as in a design run).
  SearchLoop(const std::vector<PreparedPart>& parts, const Job& job, grasp::LpBackend lp, SearchResult& r,
             const std::vector<Design>* designs = nullptr, bool pose_checks = true);
  ~SearchLoop();
  SearchLoop(const SearchLoop&) = delete;
  SearchLoop& operator=(const SearchLoop&) = delete;

  // slab[design][y_o index] of task k, from the worker thread that evaluated it.
  using Sink = std::function<void(std::size_t k, const std::vector<std::vector<PoseOutcome>>& slab)>;
  // Keeps each (part, θ)'s memo between loops (ThetaMemo): memos[part × θ count + θ] (may be
  // null; must outlive the loop's runs).
  void set_memos(std::vector<ThetaMemo>* memos) { memos_ = memos; }
  // Evaluates the tasks through `executor` instead of on this process's threads (may be null).
  void set_executor(TaskExecutor* executor) { executor_ = executor; }
  // Evaluates the tasks in parallel (in the caller's task arena), sets their rows in the
  // outcome table and then hands each task's slab to `sink` (may be empty).
  void run(const std::vector<SearchTask>& tasks, const Sink& sink = {});
  // Adds the workspaces' counts (LP solves, line queries, numerical trouble) to `stats`.
  void add_counts(SearchStats& stats) const;

 private:
  struct Workspaces;
  const std::vector<PreparedPart>& parts_;
  const Job& job_;
  SearchResult& r_;
  std::vector<FingerShape> shapes_;  // r_.designs'
  std::unique_ptr<Workspaces> ws_;
  std::vector<ThetaMemo>* memos_ = nullptr;
  TaskExecutor* executor_ = nullptr;
  SearchStats remote_counts_;  // what the executor's evaluations counted
};

// Runs the search over prepared parts. `parts` must outlive the result's use of it.
[[nodiscard]] SearchResult run_search(const std::vector<PreparedPart>& parts, const Job& job,
                                      const SearchOptions& options = {});

// ε (a Qhull hull, ~1.4 ms) of the grasps the summaries report, kept between runs by the
// results store (issue 16: a rerun of a large grid spent most of its time on them). `known`
// holds what an earlier run computed, by (part, design, pose); the summaries add to
// `computed` what they had to compute, in a fixed order. ε is a pure function of the
// contacts, µ and the baseline's options, which the part's key and the store's key fix.
struct EpsilonCache {
  struct Key {
    std::size_t part = 0, design = 0, pose = 0;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const noexcept {
      return std::hash<std::size_t>()((k.part * 1000003u + k.design) * 0x9E3779B97F4A7C15ull + k.pose);
    }
  };
  std::unordered_map<Key, double, Hash> known;
  std::vector<std::pair<Key, double>> computed;
  // The known ε of `k`, or null (read-only: safe from parallel tasks).
  [[nodiscard]] const double* find(const Key& k) const {
    const auto it = known.find(k);
    return it == known.end() ? nullptr : &it->second;
  }
  // A value computed here: known from now on, and to be stored.
  void add(const Key& k, double eps) {
    computed.emplace_back(k, eps);
    known.emplace(k, eps);
  }
};

// Each design's summary (feasible poses, best and worst, FS) from the outcome table, without ε,
// the Q_r variants or the chosen design: what the optimiser needs of a design (issue 17 §3).
void summarize_designs(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& result);

// The summaries, chosen design and comparison from outcomes already computed (by this
// process or read back from the results store); ε from `cache` where it has it.
void summarize(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& result,
               grasp::LpBackend lp = grasp::LpBackend::in_house, EpsilonCache* cache = nullptr);

// Makes `design` the chosen design (design --verify's choice) and redoes Table 13's comparison
// for it.
void set_chosen(const std::vector<PreparedPart>& parts, const Job& job, SearchResult& result, std::size_t design,
                grasp::LpBackend lp = grasp::LpBackend::in_house, EpsilonCache* cache = nullptr);

}  // namespace fingerforge
