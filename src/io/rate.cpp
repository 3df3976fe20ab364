#include "latent/io/rate.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "latent/core/error.hpp"

namespace latent::io {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

RateInfo infer_rate(std::span<const double> times, const RateOptions& options) {
  if (!(options.gap_factor > 1.0) || !std::isfinite(options.gap_factor)) {
    throw InvalidArgument("gap_factor: " + num(options.gap_factor) + "; expected a number > 1");
  }
  if (!(options.jitter_warn >= 0.0)) {
    throw InvalidArgument("jitter_warn: " + num(options.jitter_warn) + "; expected ≥ 0");
  }
  if (times.size() < 2) {
    throw InvalidArgument("times: " + std::to_string(times.size()) +
                          " sample(s); at least 2 are needed to infer a sampling rate");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) {
      throw InvalidArgument("times: value " + num(times[i]) + " at index " + std::to_string(i) +
                            " is not finite; expected finite time stamps");
    }
  }
  RateInfo info;
  std::vector<double> dt(times.size() - 1);
  for (std::size_t i = 1; i < times.size(); ++i) {
    dt[i - 1] = times[i] - times[i - 1];
    if (info.monotonic && !(dt[i - 1] > 0.0)) {
      info.monotonic = false;
      info.first_non_monotonic_index = i;
    }
  }
  if (!info.monotonic) {
    const std::size_t i = info.first_non_monotonic_index;
    info.error = "time is not strictly increasing: t[" + std::to_string(i) +
                 "] = " + num(times[i]) + " after t[" + std::to_string(i - 1) +
                 "] = " + num(times[i - 1]);
    return info;
  }
  std::vector<double> sorted = dt;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  double median = *mid;
  if (sorted.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(sorted.begin(), mid));
  }
  info.median_dt_s = median;
  // The rate is 1 / mean Δt over the non-gap intervals: robust to gaps like the median, but exact
  // for a clock quantised coarser than Δt (10/11 ms steps of a 99.x Hz IMU give a median of 10 ms).
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (dt[i] > options.gap_factor * median) {
      if (info.gap_count == 0) info.first_gap_index = i + 1;
      ++info.gap_count;
      info.largest_gap_s = std::max(info.largest_gap_s, dt[i]);
      continue;
    }
    sum += dt[i];
    ++count;
    info.max_rel_jitter = std::max(info.max_rel_jitter, std::abs(dt[i] - median) / median);
  }
  info.rate_hz = static_cast<double>(count) / sum;
  if (info.max_rel_jitter > options.jitter_warn) {
    info.warnings.push_back(
        "time stamps jitter: max |dt - median dt| = " + num(100.0 * info.max_rel_jitter) +
        " % of the median dt " + num(median) + " (threshold " + num(100.0 * options.jitter_warn) +
        " %)");
  }
  if (info.gap_count > 0) {
    info.warnings.push_back(
        std::to_string(info.gap_count) + " gap(s) in time (dt > " + num(options.gap_factor) +
        " x median dt " + num(median) + "): first before sample " +
        std::to_string(info.first_gap_index) + ", largest " + num(info.largest_gap_s) + " (about " +
        std::to_string(static_cast<long long>(std::llround(info.largest_gap_s / median)) - 1) +
        " missing samples); the samples are treated as contiguous");
  }
  return info;
}

}  // namespace latent::io
