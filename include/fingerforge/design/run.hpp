#pragma once
// A whole design run (issue 4): load the parts, reuse what the results store already has,
// compute the rest in parallel, summarise, store, and write the outputs. The library side
// of `fingerforge design`.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingerforge/design/job.hpp"
#include "fingerforge/design/optimise.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/design/verify.hpp"

namespace fingerforge {

// The size of a run, known from the job alone (issue 13): what it will compute and hold.
struct RunEstimate {
  std::uint64_t parts = 0, designs = 0, poses = 0;  // poses per (part, design)
  std::uint64_t evaluations = 0;                     // parts × designs × poses
  double memory_bytes = 0.0;                         // peak, measured per evaluation (docs/performance.md)
  double store_bytes = 0.0;                          // added to the results store
};
[[nodiscard]] RunEstimate estimate_run(const Job& job);
// "3 parts × 15 designs × 1,323 poses = 59,535 pose evaluations (about 101 MB of memory, 953 kB of store)"
[[nodiscard]] std::string estimate_text(const RunEstimate& e);
// The default limit on a run's pose evaluations: a run at the limit needs about 420 MB of
// memory, 320 MB of store and 15–20 s on 2 cores (docs/performance.md); --max-poses raises it
// (a 10^8-pose run took 83 s and 215 MB).
inline constexpr std::uint64_t kDefaultMaxEvaluations = 20'000'000;

struct DesignRunOptions {
  std::filesystem::path out_dir = "out";
  std::optional<std::filesystem::path> db;   // default out_dir/fingerforge.db
  grasp::LpBackend lp = grasp::LpBackend::in_house;
  int threads = 0;                           // 0: all cores
  bool write_outputs = true;                 // result.json and the CSV tables
  // Refuse a job of more pose evaluations than this before any work (InputError naming the
  // keys that size it and the estimate); `--max-poses` raises it.
  std::uint64_t max_evaluations = kDefaultMaxEvaluations;
  // (stage, done, total): stage "load", "search"; called from worker threads.
  std::function<void(const char*, std::size_t, std::size_t)> progress;
  // A cooperative stop (a binding's Ctrl-C, issue 18 §1): polled on the calling thread after
  // the parts are loaded and after each chunk of θ is computed (for the optimiser, each design's
  // chunks). When it returns true the run stores the rows it computed, as a killed run would
  // have, and throws Interrupted; a rerun on the same store reuses them. Empty: never stops.
  std::function<bool()> should_stop;
  // The outcome table keeps every pose's check in memory too (a byte per pose), for a caller
  // whose store does not outlive the run (the Python package's temporary store); otherwise
  // pose_checks() reads a rejected pose's check from the store.
  bool keep_pose_checks = false;
  // The search's tasks evaluated elsewhere (issue 19: the other ranks of an MPI run); null: on
  // this process's threads. The results are the same either way.
  TaskExecutor* executor = nullptr;
};

// What run_design throws when DesignRunOptions::should_stop asked it to stop. Not an
// InputError: the job was fine. Declared here rather than in core/error.hpp, which nearly every
// file includes, because only a design run stops this way.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StageTimes {
  // store_s: the time the store held the run back (its reads, waiting for its writer, the
  // run's record); store_writer_s: the writer thread's own time, beside the search.
  double load_s = 0, search_s = 0, store_s = 0, output_s = 0, total_s = 0;
  double store_writer_s = 0;
};

struct DesignRun {
  Job job;
  std::vector<PreparedPart> parts;
  SearchResult result;
  std::int64_t run_id = 0;
  std::filesystem::path db_path;
  std::filesystem::path out_dir;             // where result.json and the tables were written
  std::string started;                       // ISO 8601 UTC
  std::uint64_t computed_rows = 0;           // (part, design, pose) evaluated this run
  std::uint64_t reused_rows = 0;             // taken from the store
  std::uint64_t epsilons_computed = 0;       // ε hulls the summaries computed (the rest came from the store)
  StageTimes times;
  Warnings warnings;                         // run-level: e.g. the store was migrated
  // design --verify (design/verify.hpp): set once the trials chose the design; result.chosen is
  // then the verified design, and result.json, the tables and the summary follow it.
  std::optional<Verification> verification;
  // optimiser: nlopt (issue 17 §3): every design it evaluated, in order; result.designs are the
  // same designs in design-space order.
  std::optional<OptimiserTrace> optimiser;
};

