#pragma once
// Gauss–Markov components that degenerated during a fit (internal): a GM at the edge of its
// domain is indistinguishable from another process over the record and is reported at a bound.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"
#include "latent/process/process.hpp"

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

// A degenerate GM whose WV equals another component's exactly, so that only the sum of their
// variances is identified: a GM with βΔt > 50 (white noise) when the model has a WN, or a GM with
// the same β (relative 1e-6) as an earlier one. absorb_degenerate_gms() moves its σ²_gm into that
// component and leaves it a negligible σ²_gm (kAbsorbedVariance): ν(θ) and the objective are
// unchanged, the GM is then reported at a bound and held, and the receiving component's interval
// is that of the sum (a usable noise density) instead of one arbitrary split of it.
struct Absorbed {
  std::size_t gm = 0;    // component index (in the model passed) of the degenerate GM
  std::size_t into = 0;  // component that received its variance
  double variance = 0;   // σ²_gm moved
};
constexpr double kAbsorbedVariance = 1e-300;
std::vector<Absorbed> absorb_degenerate_gms(process::Model& m);

}  // namespace latent::gmwm::detail
