#include "latent/io/rate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "latent/core/error.hpp"

namespace latent::io {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Median of v (reorders v).
double median_of(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

void check_options(const RateOptions& o) {
  if (!(o.gap_factor > 1.0) || !std::isfinite(o.gap_factor))
    throw InvalidArgument("gap_factor: " + num(o.gap_factor) + "; expected a number > 1");
  if (!(o.gap_jitter_sigmas >= 0.0) || !std::isfinite(o.gap_jitter_sigmas))
    throw InvalidArgument("gap_jitter_sigmas: " + num(o.gap_jitter_sigmas) +
                          "; expected a finite number ≥ 0");
  if (!(o.jitter_warn >= 0.0))
    throw InvalidArgument("jitter_warn: " + num(o.jitter_warn) + "; expected ≥ 0");
  if (!(o.rate_mismatch_warn >= 0.0))
    throw InvalidArgument("rate_mismatch_warn: " + num(o.rate_mismatch_warn) + "; expected ≥ 0");
}

// Fills the monotonicity fields; true when every Δt > 0.
bool check_monotonic(std::span<const double> times, const std::vector<double>& dt, RateInfo& info) {
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (dt[i] > 0.0) continue;
    (dt[i] == 0.0 ? info.duplicate_count : info.backward_count) += 1;
    if (info.monotonic) {
      info.monotonic = false;
      info.first_non_monotonic_index = i + 1;
    }
  }
  if (info.monotonic) return true;
  const std::size_t i = info.first_non_monotonic_index;
  const std::string where = "t[" + std::to_string(i) + "] = " + num(times[i]);
  info.error = "time is not strictly increasing: " + where +
               (times[i] == times[i - 1]
                    ? " repeats t[" + std::to_string(i - 1) + "] (a duplicated time stamp)"
                    : " after t[" + std::to_string(i - 1) + "] = " + num(times[i - 1]));
  info.error += "; " + std::to_string(info.duplicate_count) + " duplicated, " +
                std::to_string(info.backward_count) + " backward step(s) in all";
  return false;
}

}  // namespace

RateInfo infer_rate(std::span<const double> times, const RateOptions& options) {
  check_options(options);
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
  for (std::size_t i = 1; i < times.size(); ++i) dt[i - 1] = times[i] - times[i - 1];
  if (!check_monotonic(times, dt, info)) return info;

  // Robust centre and spread of Δt: neither jitter nor a minority of gaps moves them much.
  std::vector<double> work = dt;
  const double median = median_of(work);
  for (std::size_t i = 0; i < dt.size(); ++i) work[i] = std::abs(dt[i] - median);
  const double sigma = 1.4826 * median_of(work);
  info.median_dt_s = median;
  info.median_rate_hz = 1.0 / median;
  info.gap_threshold_s =
      std::max(options.gap_factor * median, median + options.gap_jitter_sigmas * sigma);

  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (dt[i] > info.gap_threshold_s) {
      if (info.gap_count == 0) info.first_gap_index = i + 1;
      ++info.gap_count;
      // At least one sample is missing in an interval above the threshold (threshold ≥ 1.5 Δt).
      info.missing_samples +=
          static_cast<std::size_t>(std::max(1.0, std::round(dt[i] / median) - 1.0));
      info.largest_gap_s = std::max(info.largest_gap_s, dt[i]);
      continue;
    }
    info.max_rel_jitter = std::max(info.max_rel_jitter, std::abs(dt[i] - median) / median);
  }
  // The span rate: the stamps' own errors enter only through the two end stamps (error ≈ jitter /
  // span), where a mean over censored intervals is biased (jittered Δt above a fixed threshold
  // were dropped as "gaps": 105 Hz instead of 100 for ±4 ms jitter on 10 ms).
  info.span_s = times.back() - times.front();
  const double periods = static_cast<double>(dt.size() + info.missing_samples);
  info.rate_hz = periods / info.span_s;
  const double period = 1.0 / info.rate_hz;
  double ss = 0.0;
  std::size_t n_ok = 0;
  for (double d : dt) {
    if (d > info.gap_threshold_s) continue;
    ss += (d - period) * (d - period);
    ++n_ok;
  }
  info.jitter_rms_s = n_ok > 0 ? std::sqrt(ss / static_cast<double>(n_ok)) : 0.0;

  if (info.max_rel_jitter > options.jitter_warn) {
    info.warnings.push_back("time stamps jitter: RMS " + num(info.jitter_rms_s) +
                            ", max |dt - median dt| = " + num(100.0 * info.max_rel_jitter) +
                            " % of the median dt " + num(median) + " (threshold " +
                            num(100.0 * options.jitter_warn) + " %); not counted as gaps");
  }
  if (info.gap_count > 0) {
    info.warnings.push_back(
        std::to_string(info.gap_count) + " gap(s) in time (dt > " + num(info.gap_threshold_s) +
        "), " + std::to_string(info.missing_samples) + " missing sample(s) in all: first before " +
        "sample " + std::to_string(info.first_gap_index) + ", largest " + num(info.largest_gap_s) +
        " (about " + std::to_string(std::max(1LL, std::llround(info.largest_gap_s / median) - 1)) +
        " missing samples); the samples are treated as contiguous");
  }
  if (std::abs(info.rate_hz / info.median_rate_hz - 1.0) > options.rate_mismatch_warn) {
    info.warnings.push_back("rate from the span " + num(info.rate_hz) +
                            " Hz and from the median dt " + num(info.median_rate_hz) +
                            " Hz differ by more than " + num(100.0 * options.rate_mismatch_warn) +
                            " %: irregular stamps or undetected missing samples; using the span "
                            "rate");
  }
  return info;
}

}  // namespace latent::io
