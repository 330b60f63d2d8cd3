#pragma once
// A progress bar on stderr when it is a terminal; silent otherwise.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace fingerforge::cli {

class ProgressBar {
 public:
  ProgressBar() : enabled_(isatty(STDERR_FILENO) != 0) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Thread-safe; redraws at most every 50 ms and at the end of a stage.
  void update(const char* stage, std::size_t done, std::size_t total) {
    if (!enabled_ || total == 0) return;
    std::lock_guard<std::mutex> lock(mu_);
    const auto now = std::chrono::steady_clock::now();
    if (done < total && stage_ == stage && now - last_ < std::chrono::milliseconds(50)) return;
    last_ = now;
    stage_ = stage;
    const int width = 40;
    const int filled = static_cast<int>(width * done / total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%-7s [%s] %3zu%% (%zu/%zu)", stage, bar.c_str(), 100 * done / total, done, total);
    std::fflush(stderr);
    drawn_ = true;
  }

  void finish() {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mu_);
    if (drawn_) std::fprintf(stderr, "\r%*s\r", 80, "");
    drawn_ = false;
  }

 private:
  bool enabled_;
  std::mutex mu_;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{};
  bool drawn_ = false;
};

}  // namespace fingerforge::cli
