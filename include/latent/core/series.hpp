#pragma once
// A sampled signal: values, sampling rate and unit. Series owns its samples; SeriesView borrows
// them.
#include <span>
#include <string>
#include <vector>

namespace latent {

struct SeriesView {
  std::span<const double> samples;
  double rate_hz = 1.0;   // sampling rate f [Hz]; Δt = 1/f
  std::string_view unit;  // unit of one sample, e.g. "rad/s", "deg/s", "m/s^2"; empty = unknown
  std::string_view name;  // column or channel name
  double dt_s() const { return 1.0 / rate_hz; }
  std::size_t size() const { return samples.size(); }
};

struct Series {
  std::vector<double> samples;
  double rate_hz = 1.0;  // sampling rate f [Hz]
  std::string unit;      // unit of one sample; empty = unknown
  std::string name;      // column or channel name

  SeriesView view() const { return {samples, rate_hz, unit, name}; }
  std::size_t size() const { return samples.size(); }
};

// Throws InvalidArgument unless rate_hz is finite and > 0 (names `what` in the message).
void require_valid_rate(double rate_hz, std::string_view what = "rate");

// Throws InvalidArgument naming the first non-finite sample (index and value) of `s`, if any.
// Policy (docs/data.md): estimators never skip or interpolate NaN/Inf silently.
void require_finite(std::span<const double> s, std::string_view what = "series");

}  // namespace latent
