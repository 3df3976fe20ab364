#pragma once
// Gauss–Markov components that degenerated during a fit (internal): a GM at the edge of its
// domain is indistinguishable from another process over the record and is reported at a bound.
#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"
#include "latent/process/process.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace latent::gmwm::detail {

enum class GmDegeneracy {
  none,
  random_constant,  // β → 0: correlation time ≫ record length
  white_noise,      // β → ∞: correlation time ≪ sampling interval
  negligible,       // σ²_gm → 0: WV contribution negligible at every fitted level
};

// Thresholds, relative to the data (βΔt = β / rate):
//  * βΔt < 1e-3 / N (T_c > 1e3 × record length): over the record φ^N > e^{−1e-3}, so the GM
//    decorrelates by < 0.1 %: a random constant plus a random walk of γ² ≈ 2σ²βΔt, with σ² and β
//    not separately identifiable from ν̂ (MATHS 1, the GM WV at τ ≪ T_c is linear in σ²β).
//  * βΔt > 50: φ = e^{−βΔt} < e^{−50} ≈ 2e-22 is below double precision relative to 1, so at
//    every scale the GM's WV equals that of WN of variance σ²_gm to machine precision.
//  * `negligible` (computed by the caller from the component WVs).
// Returns none for other processes. `values` are the component's parameters (β, σ²_gm).
GmDegeneracy gm_degeneracy(const process::Process& c, const Eigen::VectorXd& values,
                           double n_samples, bool negligible);

// "GM[2]: correlation time 1.7e+57 s ≫ record length 1.2e+04 s: behaves as a random constant;
// drop it or use RW/RC".
std::string describe_degeneracy(const std::string& component_name, GmDegeneracy kind, double beta,
                                double rate_hz, double n_samples);

// Two GMs with the same β (relative 1e-6, far below any β's standard error) have proportional WV
// columns in σ²: only the sum of their variances is identified.
inline bool same_beta(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(a, b); }

// "%.2g" of v, for messages.
std::string sci(double v);

// White-noise equivalent of a GM or AR1 component over the fitted levels: the WN variance s² whose
// WV s²/τ_j best matches the component's WV ν_c(τ_j) (least squares weighted by 1/se_j², se_j the
// standard error of the empirical ν̂_j), and the largest deviation max_j |ν_c(τ_j) − s²/τ_j| / se_j.
// A deviation below kWhiteNoiseDeviation means the component cannot be told from a white noise at
// any fitted level (the first level, where a short correlation shows, decides in practice): its
// (β, σ²) are then not identified, only s² is. This replaces a fixed βΔt rule, which let a GM at
// βΔt = 4.5–49 take up to 28 % of the white noise with status ok.
struct WhiteNoiseEquivalent {
  double variance = 0.0;       // s² (per sample)
  double max_deviation = 0.0;  // in standard errors of ν̂
};
constexpr double kWhiteNoiseDeviation = 1.0;
WhiteNoiseEquivalent white_noise_equivalent(const process::Process& c, std::span<const double> taus,
                                            const Eigen::VectorXd& se);

// Random-walk equivalent of a GM or AR1 over the fitted levels, as white_noise_equivalent() for a
// white noise: the RW γ² whose WV best matches the component's (weighted by 1/se_j²) and the
// largest deviation in standard errors. A slow GM (correlation time beyond the longest fitted
// scale) is a RW there: with a deviation ≤ kWhiteNoiseDeviation at every level and a WV above one
// standard error at the last level, model selection treats a candidate holding it as degenerate
// (the candidate with a RW in its place says the same with fewer parameters).
struct RandomWalkEquivalent {
  double gamma2 = 0.0;
  double max_deviation = 0.0;
  bool visible = false;  // γ²·ν_RW(τ_L; 1) > se_L
};
RandomWalkEquivalent random_walk_equivalent(const process::Process& c, std::span<const double> taus,
                                            const Eigen::VectorXd& se);

// Standard errors of ν̂ at the fitted levels first..last (χ² approximation, MATHS 2.3).
Eigen::VectorXd wv_standard_errors(const variance::WaveletVariance& wv, int first, int last);

// A GM or AR1 that is white noise over the fitted levels (white_noise_equivalent, and its
// white-noise equivalent's WV above one standard error at the first level: else it is negligible,
// not white noise), or a second GM with the same β (relative 1e-6) as an earlier one: only the sum
// of the variances is identified. absorb_degenerate_gms() moves its variance into the receiving
// component:
//  * into the model's WN (the white-noise equivalent s²); the GM keeps its β and a negligible
//    variance kAbsorbedVariance, and both of its parameters are held;
//  * without a WN, the GM/AR1 itself becomes the white noise: GM β = kWhiteNoiseBetaDelta × rate
//    (φ = e^{−60}, its WV is s²/τ to double precision), AR1 φ = 0, with variance s²; only β (φ) is
//    held, so the variance keeps an interval (that of the white noise);
//  * into the earlier GM of the same β.
// ν(θ) changes by less than kWhiteNoiseDeviation standard errors at every fitted level (exactly 0
// for the same-β case); the caller re-optimises with held_parameters() fixed, so that the optimiser
// never walks the flat direction, and reports the component at a bound.
struct Absorbed {
  std::size_t gm = 0;    // component index (in the model passed) of the degenerate GM/AR1
  std::size_t into = 0;  // component that received its variance (== gm: it became the WN)
  double variance = 0;   // variance moved (s² for a white-noise GM)
  double deviation = 0;  // max_deviation of its white-noise equivalent (0 for the same-β case)
};
constexpr double kAbsorbedVariance = 1e-300;
constexpr double kWhiteNoiseBetaDelta = 60.0;
std::vector<Absorbed> absorb_degenerate_gms(process::Model& m, std::span<const double> taus,
                                            const Eigen::VectorXd& se);
// Parameter indices that absorb_degenerate_gms() left to be held: both parameters of a GM/AR1 with
// a negligible variance (≤ 1e3 × kAbsorbedVariance), β of a GM with βΔt ≥ kWhiteNoiseBetaDelta, φ
// of an AR1 at exactly 0 that became the white noise. Derived from the values, so it survives the
// canonical reordering.
std::vector<Eigen::Index> held_parameters(const process::Model& m);

}  // namespace latent::gmwm::detail
