#pragma once
// BI (bias instability / flicker, MATHS §1 and §1.2) as `latent` constructs it: a sum of
// first-order Gauss-Markov processes whose spectrum follows the one-sided flicker PSD
// S(f) = B²/(π f) (i.e. h₋₁ = B²/π, MATHS §1.2) over four decades of frequency centred on f_c.
//
// Construction: K = 19 components, β_k = 2π f_c · 10^{(k − 9)/3} (three per decade, ±3 decades),
// equal variances σ²_k = B² Δ / π with Δ = ln(10)/3 the log-spacing; components whose corner
// β_k lies above the Nyquist angular frequency π f are dropped (sampled, they would act as white
// noise and lift the AV at the shortest τ). A log-uniform mixture of GM
// spectra 4σ²β/(β² + (2πf)²) integrates to σ²/(Δ f) (one-sided), hence the weights. Between the
// band edges the Allan variance is flat at the IEEE 952 plateau B²·2 ln 2/π (σ_min ≈ 0.664 B)
// within a few per cent (tested); outside it falls off like a GM's. Because the construction is
// an exact finite sum, its WV, AV, autocovariance, simulation and state-space blocks are exact.
#include <vector>

#include "latent/process/conversions.hpp"

namespace latent::process {

inline constexpr int kBiasInstabilityComponents = 19;

// The GM components of BI(b, f_c) sampled at rate_hz (0: keep all K). Throws InvalidArgument
// unless b > 0 and fc_hz > 0.
std::vector<GaussMarkovParameters> bias_instability_components(double b, double fc_hz,
                                                               double rate_hz = 0.0);

// The IEEE 952 flat AV of bias instability, B²·2 ln 2/π (MATHS §1.2), for overlays.
double bias_instability_allan_plateau(double b);

}  // namespace latent::process