[[nodiscard]] DesignRun run_design(const Job& job, const DesignRunOptions& options);

// Every pose's check of (part, design) of a run, in pose order: from the outcome table when it
// keeps them (run_search's), else read from the run's results store, where a design run's
// table leaves them (issue 16: no byte per pose in memory). InputError when the store lacks a
// pose of the run.
[[nodiscard]] std::vector<Check> pose_checks(const DesignRun& run, std::size_t part, std::size_t design);

// The part's cache key: its loaded geometry, its name (it keys Q_r) and every setting
// that affects a pose row (hex).
[[nodiscard]] std::string part_cache_key(const PreparedPart& part, const Job& job, grasp::LpBackend lp);


// Outputs (issue 4 item 7), written into out_dir. result.json's text (docs/result-json.md).
[[nodiscard]] nlohmann::json result_json(const DesignRun& run);
void write_tables(const DesignRun& run, const std::filesystem::path& out_dir);
// Every setting of the job as JSON (provenance).
[[nodiscard]] nlohmann::json job_settings_json(const Job& job);
// The closing summary: chosen d_f, FS, each part's grasp (or why none); the part names in a
// column as wide as the longest.
[[nodiscard]] std::string summary_text(const DesignRun& run);

// How result.json records its results store (provenance.db, provenance.db_absolute;
// docs/result-json.md): `db` relative to result.json's folder when the store is inside it
// (e.g. "fingerforge.db"), else absolute; `db_absolute` always absolute. `validate` resolves
// `db` against the result folder, so a run's store is found from any working folder.
struct StoreRecord {
  std::string db;
  std::string db_absolute;
};
[[nodiscard]] StoreRecord store_record(const std::filesystem::path& db, const std::filesystem::path& out_dir);

// What a command writes into a run's output folder besides result.json and the CSV tables
// (which every design run rewrites): the finger files (fingers/), the report (report.html
// and figures/), validation.json.
struct RunOutputs {
  bool fingers = false;
  bool robot = false;         // fingers/robot/: the hand as URDF and MJCF, grasps.json (docs/robot-export.md)
  bool report = false;
  bool validation = false;
  bool verification = false;  // verify.json (design --verify)
};
// Removes from out_dir the outputs of an earlier run that this one will not rewrite, so that
// every output there belongs to the run result.json describes. Only the names fingerforge
// writes are touched (finger1/2.step|stl|3mf, preview.png and fingers.json in fingers/; hand.urdf,
// hand.xml, grasps.json and meshes/finger1/2.stl in fingers/robot/;
// report.html; the report's figure files in figures/; validation.json; verify.json); a folder is removed
// only when that leaves it empty, so a user's files and the results store (which keeps
// earlier runs on purpose) stay. Returns what was removed ("fingers/robot/", "fingers/", "report.html",
// "figures/", "validation.json", "verify.json"), in that order.
[[nodiscard]] std::vector<std::string> remove_previous_outputs(const std::filesystem::path& out_dir,
                                                               const RunOutputs& this_run_writes);
// Removes the robot files (hand.urdf, hand.xml, grasps.json, meshes/finger1/2.stl) from a
// fingers/robot/ folder, and the folder when that leaves it empty; true when anything went.
bool remove_robot_files(const std::filesystem::path& robot_dir);
// One line for stderr: "removed the previous run's fingers/ and report.html (this run
// writes neither)"; "" for none.
[[nodiscard]] std::string removed_outputs_line(const std::vector<std::string>& removed);

// Creates out_dir (and parents); InputError naming the path when it cannot, e.g. when a
// parent is a regular file.
void ensure_output_dir(const std::filesystem::path& out_dir);

}  // namespace fingerforge
