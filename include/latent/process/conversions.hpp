#pragma once
// GM ↔ AR1 at a sampling rate (MATHS §1): φ = e^{−β/f}, σ² = σ²_gm (1 − φ²).
namespace latent::process {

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

}  // namespace latent::process
