#include "progress_line.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/core.h>

#include "text_table.hpp"

namespace latent::cli {
namespace {

std::string seconds(double s) {
  if (s < 60.0) return num(s, 2) + " s";
  const int m = static_cast<int>(s / 60.0);
  return fmt::format("{} min {:02d} s", m, static_cast<int>(s - 60.0 * m));
}

}  // namespace

ProgressLine::ProgressLine(bool quiet)
    : active_(!quiet && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressLine::~ProgressLine() { clear(); }

void ProgressLine::update(const std::string& stage, std::size_t done, std::size_t total,
                          double overall) {
  if (!active_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  // The first update, then at most every 0.1 s: a terminal redraw per candidate would cost more
  // than the candidate.
  if (shown_ && now - last_ < std::chrono::milliseconds(100) && done < total) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction =
      overall >= 0.0 ? overall : (total > 0 ? static_cast<double>(done) / total : 0.0);
  std::string eta = "ETA -";
  if (fraction > 0.0 && fraction < 1.0)
    eta = "ETA " + seconds(elapsed * (1.0 - fraction) / fraction);
  if (fraction >= 1.0) eta = "ETA 0 s";
  fmt::print(stderr, "\r\x1b[2Klatent: {} {}/{} · elapsed {} · {}", stage, done, total,
             seconds(elapsed), eta);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::clear() {
  if (!active_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!shown_) return;
  fmt::print(stderr, "\r\x1b[2K");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace latent::cli
