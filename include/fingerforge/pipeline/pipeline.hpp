#pragma once
// A design job end to end (issue 14): design → the chosen design's fingers → the MuJoCo
// validation → the report. The library side of `fingerforge design` and `fingerforge demo`,
// and the one call a binding makes. Each stage is reported as it ends (`on_event`), so a
// caller can print or log in step; nothing here prints.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/design/run.hpp"
#include "fingerforge/pipeline/verify.hpp"

namespace fingerforge {

struct PipelineOptions {
  DesignRunOptions design;     // out_dir, store, LP, threads, limit, load/search progress
  bool fingers = true;         // the chosen design's finger files (needs OpenCASCADE)
  // With the fingers: the hand with them as URDF and MJCF and each part's chosen and next best
  // grasp for a motion planner, in OUT/fingers/robot/ (docs/robot-export.md).
  bool robot = true;
  bool report = true;          // report.html and figures/
  bool report_pdf = false;     // and figures/figures.pdf (design --pdf)
  // MuJoCo trials of the chosen, best-ε and worst grasps (docs/validation.md); InputError
  // after the fingers when this fingerforge was built without the sim module.
  bool validate = false;
  // design --verify (pipeline/verify.hpp): trials of the best designs' top grasps right after
  // the design, before the fingers, so that the fingers, result.json and the report follow the
  // verified choice. Its threads and LP are the design's.
  std::optional<VerifyOptions> verify;
  // (done, total) trials of the validation; called from worker threads; may be empty.
  std::function<void(std::size_t, std::size_t)> validation_progress;
  // Where the validation's trials run (sim/executor.hpp). Null: on the design's threads here.
  // (--verify's: VerifyOptions::executor.)
  sim::TrialExecutor* validation_executor = nullptr;
};

// One stage's end, in the order they run.
struct PipelineEvent {
  enum class Kind {
    designed,   // the design run is stored and result.json written (`run` is set)
    verified,   // design --verify ended: `line` is its summary; `ok` false: no design to verify
    removed,    // earlier runs' outputs removed from out_dir (`removed`, possibly empty); first
                // right after the design, again when fingers or the report fail
    fingers,    // the fingers: `ok` and `line` (written: the folder; else why not)
    validated,  // the validation ended: `line` is its summary; `ok` false: nothing to validate
    report,     // the report: `ok` and `line` (written: where; else why not)
  };
  Kind kind = Kind::designed;
  const DesignRun* run = nullptr;
  bool ok = true;
  bool first = false;                 // removed: the one right after the design
  std::vector<std::string> removed;
  std::string line;
};

struct PipelineResult {
  DesignRun run;
  RunOutputs written;                 // what the run's folder holds besides result.json and the tables
  // Each later stage's seconds (unset: not run).
  std::optional<double> fingers_s, validation_s, report_s, verify_s;
};

[[nodiscard]] PipelineResult run_job(const Job& job, const PipelineOptions& options,
                                     const std::function<void(const PipelineEvent&)>& on_event = {});

// The chosen design's fingers into out_dir, their preview and manifest stored with the run
// (the report shows them from the store): true with `line` naming the folder, or false with
// `line` saying why not ("" when no design was chosen). An unbuildable design is a note,
// not an error: the design results stand.
// With `robot`, also the hand with them (cad/robot.hpp) and grasps.json into out_dir/robot; a
// robot that cannot be written (a bad gripper.hand key) is a second note in `line`, and leaves no
// robot files behind.
bool write_chosen_fingers(const DesignRun& run, const std::filesystem::path& out_dir, std::string& line,
                          bool robot = true);
// grasps.json's text (docs/robot-export.md) for the run's chosen design: per part the chosen grasp and
// the next best by Q_net, each as the pose of the hand frame in the part's frame O and in its
// file's frame (m), with the jaw opening and the finger joints' value. InputError when no design
// was chosen, or when this fingerforge was built without OpenCASCADE (the hand needs the
// finger solids).
[[nodiscard]] std::string robot_grasps_text(const DesignRun& run);
// The run's report into out_dir (with figures/figures.pdf when `pdf`): true with `line`
// saying where, or false with why not. `before_page` (may be empty): report::ReportOptions.
bool write_run_report(const std::filesystem::path& db, std::int64_t run_id, const std::filesystem::path& out_dir,
                      std::string& line, bool pdf = false, const std::function<void()>& before_page = {});

}  // namespace fingerforge
