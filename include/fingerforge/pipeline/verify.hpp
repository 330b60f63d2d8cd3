#pragma once
// `design JOB --verify [K]` (issue 15 §6, docs/validation.md "design --verify"): after the
// analytic search, one nominal trial in MuJoCo for each of the top K grasps of every part on
// the best few designs (design/verify.hpp says which), at the run's gripper.force and
// hold.load, with validate's trial protocol and load point; then the design is chosen by the
// result (most parts with a grasp that held, then FS). The run's result.chosen, result.json,
// the CSV tables and the summary then follow the verified choice.
//
// The trials' outcomes are stored with the run: OUT/verify.json and the run's attachment
// "verify.json". Each trial is keyed by what determines it (the part's mesh, mass, µ and
// contact plane, the finger's geometry, the pose, every physics, trial and collision
// setting), and a trial whose key an earlier run of the store has is taken from there, not
// simulated again.
#include <cstddef>
#include <functional>
#include <optional>

#include "fingerforge/design/run.hpp"
#include "fingerforge/design/verify.hpp"

namespace fingerforge {

namespace sim {
class TrialExecutor;
}

inline constexpr const char* kVerifyFile = "verify.json";
// The trials simulated so far, in the store while --verify runs (written as they come in: after
// the first 8, then each time their number has grown by a quarter, or 30 s after the last
// write, and when the verification fails), and removed once verify.json is stored: a run that
// is killed or fails keeps what it simulated, and the next run of the store reuses it.
inline constexpr const char* kVerifyPartialFile = "verify-partial.json";
inline constexpr int kVerifySchema = 1;

struct VerifyOptions {
  VerifySettings settings;
  // Pick-and-place cycles of each trial (validate's 5 unless set; ≥ 0), then the load.
  std::optional<int> cycles;
  int threads = 0;                   // 0: all cores
  grasp::LpBackend lp = grasp::LpBackend::in_house;  // for Table 13's comparison on the verified design
  bool write_file = true;            // OUT/verify.json (and rewrite result.json and the tables)
  // (done, total) trials simulated; called from worker threads; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  // Where the trials run (sim/executor.hpp; e.g. other MPI ranks). Null: on `threads` here.
  sim::TrialExecutor* executor = nullptr;
};

// Verifies a finished design run in place (run.verification, run.result.chosen) and stores
// the result; nothing when the run chose no design. InputError for bad settings, or when this
// fingerforge was built without the sim module.
const Verification* verify_run(DesignRun& run, const VerifyOptions& options);

}  // namespace fingerforge
