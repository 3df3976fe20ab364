#pragma once
// Haar WV from lag sequences, for the processes whose WV has no closed form (PL, FL, MATERN).
//
// The Haar coefficient at scale τ = 2m is aᵀX with a = +1/τ on one half and −1/τ on the other
// (Σa = 0), so with the semivariogram g(h) = ½Var(X_{t+h} − X_t)
//   ν(τ) = −Σ_{i,l} a_i a_l g(|i − l|) = −(2/τ²) Σ_{h=1}^{τ−1} g(h) r(h),
//   r(h) = 2 max(m − h, 0) − min(h, 2m − h)   (the lag-h autocorrelation count of the ±1 filter).
// Since Σ_{h=1}^{τ−1} r(h) = −τ/2, a stationary process (g = γ(0) − γ(h)) gives
//   ν(τ) = γ(0)/τ + (2/τ²) Σ_{h=1}^{τ−1} γ(h) r(h),
// which is MATHS §1.1's generic formula regrouped. O(τ) per scale.
#include <cmath>
#include <string>

#include "latent/core/error.hpp"
#include "process/number_text.hpp"

namespace latent::process::detail {

// r(h) above, 1 ≤ h ≤ 2m − 1.
inline double haar_lag_weight(long m, long h) {
  return h <= m ? static_cast<double>(2 * m - 3 * h) : -static_cast<double>(2 * m - h);
}

// m = τ/2 for an even integer τ ≥ 2; throws InvalidArgument otherwise (the lag sums need integer
// half-scales; every scale the estimators use is 2^j).
inline long half_scale(std::string_view code, double tau) {
  const double m = 0.5 * tau;
  if (!(std::isfinite(tau) && tau >= 2.0 && m == std::floor(m) && m < 9.0e15)) {
    throw InvalidArgument(std::string(code) +
                          " wavelet_variance: scale tau = " + format_double(tau) +
                          "; expected an even integer tau >= 2 (samples): its WV is a lag sum");
  }
  return static_cast<long>(m);
}

// The error of continuous_block()/discrete_block() for the processes without a finite state.
inline InvalidArgument no_state_space(std::string_view code, std::string_view what) {
  return InvalidArgument(std::string(code) + " (" + std::string(what) +
                         ") has no finite-dimensional state-space form: it cannot be used in a "
                         "Kalman filter or a state augmentation (latent kf, nav); expected a "
                         "model of WN, RW, DR, AR1, GM, MA1, ARMA11, RC or BI there");
}

}  // namespace latent::process::detail
