// Issue 9 row 6: the biweight tuning constant is a continuous, increasing function of the Gaussian
// efficiency over the whole accepted range, and efficiencies outside it are rejected.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/variance/biweight.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace lv = latent::variance;

namespace {

// Independent definition of the efficiency of the M-scale with χ = ψ_c², ψ_c(z) = z(1 − (z/c)²)²
// on |z| ≤ c: eff = E[χ'(Z)Z]² / (2 Var χ(Z)), Z ~ N(0, 1), χ'(z)z = 2ψ(z)ψ'(z)z. Each expectation
// by the composite trapezoid rule with two Richardson steps (Romberg) on [0, c]: the
// integrands are polynomials × φ, smooth on [0, c], so Romberg from 4096 panels is exact to ~1e-12.
double integrate(double c, int panels, int which) {
  const double h = c / panels;
  double s = 0;
  for (int i = 0; i <= panels; ++i) {
    const double z = i * h, u = z / c, q = 1 - u * u;
    const double psi = z * q * q, dpsi = q * (1 - 5 * u * u);
    const double phi = std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
    const double f = which == 0 ? psi * psi : which == 1 ? std::pow(psi, 4) : 2 * psi * dpsi * z;
    s += (i == 0 || i == panels ? 0.5 : 1.0) * f * phi;
  }
  return 2 * h * s;  // ×2: even integrand on the whole line
}

double romberg(double c, int which) {
  const double t1 = integrate(c, 4096, which), t2 = integrate(c, 8192, which),
               t3 = integrate(c, 16384, which);
  const double r1 = (4 * t2 - t1) / 3, r2 = (4 * t3 - t2) / 3;
  return (16 * r2 - r1) / 15;
}

double efficiency_independent(double c) {
  const double m = romberg(c, 0), m2 = romberg(c, 1), d = romberg(c, 2);
  return d * d / (2 * (m2 - m * m));
}

// Inverse by bisection on the branch where the slope E[χ'Z] is positive (the consistent branch):
// scan c upward from 1 in steps of 0.01 to find where E[χ'Z] changes sign, then bisect.
double branch_point_independent() {
  double c = 1.0;
  while (romberg(c + 0.01, 2) < 0) c += 0.01;
  double lo = c, hi = c + 0.01;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (romberg(mid, 2) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double tuning_constant_independent(double eff, double c0) {
  double lo = c0, hi = 30;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (efficiency_independent(mid) < eff ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(BiweightRange, BranchPointMatchesIndependentQuadrature) {
  EXPECT_NEAR(lv::biweight_branch_point(), branch_point_independent(), 1e-8);
}

TEST(BiweightRange, TuningConstantIsContinuousIncreasingAndMatchesQuadrature) {
  // 40 efficiencies across the accepted range, endpoints included. The old code jumped from
  // c = 0.90 to 3.35 between 0.22 and 0.24 (it bisected across the non-monotone lower branch).
  const double c0 = branch_point_independent();
  double previous_c = 0;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    const double eff = lv::kBiweightMinEfficiency +
                       (lv::kBiweightMaxEfficiency - lv::kBiweightMinEfficiency) * i / (n - 1);
    const double c = lv::biweight_tuning_constant(eff);
    EXPECT_GT(c, c0) << eff;
    EXPECT_GT(c, previous_c) << eff;
    // Bisection on the quadrature efficiency: 60 halvings of [c₀, 30] ≈ 3e-17, quadrature 1e-12;
    // dc/deff ≤ ~5 on the range, so 1e-8 is far above both errors.
    EXPECT_NEAR(c, tuning_constant_independent(eff, c0), 1e-8) << eff;
    EXPECT_NEAR(efficiency_independent(c), eff, 1e-9) << eff;
    previous_c = c;
  }
  // Continuity across the old jump, in fine steps: |Δc| ≤ max slope × Δeff. The slope dc/deff is
  // below 10 on [0.2, 0.26] (≈ 2.5 there: c rises 3.2 → 3.35 while eff rises 0.18 → 0.24).
  for (double eff = 0.20; eff < 0.26; eff += 0.002) {
    const double a = lv::biweight_tuning_constant(eff),
                 b = lv::biweight_tuning_constant(eff + 0.002);
    EXPECT_GT(b, a) << eff;
    EXPECT_LT(b - a, 10 * 0.002) << eff;
  }
}

TEST(BiweightRange, OutOfRangeEfficiencyIsRejectedNamingTheRange) {
  for (double eff : {0.0, 1e-300, 0.01, 0.049, 0.995, 1.0, -1.0, double(NAN), double(INFINITY)}) {
    try {
      lv::biweight_tuning_constant(eff);
      ADD_FAILURE() << "accepted " << eff;
    } catch (const latent::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("[0.05, 0.99]"), std::string::npos) << e.what();
    }
    lv::WaveletVarianceOptions opt;
    opt.robust = true;
    opt.efficiency = eff;
    std::vector<double> x(256, 0.0);
    latent::Rng(1).fill_normal(x, 1.0);
    EXPECT_THROW(lv::wavelet_variance(x, opt), latent::InvalidArgument) << eff;
  }
  // A tuning constant below the branch point is on the inconsistent branch.
  lv::WaveletVarianceOptions opt;
  opt.robust = true;
  opt.tuning_constant = 1.0;
  std::vector<double> x(256);
  latent::Rng(1).fill_normal(x, 1.0);
  EXPECT_THROW(lv::wavelet_variance(x, opt), latent::InvalidArgument);
}

TEST(BiweightRange, LowAcceptedEfficiencyIsConsistentOnWhiteNoise) {
  // WN σ² = 1e-4 (the w.csv), N = 2^17. The old code gave level 4 = 3.6e-4 for a truth of
  // 6.4e-6 at eff 0.2 (c on the inconsistent branch). Truth ν²_j = σ²/τ_j, τ_j = 2^j.
  // Root existence: near c₀ the maximum of E[χ(Z r)] over r exceeds E_Φ[χ] by only 0.024 SD(χ)
  // (eff 0.05), 0.047 (0.1), 0.097 (0.2) (quadrature, docs/variance.md), so a level needs about
  // (4/margin)² = 28600, 7100, 1700 equivalent independent coefficients η ≈ M_j/τ_j for the root to
  // exist with 4 SD to spare: eff 0.05 on level 1 (η = 65535), 0.1 and 0.2 on levels 1–3 (η ≥
  // 16383). Bound on ν̂²: 5 asymptotic SDs, relative SD √(2/(η eff)).
  const double sigma2 = 1e-4;
  const int n = 1 << 17;
  std::vector<double> x(n);
  latent::Rng(20260917).fill_normal(x, std::sqrt(sigma2));
  for (const auto& [eff, levels] : {std::pair{lv::kBiweightMinEfficiency, 1}, {0.1, 3}, {0.2, 3}}) {
    lv::WaveletVarianceOptions opt;
    opt.robust = true;
    opt.efficiency = eff;
    opt.levels = levels;
    const auto wv = lv::wavelet_variance(x, opt);
    ASSERT_EQ(wv.status, latent::Status::ok) << eff << " " << wv.message;
    EXPECT_NEAR(wv.efficiency, eff, 1e-9);
    for (int j = 0; j < levels; ++j) {
      const double tau = std::ldexp(1.0, j + 1);
      const double truth = sigma2 / tau;
      const double eta = (n - tau + 1) / tau;
      const double rel_sd = std::sqrt(2.0 / (eta * eff));
      EXPECT_NEAR(wv.variance[j] / truth, 1.0, 5 * rel_sd) << "eff " << eff << " level " << j + 1;
    }
  }
}
