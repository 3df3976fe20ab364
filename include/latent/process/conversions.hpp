#pragma once
// GM ↔ AR1 at a sampling rate (MATHS §1): φ = e^{−β/f}, σ² = σ²_gm (1 − φ²).
#include <optional>

#include <Eigen/Core>

namespace latent::process {

class Process;

struct Ar1Parameters {
  double phi = 0.0;     // per-sample autoregressive coefficient, (0, 1) for a GM
  double sigma2 = 0.0;  // innovation variance per sample [◇²]
};

struct GaussMarkovParameters {
  double beta = 0.0;       // inverse correlation time [1/s]
  double sigma2_gm = 0.0;  // stationary variance [◇²]
};

// Throws InvalidArgument unless beta > 0, sigma2_gm > 0 and rate_hz > 0 (all finite).
Ar1Parameters ar1_from_gauss_markov(const GaussMarkovParameters& gm, double rate_hz);
// Throws InvalidArgument unless 0 < phi < 1 (a GM has positive correlation), sigma2 > 0, rate > 0.
GaussMarkovParameters gauss_markov_from_ar1(const Ar1Parameters& ar1, double rate_hz);

// A GM or AR1 component (with values) whose correlation time is below one sample at its rate
// (φ < e⁻¹; GM: φ = e^{−β/f}) is white noise on every scale of one sample or more: its long-run
// variance per sample — GM σ²_gm(1+φ)/(1−φ), AR1 σ²/(1−φ)² — and its gradient with respect to the
// component's two parameters (β, σ²_gm or φ, σ²). nullopt for any other component. Shared by the
// white-noise density of `latent imu` and the navigation filter's channel model.
struct WhiteEquivalent {
  double variance = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
};
std::optional<WhiteEquivalent> white_equivalent(const Process& component);

}  // namespace latent::process
