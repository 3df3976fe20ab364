#pragma once
// Haar WV of an AR(1) with unit MARGINAL variance, in a form that stays accurate for φ → 1
// (MATHS §1.1). Shared by AR1, GM, ARMA11 and BI.
namespace latent::process::detail {

struct UnitAr1Wv {
  double w = 0.0;  // ν²(τ) / marginal variance
  double dw_dparam =
      0.0;  // ∂w/∂φ (ar1_unit_wv) or ∂w/∂δ (ar1_unit_wv_delta), marginal variance fixed
};

// φ ∈ (−1, 1), τ ≥ 1. For φ < 0, τ/2 must be an integer (φ^{τ/2} is otherwise not real);
// throws InvalidArgument if it is not.
UnitAr1Wv ar1_unit_wv(double phi, double tau);

// Same with φ = e^{−δ}, δ > 0 (GM: δ = β/f), derivative with respect to δ.
UnitAr1Wv ar1_unit_wv_delta(double delta, double tau);

// Generic formula of MATHS §1.1 from an autocovariance γ(h), scale τ = 2n, n integer ≥ 1. O(n);
// used to cross-check closed forms.
template <class Gamma>
double haar_wv_from_autocovariance(const Gamma& gamma, long n) {
  double s = static_cast<double>(n) * (gamma(0) - gamma(n));
  for (long i = 1; i < n; ++i) {
    s += static_cast<double>(i) * (2.0 * gamma(n - i) - gamma(i) - gamma(2 * n - i));
  }
  return s / (2.0 * static_cast<double>(n) * static_cast<double>(n));
}

}  // namespace latent::process::detail
