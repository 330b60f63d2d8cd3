#pragma once
// The results store (issue 4 item 6): SQLite, a row per (part, design, pose) with the check
// that rejected it and, when feasible, its measures and contacts (stored as a compressed
// block per (part, design, θ), schema 5), keyed by the part's cache key (a
// hash of its loaded geometry, its name — it keys Q_r — and every setting that affects
// the row). Runs record their provenance. Rows are pure functions of their key, so a rerun
// reuses them, and a run that was killed resumes where it stopped.
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "fingerforge/core/outcome.hpp"

namespace fingerforge::store {

// 1: parts, poses, runs, run_parts. 2: + attachments (files that belong to a run). 3: + the
// poses' finger (the finger of a finger-collision depth, SPEC §11.2). 4: + the poses' F_req and
// Q_hold. 5 (issue 16): a compressed block per (part, design, θ) instead of a row per pose, in
// which a rejected pose keeps only its check (docs/performance.md, "The store"). 6 (issue 17 §1):
// blocks and ε keyed by the design's parameters beyond d_f too (design_key(); '' for the
// paper's finger, which every earlier row is). A version 1–5 store is migrated in place when
// opened (migrated_from() tells); other versions are refused.
inline constexpr int kSchemaVersion = 6;

// Values in rows are quantised to 1e-6 (mm or rad) for the key, as SPEC §6 keys Q_r.

// One (part, design, pose) row: the core type (core/outcome.hpp), shared with the search and
// the report.
using fingerforge::PoseRow;

// The poses whose whole outcome the store keeps (the others keep only their check): feasible
// ones, and those the hold check rejected.
[[nodiscard]] inline bool keeps_outcome(Check c) { return c == Check::feasible || c == Check::hold; }

// One stored (part, design, θ) as the search reuses it: every pose's quantised y_o and check,
// in y_o order, and the whole rows of the rich ones (feasible, or rejected by the hold
// check), in the same order.
struct PoseBlock {
  std::string design;  // the design key beyond d_f (PoseRow::design)
  std::int64_t d_q = 0, theta_q = 0;
  std::vector<std::int64_t> y_q;
  std::vector<Check> check;
  std::vector<PoseRow> rich;
};

// A pose grid's quantised θ and y_o (quantize6) to their indices, to read a store's blocks back
// onto the grid (the report's pose maps, a run's per-pose checks). Immutable.
class GridIndex {
 public:
  GridIndex(const std::vector<double>& theta, const std::vector<double>& y_o);
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
  // For a block of this grid's θ: f(i, k) for each of its poses i in order, k the pose's grid
  // index (θ index × |y_o| + y_o index), npos for a y_o not on the grid. False (and no call)
  // for another grid's θ.
  template <class F>
  bool for_each_pose(const PoseBlock& b, F&& f) const {
    const auto t = theta_.find(b.theta_q);
    if (t == theta_.end()) return false;
    for (std::size_t i = 0; i < b.y_q.size(); ++i) {
      const auto y = y_.find(b.y_q[i]);
      f(i, y == y_.end() ? npos : t->second * ny_ + y->second);
    }
    return true;
  }

 private:
  std::unordered_map<std::int64_t, std::size_t> theta_, y_;
  std::size_t ny_ = 0;
};

// A Ferrari–Canny ε the summaries computed for a stored pose (design/search.hpp EpsilonCache).
struct StoredEpsilon {
  std::int64_t d_q = 0, theta_q = 0, y_q = 0;
  double epsilon = 0;
  std::string design;  // the design key beyond d_f (PoseRow::design)
};

struct PartRecord {
  std::string cache_key;        // hex
  std::string name;
  std::string file;
  std::string info_json;        // the part model summary (volume, com, box, …)
  std::string warnings_json;    // load warnings
  std::vector<double> section;  // segments at the contact plane: x0, y0, x1, y1, …
};

struct RunRecord {
  std::int64_t id = 0;
  std::string started;          // ISO 8601 UTC
  std::string finished;         // "" while unfinished
  std::string version, git_revision;
  std::string job_path;
  std::string settings_json;
  std::uint64_t seed = 0;
  int schema_version = kSchemaVersion;
  std::string result_json;      // "" until finished
};

class ResultsStore {
 public:
  // Opens (creating when missing) with WAL and a busy timeout, so that concurrent runs on
  // one file wait for each other. InputError for a file that is not a fingerforge store or
  // has another schema version, naming the file and the versions.
  static std::unique_ptr<ResultsStore> open(const std::filesystem::path& path);
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  // The part's id, inserting its record when the cache key is new.
  [[nodiscard]] std::int64_t part_id(const PartRecord& part);
  [[nodiscard]] std::optional<PartRecord> part(std::int64_t part_id) const;

