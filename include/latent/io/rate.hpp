#pragma once
// Sampling-rate inference from a time column (docs/data.md "Rate inference").
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace latent::io {

struct RateOptions {
  double jitter_warn = 0.01;  // warn when max |Δt_i − median Δt| / median Δt exceeds this (1 %)
  double gap_factor = 1.5;    // Δt_i > gap_factor · median Δt is a gap (missing samples)
};

struct RateInfo {
  double rate_hz = 0.0;             // 1 / mean Δt over the non-gap intervals [Hz]
  double median_dt_s = 0.0;         // median Δt [time unit of the input, normally s]
  double max_rel_jitter = 0.0;      // max |Δt_i − median| / median over the non-gap intervals
  std::size_t gap_count = 0;        // number of intervals with Δt > gap_factor · median
  double largest_gap_s = 0.0;       // largest such Δt (0 when no gap)
  std::size_t first_gap_index = 0;  // index i of the first gap (between samples i−1 and i)
  bool monotonic = true;            // every Δt > 0
  std::size_t first_non_monotonic_index = 0;  // first i with t[i] ≤ t[i−1] (when !monotonic)
  std::vector<std::string> warnings;          // jitter and gaps, in words
  std::string error;  // non-empty when !monotonic: the rate cannot be trusted
};

// Needs at least 2 finite times; throws InvalidArgument otherwise (naming the first bad index).
// Non-monotonic times are not thrown: they are reported in `monotonic`/`error` (read_series turns
// them into an IoError).
RateInfo infer_rate(std::span<const double> times, const RateOptions& options = {});

}  // namespace latent::io
