#include "latent/variance/biweight.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"

namespace latent::variance {
namespace {

// A[k] = E[a^k ; |Z| ≤ c] with a = Z²/c², exactly: for c ≥ 3 from the truncated moments
// μ_{2k} = (2k − 1) μ_{2k−2} − 2 c^{2k−1} φ(c), μ_0 = 2Φ(c) − 1.
std::array<double, 11> truncated_moments(double c) {
  std::array<double, 11> a{};
  if (c < 3.0) {
    // Small c: the upward recursion cancels catastrophically; use the convergent series
    // E[a^k; |Z| ≤ c] = (2c/√(2π)) Σ_n (−c²/2)^n / (n! (2k + 2n + 1)) (term-wise integration).
    for (int k = 0; k < 11; ++k) {
      double term = 1.0, sum = 0.0;
      for (int n = 0; n < 200; ++n) {
        const double add = term / (2 * k + 2 * n + 1);
        sum += add;
        if (std::abs(add) < 1e-18 * std::abs(sum)) break;
        term *= -0.5 * c * c / (n + 1);
      }
      a[k] = 2.0 * c / std::sqrt(2.0 * std::numbers::pi) * sum;
    }
    return a;
  }
  const double pc = std::exp(-0.5 * c * c) / std::sqrt(2.0 * std::numbers::pi);
  double mu = 2.0 * normal_cdf(c) - 1.0;
  double c_pow = c;  // c^{2k−1}
  double c2k = 1.0;  // c^{2k}
  a[0] = mu;
  for (int k = 1; k < 11; ++k) {
    mu = (2 * k - 1) * mu - 2.0 * c_pow * pc;
    c2k *= c * c;
    c_pow *= c * c;
    a[k] = mu / c2k;
  }
  return a;
}

// Σ p_k A_k for a polynomial p in a.
template <std::size_t K>
double expect(const std::array<double, 11>& a, const std::array<double, K>& p) {
  double s = 0;
  for (std::size_t k = 0; k < K; ++k) s += p[k] * a[k];
  return s;
}

void check_c(double c) {
  if (!(c > 0) || !std::isfinite(c))
    throw InvalidArgument("biweight: tuning constant c = " + std::to_string(c) +
                          ", expected a finite value > 0");
}

}  // namespace

double biweight_consistency_constant(double c) {
  check_c(c);
  // ψ²/c² = a(1 − a)⁴ on |Z| ≤ c.
  return c * c * expect(truncated_moments(c), std::array<double, 6>{0, 1, -4, 6, -4, 1});
}

double biweight_scale_efficiency(double c) {
  check_c(c);
  const auto a = truncated_moments(c);
  // χ = ψ². Asymptotic variance of the M-scale: σ² Var χ(Z) / (E[χ'(Z) Z])²; the sample standard
  // deviation has σ²/2, hence eff = (E[χ'Z])² / (2 Var χ).
  // χ/c² = a(1 − a)⁴; χ²/c⁴ = a²(1 − a)⁸; χ'(z) z / c² = 2a(1 − a)³(1 − 5a).
  const double m = expect(a, std::array<double, 6>{0, 1, -4, 6, -4, 1});
  // a²(1 − a)⁸ = a² − 8a³ + 28a⁴ − 56a⁵ + 70a⁶ − 56a⁷ + 28a⁸ − 8a⁹ + a¹⁰ (MATHS §9: the defective
  // tool has +8 on the a⁹ term).
  const double m2 = expect(a, std::array<double, 11>{0, 0, 1, -8, 28, -56, 70, -56, 28, -8, 1});
  // 2a(1 − a)³(1 − 5a) = 2a − 16a² + 36a³ − 32a⁴ + 10a⁵.
  const double g = expect(a, std::array<double, 6>{0, 2, -16, 36, -32, 10});
  return g * g / (2.0 * (m2 - m * m));
}

namespace {
// E[χ'(Z)Z]/c² = E[2a(1 − a)³(1 − 5a)]: negative below c₀, positive above.
double slope_at_truth(double c) {
  return expect(truncated_moments(c), std::array<double, 6>{0, 2, -16, 36, -32, 10});
}
}  // namespace

double biweight_branch_point() {
  // slope_at_truth(1.5) < 0 < slope_at_truth(3) (efficiencies 0.18 and 0.11 there, so neither end
  // is near the zero) with a single sign change in between: bisection.
  static const double c0 = [] {
    double lo = 1.5, hi = 3.0;
    for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (slope_at_truth(mid) < 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }();
  return c0;
}

double biweight_tuning_constant(double efficiency) {
  if (!biweight_efficiency_accepted(efficiency)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "biweight tuning constant: Gaussian efficiency = %.6g, expected a value in "
                  "[%g, %g] (the range on which the robust estimator is accepted)",
                  efficiency, kBiweightMinEfficiency, kBiweightMaxEfficiency);
    throw InvalidArgument(buf);
  }
  // On (c₀, ∞) the efficiency increases from 0 to 1: bisection on [c₀, hi] with
  // efficiency(hi) ≥ kBiweightMaxEfficiency (c(0.99) ≈ 11.8).
  double lo = biweight_branch_point(), hi = 16.0;
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (biweight_scale_efficiency(mid) < efficiency ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace latent::variance
