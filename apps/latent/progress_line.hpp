#pragma once
// A progress line on stderr for work that can take more than a second (README "Progress"):
//   latent: select gyro_x: candidates 31/63 · elapsed 2.1 s · ETA 2.3 s
// redrawn in place ('\r', erase line) at most ten times a second, and erased when done. It prints
// only when stderr is a terminal and the verb is not quiet (-q); piped or redirected stderr gets
// nothing, so logs and scripts see only the one-line summaries.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace latent::cli {

class ProgressLine {
 public:
  explicit ProgressLine(bool quiet);
  ~ProgressLine();  // erases the line if one is shown
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool active() const { return active_; }
  // `stage` done of total; `overall` in [0, 1] is the fraction of the whole run for the ETA
  // (negative: the stage's own fraction). Thread-safe.
  void update(const std::string& stage, std::size_t done, std::size_t total, double overall = -1.0);
  // Erases the line (before the verb prints its own lines).
  void clear();

 private:
  bool active_ = false;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace latent::cli
