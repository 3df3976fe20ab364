#pragma once
// The Allan-slope method (MATHS §3.4; IEEE Std 952 Annex C): on scale ranges where one term
// dominates the Allan deviation σ(τ), a fixed-slope fit in log–log,
//   QN  σ = √3 Q/τ        Q = exp(mean(ln σ + ln τ))/√3        [unit·s]
//   WN  σ = N/√τ          N = exp(mean(ln σ + ½ ln τ))         [unit/√Hz]
//   RW  σ = K √(τ/3)      K = √3 exp(mean(ln σ − ½ ln τ))      [unit·√Hz]
//   DR  σ = R τ/√2        R = √2 exp(mean(ln σ − ln τ))        [unit/s]
//   BI  B = min σ / 0.664 over the range                       [unit]
// per axis or pooled over axes (the geometric mean over axes and scales, as the course pools);
// the IEEE 952 read-offs (the −½ and +½ lines touching the curve from below, the flat minimum);
// and the weighted least-squares fit of the AV by its linear terms
//   AV(τ) = 3Q²/τ² + N²/τ + (2 ln 2/π) B² + K² τ/3 + R² τ²/2   (coefficients ≥ 0).
// The method is inconsistent when several processes overlap on a range (Guerrier, Molinari &
// Stebler 2016; measured in docs/validation.md): it is the engineering comparison, the GMWM the
// estimator.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace latent::calibrate {

enum class SlopeTerm { QN, WN, BI, RW, DR };  // in this order (a table index)
std::string_view to_string(SlopeTerm t);      // "QN", "WN", "BI", "RW", "DR"
double log_slope(SlopeTerm t);                // −1, −½, 0, ½, 1: d ln σ / d ln τ

// Scale indices first..last (1-based, inclusive) into an Allan deviation's τ grid.
struct SlopeRange {
  SlopeTerm term = SlopeTerm::WN;
  int first = 1;
  int last = 1;
};

// "WN:1-14,RW:18-22" (terms QN, WN, BI, RW, DR; a single index "BI:9" is allowed). Throws
// InvalidArgument naming the offending item and what was expected (a term twice, first > last,
// an index < 1).
std::vector<SlopeRange> parse_slope_ranges(std::string_view text);

// One axis: σ(τ) on an increasing τ grid, with the equivalent degrees of freedom of each σ²
// estimate (empty: no intervals).
struct AllanCurve {
  std::vector<double> tau_s;
  std::vector<double> adev;
  std::vector<double> edf;
};

struct SlopeEstimate {
  SlopeRange range;
  std::string name;    // "quantisation", "noise_density", "bias_instability", ...
  std::string symbol;  // "Q", "N", "B", "K", "R" (the GMWM's engineering symbols)
  std::string unit;    // with the signal unit substituted
  double value = 0.0;
  // Interval at `confidence` from the EDF of each scale (χ² on σ², ½√ψ₁(edf/2) the SD of ln σ̂),
  // scales of one axis taken as fully correlated (the SD of their mean is at most the mean SD:
  // conservative) and axes as independent. NaN without EDF.
  double ci_low = 0.0;
  double ci_high = 0.0;
  int axes = 1;    // curves pooled
  int points = 0;  // scales per axis
};

// The estimate of `range.term` from the curves (one per axis, same τ grid). Throws
// InvalidArgument when the range is outside a curve, the curves have different grids, or a σ in
// the range is not finite and > 0.
SlopeEstimate slope_estimate(std::span<const AllanCurve> curves, const SlopeRange& range,
                             std::string_view unit, double confidence = 0.95);

// Ranges where one slope dominates: the local log–log slope between neighbouring scales within
// `tolerance` of a term's slope on at least `min_segments` consecutive segments (the longest such
// run per term; BI is left to the read-off).
std::vector<SlopeRange> auto_slope_ranges(const AllanCurve& curve, double tolerance = 0.15,
                                          int min_segments = 2);

// IEEE 952 read-off: the line of slope `slope` touching the curve from below at τ* (every other
// term only adds to the AV, so on the theoretical curve the touching line bounds the term from
// above, tightly where it dominates; on an estimated curve the minimum over noisy scales is also
// pulled down by their scatter), read at the standard τ: N at τ = 1 s on the −½ line, K at
// τ = 3 s on the +½ line; B = σ_min/0.664 on the flat line (slope 0) at the minimum.
struct Readoff {
  std::string symbol;  // "N", "B", "K"
  std::string name;    // "noise_density", "bias_instability", "rate_random_walk"
  std::string unit;
  double tau_s = 0.0;  // τ* where the line touches the curve
  double adev = 0.0;   // σ(τ*)
  double slope = 0.0;  // of the line in log–log
  double value = 0.0;
};
std::vector<Readoff> ieee952_readoffs(const AllanCurve& curve, std::string_view unit);

// Weighted least squares of the AV by its linear terms (weights edf/(2 AV̂²), or 1/AV̂² without
// EDF), non-negative coefficients (the best feasible subset of terms). Terms with a zero
// coefficient are absent.
struct AvTerm {
  std::string symbol;  // "Q", "N", "B", "K", "R"
  std::string unit;
  double value = 0.0;  // in the slope method's parametrisation
};
struct AvLinearFit {
  std::vector<AvTerm> terms;
  double weighted_sse = 0.0;
};
AvLinearFit av_linear_fit(const AllanCurve& curve, std::string_view unit);

}  // namespace latent::calibrate