  // All rows stored for a part, in key order. A rejected pose's row has its key and its check
  // only (schema 5); a feasible one, or one the hold check rejected, all its fields bit for bit.
  [[nodiscard]] std::vector<PoseRow> rows(std::int64_t part_id) const;
  // The rows of one design of a part with θ (quantised) in [theta_q_lo, theta_q_hi], in key order.
  [[nodiscard]] std::vector<PoseRow> rows(std::int64_t part_id, std::int64_t d_q,
                                          std::int64_t theta_q_lo = std::numeric_limits<std::int64_t>::min(),
                                          std::int64_t theta_q_hi = std::numeric_limits<std::int64_t>::max()) const;
  // The same rows as blocks (what a rerun reuses, without a row per rejected pose).
  [[nodiscard]] std::vector<PoseBlock> blocks(std::int64_t part_id, std::int64_t d_q,
                                              std::int64_t theta_q_lo = std::numeric_limits<std::int64_t>::min(),
                                              std::int64_t theta_q_hi = std::numeric_limits<std::int64_t>::max()) const;
  // Both for a design beyond d_f (its design key; the two above are the paper finger's, key '').
  [[nodiscard]] std::vector<PoseRow> rows(std::int64_t part_id, const std::string& design, std::int64_t d_q,
                                          std::int64_t theta_q_lo, std::int64_t theta_q_hi) const;
  [[nodiscard]] std::vector<PoseBlock> blocks(std::int64_t part_id, const std::string& design, std::int64_t d_q,
                                              std::int64_t theta_q_lo, std::int64_t theta_q_hi) const;
  // Inserts in one transaction; rows already present are kept (they are equal).
  void insert(std::int64_t part_id, const std::vector<PoseRow>& rows);
  // The same for rows held elsewhere (the search's batches, without copying them).
  void insert(std::int64_t part_id, std::vector<const PoseRow*> rows);
  [[nodiscard]] std::size_t row_count(std::int64_t part_id) const;

  // The ε stored for a part's poses under ε's options (cone edges, torque scale ρ in mm): the
  // part's key fixes the geometry, µ and the finger; these two complete what ε depends on.
  [[nodiscard]] std::vector<StoredEpsilon> epsilons(std::int64_t part_id, int cone_edges, double torque_scale) const;
  // Adds them in one transaction (a value already stored is kept: it is equal).
  void put_epsilons(std::int64_t part_id, int cone_edges, double torque_scale, const std::vector<StoredEpsilon>& values);

  [[nodiscard]] std::int64_t begin_run(const RunRecord& run);
  void add_run_part(std::int64_t run_id, std::int64_t part_id, int position);
  void finish_run(std::int64_t run_id, const std::string& result_json);
  [[nodiscard]] std::optional<RunRecord> run(std::int64_t run_id) const;
  [[nodiscard]] std::optional<std::int64_t> latest_finished_run() const;
  [[nodiscard]] std::vector<std::int64_t> run_parts(std::int64_t run_id) const;  // in job order

  // Files that belong to a run (e.g. "fingers/preview.png", "validation.json"), so that the
  // report can be drawn from the store alone. Putting a name again replaces its data.
  void put_attachment(std::int64_t run_id, const std::string& name, const std::string& data);
  void remove_attachment(std::int64_t run_id, const std::string& name);  // none there: nothing
  [[nodiscard]] std::optional<std::string> attachment(std::int64_t run_id, const std::string& name) const;
  [[nodiscard]] std::vector<std::string> attachment_names(std::int64_t run_id) const;

  // The schema version this file had when opened, if open() migrated it (0 otherwise).
  [[nodiscard]] int migrated_from() const { return migrated_from_; }

  // PRAGMA integrity_check == "ok".
  [[nodiscard]] bool integrity_ok() const;

 private:
  ResultsStore() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  int migrated_from_ = 0;
};

// ISO 8601 UTC time now, e.g. "2026-12-13T02:15:00Z".
[[nodiscard]] std::string utc_now();

}  // namespace fingerforge::store
