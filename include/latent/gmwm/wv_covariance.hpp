#pragma once
// Analytic covariance of the Haar WV vector under a fitted model (MATHS 2.4 "exactly from a fitted
// model"), in the frequency domain: with D = ΔX the increments and G_j the level-j Haar filter
// acting on D (a triangle: two length-m_j boxcars convolved, /τ_j),
//   Cov(ν̂_j, ν̂_k) ≈ 2/max(M_j, M_k) · ∫ |G_j(f)|² |G_k(f)|² S_D(f)² df        (Parseval on
//   Σ_h γ_{W_jW_k}(h)²) + the drift term 4 μ_j μ_k G_j(0) G_k(0) S_D(0) / max(M_j, M_k),
// μ_j = E[W_j] = ω τ_j/4, |G_j(f)|² = sin⁴(π f m_j) / (τ_j² sin⁴(π f)); with a drift, the
// finite-sample variance of the mean of W_j (a boundary effect of order τ/M², dominant where DR
// dominates) is added: 8 μ_j μ_k S_X(0) Σ_a g^j_a g^k_a / (M_j M_k).
// Used by the optimal weighting (MATHS 4.2) and the sandwich (MATHS 4.4). The quadrature is
// log-spaced in f (64 Gauss–Legendre panels per octave) and replaces sin⁴ by its period averages
// where a level's oscillation is faster than the grid resolves, so the cost is O(J² · J · 512),
// independent of N.
#include <cstdint>

#include <Eigen/Core>

#include "latent/process/model.hpp"

namespace latent::gmwm {

// Spectral density of the increments ΔX of the model at frequency f (cycles/sample, 0 < f ≤ ½),
// summed over components (closed forms for WN, QN, RW, AR1, GM, MA1, ARMA11; other processes by
// a truncated sum of their increment autocovariance).
double increment_spectrum(const process::Model& model, double f);

// J × J covariance of ν̂ for levels 1..levels and series length n.
Eigen::MatrixXd wv_covariance_spectral(const process::Model& model, int levels, std::int64_t n);

}  // namespace latent::gmwm
