#pragma once
// A progress bar with an estimate of the time left, on stderr when it is a terminal;
// silent otherwise, and when the command is --quiet.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>

namespace fingerforge::cli {

// "eta 1m23s" for the time left when `done` of `total` steps took `elapsed_s` seconds at an
// even pace: "eta 7s", "eta 1m05s", "eta 2h03m"; "eta --" while nothing is done yet (no pace
// to go by), "" when all is done. Rounded up to the whole second, so it reaches 0 s only
// at the end.
inline std::string format_eta(double elapsed_s, std::size_t done, std::size_t total) {
  if (done >= total) return "";
  if (done == 0 || !(elapsed_s >= 0) || !std::isfinite(elapsed_s)) return "eta --";
  const double left = elapsed_s * static_cast<double>(total - done) / static_cast<double>(done);
  const double capped = std::min(left, 99.0 * 3600.0 + 59 * 60.0);  // past 99 h it says 99h59m
  const long s = static_cast<long>(std::ceil(capped));
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "eta %lds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "eta %ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "eta %ldh%02ldm", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

class ProgressBar {
 public:
  // Draws only when stderr is a terminal and `quiet` is false.
  explicit ProgressBar(bool quiet = false) : enabled_(!quiet && isatty(STDERR_FILENO) != 0) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Thread-safe; redraws at most every 50 ms and at the end of a stage. The estimate goes by
  // the pace since the stage's first update (the steps done before it took unknown time).
  void update(const char* stage, std::size_t done, std::size_t total) {
    if (!enabled_ || total == 0) return;
    std::lock_guard<std::mutex> lock(mu_);
    const auto now = std::chrono::steady_clock::now();
    if (stage_ != stage) {
      stage_ = stage;
      stage_start_ = now;
      stage_done0_ = done;
    } else if (done < total && now - last_ < std::chrono::milliseconds(50)) {
      return;
    }
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    const std::string eta = done >= total ? std::string("done")
                                          : format_eta(elapsed, done - stage_done0_, total - stage_done0_);
    const int width = 40;
    const int filled = static_cast<int>(width * done / total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    char line[160];
    const int n = std::snprintf(line, sizeof line, "\r%-7s [%s] %3zu%% (%zu/%zu) %s", stage, bar.c_str(),
                                100 * done / total, done, total, eta.c_str());
    // Blank what a longer line drawn before left behind.
    const int len = n > 0 ? n - 1 : 0;
    std::fprintf(stderr, "%s%*s", line, len < drawn_len_ ? drawn_len_ - len : 0, "");
    std::fflush(stderr);
    drawn_len_ = std::max(drawn_len_, len);
  }

  void finish() {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mu_);
    if (drawn_len_ > 0) std::fprintf(stderr, "\r%*s\r", drawn_len_, "");
    std::fflush(stderr);
    drawn_len_ = 0;
    stage_.clear();
  }

 private:
  bool enabled_;
  std::mutex mu_;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{}, stage_start_{};
  std::size_t stage_done0_ = 0;
  int drawn_len_ = 0;
};

}  // namespace fingerforge::cli
