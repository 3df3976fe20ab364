#include "latent/variance/wavelet_variance.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/variance/allan_variance.hpp"

namespace lv = latent::variance;

namespace {
std::vector<double> white(std::size_t n, std::uint64_t seed, double sd = 1.0) {
  std::vector<double> x(n);
  latent::Rng rng(seed);
  rng.fill_normal(x, sd);
  return x;
}
}  // namespace

TEST(WaveletVariance, HandComputedTinySeries) {
  // x = 1, 4, 2, 8. Level 1: W = ½(x_t − x_{t−1}) = 1.5, −1, 3 → mean of squares 12.25/3.
  // Level 2: W_3 = (x_3 + x_2 − x_1 − x_0)/4 = 5/4 → 1.5625 (one coefficient).
  const std::vector<double> x{1, 4, 2, 8};
  lv::WaveletVarianceOptions opt;
  opt.levels = 2;
  const auto wv = lv::wavelet_variance(x, opt);
  ASSERT_EQ(wv.levels(), 2);
  EXPECT_DOUBLE_EQ(wv.scales[0], 2.0);
  EXPECT_DOUBLE_EQ(wv.scales[1], 4.0);
  EXPECT_NEAR(wv.variance[0], 12.25 / 3.0, 1e-15);
  EXPECT_NEAR(wv.variance[1], 1.5625, 1e-15);
  EXPECT_EQ(wv.n_coefficients[0], 3);
  EXPECT_EQ(wv.n_coefficients[1], 1);
  // η = max(M/τ, 1): 3/2 and 1 (MATHS 2.3).
  EXPECT_DOUBLE_EQ(wv.edf[0], 1.5);
  EXPECT_DOUBLE_EQ(wv.edf[1], 1.0);
}

TEST(WaveletVariance, DefaultLevelsAndMeanInvariance) {
  auto x = white(1000, 7);
  const auto a = lv::wavelet_variance(x);
  EXPECT_EQ(a.levels(), 8);  // ⌊log₂ 1000⌋ − 1 = 8
  // A large offset must not cost digits (the mean is removed before the pyramid).
  for (double& v : x) v += 1e8;
  const auto b = lv::wavelet_variance(x);
  for (int j = 0; j < a.levels(); ++j)
    EXPECT_NEAR(b.variance[j] / a.variance[j], 1.0, 1e-7) << "level " << j + 1;
}

TEST(WaveletVariance, BlockBoundariesDoNotMatter) {
  // N spans several internal blocks and a partial last one; compare with the direct definition
  // W_{j,t} = (S_t − 2S_{t−m} + S_{t−τ})/τ computed naively in long double.
  const auto x = white(5000, 11);
  const auto wv = lv::wavelet_variance(x);
  std::vector<long double> s(x.size() + 1, 0);
  for (std::size_t i = 0; i < x.size(); ++i) s[i + 1] = s[i] + x[i];
  for (int j = 1; j <= wv.levels(); ++j) {
    const std::size_t tau = std::size_t{1} << j, m = tau / 2;
    long double acc = 0;
    std::size_t cnt = 0;
    for (std::size_t t = tau - 1; t < x.size(); ++t) {
      const long double w = (s[t + 1] - 2 * s[t + 1 - m] + s[t + 1 - tau]) / tau;
      acc += w * w;
      ++cnt;
    }
    EXPECT_NEAR(wv.variance[j - 1] / static_cast<double>(acc / cnt), 1.0, 1e-12) << j;
  }
}

TEST(WaveletVariance, WhiteNoiseMatchesTheoryWithinInterval) {
  // WN: ν² = σ²/τ (MATHS 1.1). One series, 95 % η₃ intervals at 11 levels: with independent-ish
  // levels the chance that any misses is ≈ 1 − 0.95^11 ≈ 43 %, so we ask for 99.9 % intervals
  // (miss chance ≈ 1.1 %) and the fixed seed makes it deterministic.
  const double sigma2 = 2.5;
  const auto x = white(1 << 13, 2024, std::sqrt(sigma2));
  lv::WaveletVarianceOptions opt;
  opt.alpha = 1e-3;
  const auto wv = lv::wavelet_variance(x, opt);
  for (int j = 0; j < wv.levels(); ++j) {
    const double truth = sigma2 / wv.scales[j];
    EXPECT_LE(wv.ci_low[j], truth) << "level " << j + 1;
    EXPECT_GE(wv.ci_high[j], truth) << "level " << j + 1;
  }
}

TEST(WaveletVariance, BadInput) {
  const std::vector<double> three{1, 2, 3};
  EXPECT_THROW(lv::wavelet_variance(three), latent::InvalidArgument);
  std::vector<double> x = white(64, 1);
  lv::WaveletVarianceOptions too_many;
  too_many.levels = 7;  // ⌊log₂ 64⌋ = 6 is the largest
  EXPECT_THROW(lv::wavelet_variance(x, too_many), latent::InvalidArgument);
  too_many.levels = 6;
  EXPECT_NO_THROW(lv::wavelet_variance(x, too_many));
  lv::WaveletVarianceOptions bad_eff;
  bad_eff.robust = true;
  for (double e : {0.0, 1.0, -0.2, 1.5}) {
    bad_eff.efficiency = e;
    EXPECT_THROW(lv::wavelet_variance(x, bad_eff), latent::InvalidArgument) << e;
  }
  x[10] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lv::wavelet_variance(x), latent::InvalidArgument);
  x[10] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(lv::wavelet_variance(x), latent::InvalidArgument);
  EXPECT_THROW(lv::wavelet_variance(white(64, 1), {}, 0.0), latent::InvalidArgument);
}

TEST(WaveletVariance, AllanEqualsTwiceWaveletVariance) {
  // MATHS 1.2: AV(n) = 2 ν̂²(τ = 2n) for the maximal-overlap estimators. The AV side is computed
  // from phase data by second differences (not through the pyramid).
  const auto y = white(3000, 5);
  std::vector<double> x(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) x[i + 1] = x[i] + y[i];
  lv::AllanOptions opt;
  opt.intervals = false;
  opt.taus.kind = lv::TauGridKind::explicit_m;
  opt.taus.m = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512};
  const auto av = lv::allan_variance_phase(x, 1.0, opt);
  const auto wv = lv::wavelet_variance(y);
  ASSERT_EQ(av.m.size(), 10u);
  for (std::size_t i = 0; i < av.m.size(); ++i) {
    EXPECT_NEAR(av.variance[i] / (2.0 * wv.variance[i]), 1.0, 1e-12) << av.m[i];
    EXPECT_EQ(av.n_terms[i], wv.n_coefficients[i]);
  }
}
