#pragma once
// Sampling-rate inference from a time column (docs/data.md "Rate inference").
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace latent::io {

struct RateOptions {
  double jitter_warn = 0.01;  // warn when max |Δt_i − median Δt| / median Δt exceeds this (1 %)
  // An interval is a gap (missing samples) when Δt > max(gap_factor · median Δt, median Δt +
  // gap_jitter_sigmas · σ̂_Δt), σ̂_Δt = 1.4826 · MAD(Δt): jittered stamps (Δt spread around the
  // median) are not gaps however large the jitter, a whole missing period is.
  double gap_factor = 1.5;
  double gap_jitter_sigmas = 6.0;    // P(Δt > median + 6σ) ≈ 1e-9 for Gaussian jitter
  double rate_mismatch_warn = 0.02;  // warn when 1/median Δt and the span rate differ by > 2 %
};

struct RateInfo {
  // (N − 1 + missing samples) / (t_{N−1} − t_0): the span rate, exact in the mean for jittered or
  // quantised stamps and unaffected by gaps (their missing samples are counted back in).
  double rate_hz = 0.0;
  double median_dt_s = 0.0;     // median Δt [time unit of the input, normally s]
  double span_s = 0.0;          // t_{N−1} − t_0
  double median_rate_hz = 0.0;  // 1 / median Δt: the check on rate_hz
  // Jitter: the spread of the non-gap intervals around the median.
  double max_rel_jitter = 0.0;   // max |Δt_i − median| / median over the non-gap intervals
  double jitter_rms_s = 0.0;     // RMS of (Δt_i − 1/rate_hz) over the non-gap intervals
  double gap_threshold_s = 0.0;  // Δt above which an interval is a gap (RateOptions)
  // Real gaps: intervals that span missing samples.
  std::size_t gap_count = 0;        // number of gap intervals
  std::size_t missing_samples = 0;  // Σ over gaps of round(Δt / median Δt) − 1
  double largest_gap_s = 0.0;       // largest gap Δt (0 when no gap)
  std::size_t first_gap_index = 0;  // index i of the first gap (between samples i−1 and i)
  // Time stamps that do not increase: an error (see docs/data.md: a repeated stamp is a repeated
  // or mis-stamped sample, and the series cannot be put on a time grid without guessing).
  bool monotonic = true;                      // every Δt > 0
  std::size_t first_non_monotonic_index = 0;  // first i with t[i] ≤ t[i−1] (when !monotonic)
  std::size_t duplicate_count = 0;            // intervals with Δt == 0 (duplicated stamps)
  std::size_t backward_count = 0;             // intervals with Δt < 0
  std::vector<std::string> warnings;          // jitter, gaps and rate mismatch, in words
  std::string error;  // non-empty when !monotonic: the rate cannot be trusted
};

// Needs at least 2 finite times; throws InvalidArgument otherwise (naming the first bad index).
// Non-monotonic times are not thrown: they are reported in `monotonic`/`error` (read_series turns
// them into an IoError).
RateInfo infer_rate(std::span<const double> times, const RateOptions& options = {});

}  // namespace latent::io
