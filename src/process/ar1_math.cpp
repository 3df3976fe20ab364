// AR(1) Haar WV (MATHS §1.1) rewritten so that no catastrophic cancellation occurs as φ → 1.
//
// With φ = e^{−δ}, m = τ/2, c = mδ, ε = 1 − φ, the MATHS §1.1 numerator is
//   (φ² − 1)τ + 2φ(φ^τ − 4φ^m + 3) = 2m·h(δ) + 2φ·g3(c),
//   h(δ)  = e^{−2δ} − 1 + 2δ e^{−δ}          = −δ³/3 + O(δ⁴),
//   g3(c) = e^{−2c} − 1 − 4(e^{−c} − 1) − 2c  = −2c³/3 + O(c⁴),
// and the two terms have the same sign, so nothing cancels once h and g3 are evaluated by their
// Taylor series for small arguments. For unit marginal variance (σ² = 1 − φ²) the denominator
// (φ − 1)³(φ + 1)τ² / (1 − φ²) becomes −4m²ε². For φ ≤ 1/2 the MATHS form is used as printed.
#include "process/ar1_math.hpp"

#include <cmath>
#include <string>

#include "latent/core/error.hpp"
#include "process/number_text.hpp"

namespace latent::process::detail {
namespace {

constexpr double kSeriesBelow = 0.5;  // series/direct switch: both lose < 2^6 ulp there
constexpr int kTerms = 40;            // (2·0.5)^40/40! ≪ 1e-17

// h(δ) = Σ_{r≥3} [(−2δ)^r − 2r(−δ)^r]/r!
double h_fn(double d) {
  if (d >= kSeriesBelow) return std::expm1(-2.0 * d) + 2.0 * d * std::exp(-d);
  double a = 1.0, b = 1.0, s = 0.0;
  for (int r = 1; r <= kTerms; ++r) {
    a *= -2.0 * d / r;
    b *= -d / r;
    if (r >= 3) s += a - 2.0 * r * b;
  }
  return s;
}

// g3(c) = Σ_{r≥3} [(−2c)^r − 4(−c)^r]/r!
double g3_fn(double c) {
  if (c >= kSeriesBelow) return std::expm1(-2.0 * c) - 4.0 * std::expm1(-c) - 2.0 * c;
  double a = 1.0, b = 1.0, s = 0.0;
  for (int r = 1; r <= kTerms; ++r) {
    a *= -2.0 * c / r;
    b *= -c / r;
    if (r >= 3) s += a - 4.0 * b;
  }
  return s;
}

// q(δ) = e^{−δ} − 1 + δ = Σ_{r≥2} (−δ)^r/r!
double q_fn(double d) {
  if (d >= kSeriesBelow) return std::expm1(-d) + d;
  double b = 1.0, s = 0.0;
  for (int r = 1; r <= kTerms; ++r) {
    b *= -d / r;
    if (r >= 2) s += b;
  }
  return s;
}

double real_power(double phi, double k) {
  if (phi < 0.0 && k != std::floor(k)) {
    throw InvalidArgument("AR(1) wavelet variance: phi = " + format_double(phi) +
                          " < 0 needs an even integer scale tau; got tau/2 = " + format_double(k));
  }
  return std::pow(phi, k);
}

}  // namespace

UnitAr1Wv ar1_unit_wv_delta(double d, double tau) {
  const double m = 0.5 * tau;
  const double c = m * d;
  const double phi = std::exp(-d);
  const double eps = -std::expm1(-d);
  const double g3 = g3_fn(c);
  const double N = 2.0 * m * h_fn(d) + 2.0 * phi * g3;
  const double den = -4.0 * m * m * eps * eps;
  UnitAr1Wv r;
  r.w = N / den;
  // dh/dδ = −2φ q(δ); dg3/dc = −2 (e^{−c} − 1)²; dε/dδ = φ.
  const double em1 = std::expm1(-c);
  const double dN = -4.0 * m * phi * q_fn(d) - 2.0 * phi * g3 + 2.0 * phi * m * (-2.0 * em1 * em1);
  r.dw_dparam = (dN * eps - 2.0 * N * phi) / (den * eps);
  return r;
}

UnitAr1Wv ar1_unit_wv(double phi, double tau) {
  if (phi > 0.5) {
    // δ = −ln φ; ln1p of the exact (Sterbenz) φ − 1.
    const double d = -std::log1p(phi - 1.0);
    UnitAr1Wv r = ar1_unit_wv_delta(d, tau);
    r.dw_dparam = -r.dw_dparam / phi;  // dδ/dφ = −1/φ
    return r;
  }
  // MATHS §1.1 as printed, times (1 − φ²): w = −N_a / ((1 − φ)² τ²).
  const double m = 0.5 * tau;
  const double pt = real_power(phi, tau), pm = real_power(phi, m);
  const double G = pt - 4.0 * pm + 3.0;
  const double Na = (phi * phi - 1.0) * tau + 2.0 * phi * G;
  const double dNa = 2.0 * phi * tau + 2.0 * G + 2.0 * (tau * pt - 4.0 * m * pm);
  const double om = 1.0 - phi;
  UnitAr1Wv r;
  r.w = -Na / (om * om * tau * tau);
  r.dw_dparam = -(dNa * om + 2.0 * Na) / (om * om * om * tau * tau);
  return r;
}

}  // namespace latent::process::detail
