#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/variance/biweight.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace lv = latent::variance;

namespace {

// Independent check of the efficiency: direct numerical integration (composite Simpson, 20000
// panels on [0, c]) of ψ_c(z)², its square and χ'(z)z against the normal density, with
// ψ_c(z) = z(1 − (z/c)²)², χ = ψ², χ'(z) = 2ψ(z)ψ'(z), ψ'(z) = (1 − (z/c)²)(1 − 5(z/c)²).
double efficiency_by_integration(double c) {
  const int n = 20000;
  const double h = c / n;
  double e_chi = 0, e_chi2 = 0, e_d = 0;
  for (int i = 0; i <= n; ++i) {
    const double z = i * h;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double u = z / c, q = 1 - u * u;
    const double psi = z * q * q;
    const double dpsi = q * (1 - 5 * u * u);
    const double phi = std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
    e_chi += w * psi * psi * phi;
    e_chi2 += w * psi * psi * psi * psi * phi;
    e_d += w * 2 * psi * dpsi * z * phi;
  }
  const double k = 2 * h / 3;  // ×2 for the symmetric half-line
  e_chi *= k;
  e_chi2 *= k;
  e_d *= k;
  return e_d * e_d / (2 * (e_chi2 - e_chi * e_chi));
}

}  // namespace

TEST(Biweight, TuningConstantsFromTheCorrectEfficiency) {
  // MATHS 2.5: c(0.6) ≈ 4.400, c(0.3) ≈ 3.505 (4 printed digits → 5e-4).
  EXPECT_NEAR(lv::biweight_tuning_constant(0.6), 4.400, 5e-4);
  EXPECT_NEAR(lv::biweight_tuning_constant(0.3), 3.505, 5e-4);
  for (double eff : {0.05, 0.3, 0.6, 0.8, 0.95}) {
    const double c = lv::biweight_tuning_constant(eff);
    // Library (exact truncated moments) vs. independent quadrature; Simpson error ≪ 1e-9 here.
    EXPECT_NEAR(efficiency_by_integration(c), eff, 1e-8) << eff;
    EXPECT_NEAR(lv::biweight_scale_efficiency(c), eff, 1e-10) << eff;
  }
  EXPECT_THROW(lv::biweight_tuning_constant(0.0), latent::InvalidArgument);
  EXPECT_THROW(lv::biweight_tuning_constant(1.0), latent::InvalidArgument);
  EXPECT_THROW(lv::biweight_scale_efficiency(-1.0), latent::InvalidArgument);
}

TEST(Biweight, ConsistencyConstantIsTheGaussianExpectation) {
  const double c = 4.4;
  const int n = 20000;
  const double h = c / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double z = i * h, u = z / c, q = 1 - u * u;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += w * std::pow(z * q * q, 2) * std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
  }
  EXPECT_NEAR(lv::biweight_consistency_constant(c) / (2 * h / 3 * s), 1.0, 1e-9);
}

TEST(RobustWaveletVariance, ConsistentAtTheGaussian) {
  // WN(σ² = 2): robust ν̂²_j must estimate σ²/τ_j (consistency constant E_Φ[ψ²]); checked against
  // its own 99.9 % interval on every level (fixed seed).
  std::vector<double> x(1 << 14);
  latent::Rng(5).fill_normal(x, std::sqrt(2.0));
  lv::WaveletVarianceOptions opt;
  opt.robust = true;
  opt.alpha = 1e-3;
  const auto wv = lv::wavelet_variance(x, opt);
  EXPECT_EQ(wv.status, latent::Status::ok);
  EXPECT_NEAR(wv.efficiency, 0.6, 1e-9);
  for (int j = 0; j < wv.levels(); ++j) {
    EXPECT_LE(wv.ci_low[j], 2.0 / wv.scales[j]) << j + 1;
    EXPECT_GE(wv.ci_high[j], 2.0 / wv.scales[j]) << j + 1;
    EXPECT_GT(wv.ci_low[j], 0.0);
  }
}

TEST(RobustWaveletVariance, ResistsOnePercentOutliers) {
  // WN(1), N = 2^12, then 1 % of the samples (every 100th) replaced by ±30. An isolated outlier
  // touches τ_j coefficients of level j, i.e. 2 % and 4 % of levels 1 and 2: there the robust WV
  // of the contaminated series stays inside the 95 % interval of the robust WV of the clean series
  // (its bias ≈ −1.2·fraction stays below the half-widths 8 %, 11 %), while the classical WV of
  // the contaminated series is pushed far above (by ≈ 0.01·900/τ_j·2). At level 3 (8 % of the
  // coefficients contaminated) the measured bias, −10 %, already exceeds its half-width: the
  // protection of a coefficient-wise M-estimator fades as τ_j·(outlier rate) grows.
  const std::size_t n = 1 << 12;
  std::vector<double> x(n);
  latent::Rng rng(42);
  rng.fill_normal(x);
  const auto clean = lv::wavelet_variance(x);
  lv::WaveletVarianceOptions ropt;
  ropt.robust = true;
  const auto clean_robust = lv::wavelet_variance(x, ropt);
  for (std::size_t i = 50; i < n; i += 100) x[i] = (i / 100) % 2 ? 30.0 : -30.0;
  const auto robust = lv::wavelet_variance(x, ropt);
  const auto classical = lv::wavelet_variance(x);
  for (int j = 0; j < 2; ++j) {
    EXPECT_GE(robust.variance[j], clean_robust.ci_low[j]) << j + 1;
    EXPECT_LE(robust.variance[j], clean_robust.ci_high[j]) << j + 1;
    EXPECT_GT(classical.variance[j], clean.ci_high[j]) << j + 1;
  }
}
