// Greenhall & Riley, "Uncertainty of stability variances based on finite differences" (PTTI 2003):
// the EDF of a finite-difference variance is M·sz(0)²/BasicSum, where sz is the autocovariance
// (up to a constant) of the filtered phase increments in units of the stride, built from the
// generalised structure function sw of power-law noise α. We evaluate BasicSum exactly for every
// J (at most (d+1)·S terms, O(m) per τ), instead of the paper's large-J asymptotic tables.
#include <cmath>
#include <cstdint>

#include "variance/allan_intervals.hpp"

namespace latent::variance::detail {
namespace {

using real = long double;

real sw(real t, int alpha) {
  const real a = std::fabs(t);
  const real lg = a > 0 ? std::log(a) : 0;  // t^k ln|t| → 0 at t = 0
  switch (alpha) {
    case 2:
      return -a;
    case 1:
      return t * t * lg;
    case 0:
      return a * a * a;
    case -1:
      return -t * t * t * t * lg;
    case -2:
      return -a * a * a * a * a;
    case -3:
      return t * t * t * t * t * t * lg;
    case -4:
      return a * a * a * a * a * a * a;
  }
  return 0;
}

// Filter of the phase by the (unit-area) moving average of width 1/F in stride units.
real sx(real t, real F, int alpha) {
  const real h = 1 / F;
  return F * F * (2 * sw(t, alpha) - sw(t - h, alpha) - sw(t + h, alpha));
}

real sz(real t, real F, int alpha, int d) {
  auto s = [&](real u) { return sx(u, F, alpha); };
  switch (d) {
    case 1:
      return 2 * s(t) - s(t - 1) - s(t + 1);
    case 2:
      return 6 * s(t) - 4 * (s(t - 1) + s(t + 1)) + s(t - 2) + s(t + 2);
    case 3:
      return 20 * s(t) - 15 * (s(t - 1) + s(t + 1)) + 6 * (s(t - 2) + s(t + 2)) - s(t - 3) -
             s(t + 3);
  }
  return 0;
}

}  // namespace

double greenhall_edf(int alpha, int d, std::int64_t m, std::int64_t F, std::int64_t S,
                     std::int64_t n_phase) {
  if (alpha + 2 * d <= 1 || m < 1 || F < 1 || S < 1) return 0;
  // L: phase points spanned by one term; M: number of terms; J: lags with non-zero correlation.
  const std::int64_t L = m / F + m * d;
  if (n_phase < L) return 0;
  const std::int64_t M = 1 + (S * (n_phase - L)) / m;
  const std::int64_t J = std::min<std::int64_t>(M, (d + 1) * S);
  // Time in units of m·τ₀ (the difference lag); the stride is m/S samples = 1/S of that unit;
  // the averaging filter of the modified variance has width m samples = 1 unit (F = 1) and the
  // unmodified one 1 sample = 1/m unit (F = m).
  const real Fr = static_cast<real>(F);
  const real Sr = static_cast<real>(S);
  const real Mr = static_cast<real>(M);
  const real z0 = sz(0, Fr, alpha, d);
  real sum = z0 * z0;
  for (std::int64_t j = 1; j < J; ++j) {
    const real z = sz(static_cast<real>(j) / Sr, Fr, alpha, d);
    sum += 2 * (1 - static_cast<real>(j) / Mr) * z * z;
  }
  if (J < M) {
    const real z = sz(static_cast<real>(J) / Sr, Fr, alpha, d);
    sum += (1 - static_cast<real>(J) / Mr) * z * z;
  }
  return static_cast<double>(Mr * z0 * z0 / sum);
}

}  // namespace latent::variance::detail
