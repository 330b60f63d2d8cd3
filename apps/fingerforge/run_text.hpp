#pragma once
// What `design` and `demo` print around a run: the parts' load warnings, the note about an
// earlier run's outputs removed, and the closing line's times.
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/design/run.hpp"
#include "fingerforge/pipeline/pipeline.hpp"

namespace fingerforge::cli {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// "1 row", "2 rows".
inline std::string plural(unsigned long long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The stages the command ran after run_design, in seconds (unset: not run).
struct StageSeconds {
  std::optional<double> fingers, validation, report, verify;
};

// "2.31 s (load 0.10 s, search 0.09 s, store 0.20 s, outputs 0.05 s, fingers 1.20 s, report
// 0.70 s)": the command's wall time, then each stage's.
inline std::string stage_times_text(double wall_s, const StageTimes& t, const StageSeconds& extra) {
  std::string s;
  char buf[64];
  const auto add = [&](const char* name, double v) {
    std::snprintf(buf, sizeof buf, "%s%s %.2f s", s.empty() ? "" : ", ", name, v);
    s += buf;
  };
  add("load", t.load_s);
  add("search", t.search_s);
  add("store", t.store_s);
  add("outputs", t.output_s);
  if (extra.verify) add("verify", *extra.verify);
  if (extra.fingers) add("fingers", *extra.fingers);
  if (extra.validation) add("validation", *extra.validation);
  if (extra.report) add("report", *extra.report);
  std::snprintf(buf, sizeof buf, "%.2f s (", wall_s);
  return buf + s + ")";
}

// Each part's load warnings, named by the part's name in the job.
inline void print_part_warnings(const DesignRun& run) {
  for (const PreparedPart& p : run.parts) {
    for (const Warning& w : p.part.warnings) {
      std::fprintf(stderr, "warning: %s: %s\n", p.spec.name.c_str(), w.message.c_str());
    }
  }
}

inline void note_removed(const std::vector<std::string>& removed, bool quiet) {
  if (!quiet && !removed.empty()) std::fprintf(stderr, "%s\n", removed_outputs_line(removed).c_str());
}

// A fingers or report stage's line: on stdout when written (unless quiet), else a warning.
inline void print_stage_line(const PipelineEvent& e, bool quiet) {
  if (e.ok && !quiet) std::printf("%s\n", e.line.c_str());
  if (!e.ok) std::fprintf(stderr, "warning: %s\n", e.line.c_str());
}

}  // namespace fingerforge::cli
