#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/variance/wavelet_variance.hpp"
#include "wn_ar1_test_util.hpp"

namespace lv = latent::variance;

using latent::testing::increment_acf;
using latent::testing::wn_ar1;

TEST(WaveletVarianceCovariance, ModelWhiteNoiseDiagonalIsExact) {
  // WN alone: W_{1,t} = ½(X_t − X_{t−1}), Var = σ²/2, lag-1 autocovariance −σ²/4 and zero beyond.
  // Var(ν̂_1) = (1/M²)[M·2(σ²/2)² + 2(M − 1)·2(σ²/4)²] with M = n − 1 (hand-derived).
  const double s2 = 1.7;
  const std::int64_t n = 100;
  const auto cov = lv::wavelet_variance_covariance_model(
      [&](std::int64_t h) { return h == 0 ? 2 * s2 : (h == 1 ? -s2 : 0.0); }, 0.0, 3, n);
  const double m = n - 1;
  const double expect =
      (m * 2 * std::pow(s2 / 2, 2) + 2 * (m - 1) * 2 * std::pow(s2 / 4, 2)) / (m * m);
  EXPECT_NEAR(cov(0, 0) / expect, 1.0, 1e-12);
  EXPECT_NEAR((cov - cov.transpose()).norm(), 0.0, 1e-18);
}

TEST(WaveletVarianceCovariance, DriftMeanTermAndRandomWalkSupport) {
  // RW increments are white: γ_Δ(0) = γ²; with drift the Isserlis mean term 4μ_jμ_kγ adds. The
  // result must grow with the drift and stay symmetric positive definite.
  const auto a = lv::wavelet_variance_covariance_model(
      [](std::int64_t h) { return h == 0 ? 1e-2 : 0.0; }, 0.0, 6, 1000);
  const auto b = lv::wavelet_variance_covariance_model(
      [](std::int64_t h) { return h == 0 ? 1e-2 : 0.0; }, 0.05, 6, 1000);
  for (int j = 0; j < 6; ++j) EXPECT_GT(b(j, j), a(j, j));
  // The size of the mean term on the diagonal, derived here: level j's coefficient is
  // W_t = Σ_l a_l X_{t−l}, a_l = +1/τ (l < τ/2), −1/τ (τ/2 ≤ l < τ); as Σ a_l = 0 it is
  // Σ_i g_i ΔX_{t−i} with g_i = Σ_{l≤i} a_l, so E[W] = μ_j = ω Σ g_i (= ωτ/4) and, for white
  // increments of variance γ², γ_W(h) = γ² Σ_i g_i g_{i+|h|}. Isserlis: Cov(W_s², W_t²) =
  // 2γ_W(s−t)² + 4μ_j²γ_W(s−t), so the drift adds (4μ_j²/M²) Σ_{|h|<M} (M − |h|) γ_W(h) to
  // Var(ν̂_j), M = n − τ + 1.
  const double g2 = 1e-2, omega = 0.05;
  const std::int64_t n = 1000;
  for (int j = 1; j <= 6; ++j) {
    const int tau = 1 << j;
    std::vector<double> g(static_cast<std::size_t>(tau - 1));
    double acc_a = 0, mu = 0;
    for (int i = 0; i < tau - 1; ++i) {
      acc_a += (i < tau / 2 ? 1.0 : -1.0) / tau;
      g[static_cast<std::size_t>(i)] = acc_a;
      mu += omega * acc_a;
    }
    EXPECT_NEAR(mu, omega * tau / 4.0, 1e-15);
    const double M = static_cast<double>(n - tau + 1);
    double sum = 0;
    for (int h = -(tau - 2); h <= tau - 2; ++h) {
      double gw = 0;
      for (int i = 0; i + std::abs(h) < tau - 1; ++i)
        gw += g[static_cast<std::size_t>(i)] * g[static_cast<std::size_t>(i + std::abs(h))];
      sum += (M - std::abs(h)) * g2 * gw;
    }
    const double mean_term = 4 * mu * mu / (M * M) * sum;
    EXPECT_NEAR((b(j - 1, j - 1) - a(j - 1, j - 1)) / mean_term, 1.0, 1e-10) << "level " << j;
  }
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(a).info(), Eigen::Success);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(b).info(), Eigen::Success);
}

TEST(WaveletVarianceCovariance, DataEstimatorAgreesWithModelOnAverage) {
  // The data estimator (2/M)Σ_{|h|≤τ_j+τ_k} γ̂² averaged over 20 series of WN(1) + AR1(0.5, 0.1)
  // (correlation length ≈ 1.4 samples, so the automatic lag window holds ≥ 99 % of the sum) must
  // agree with the exact model covariance on the diagonal of levels 1..6. The average of 20 has a
  // relative spread ≈ 1/√(20·M/(2τ)) ≈ 2.8 % at level 6; bound 10 %.
  const int R = 20, J = 6;
  const std::int64_t n = 8192;
  latent::Rng rng(99);
  Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(J, J);
  for (int r = 0; r < R; ++r) {
    const auto x = wn_ar1(n, 1.0, 0.5, 0.1, rng);
    acc += lv::wavelet_variance_covariance(x, J);
  }
  acc /= R;
  const auto model = lv::wavelet_variance_covariance_model(
      [&](std::int64_t h) { return increment_acf(h, 1.0, 0.5, 0.1); }, 0.0, J, n);
  for (int j = 0; j < J; ++j) EXPECT_NEAR(acc(j, j) / model(j, j), 1.0, 0.10) << j + 1;
}

TEST(WaveletVarianceCovariance, BadInput) {
  const std::vector<double> x(64, 1.0);
  EXPECT_THROW(lv::wavelet_variance_covariance(x, 7), latent::InvalidArgument);
  EXPECT_THROW(lv::wavelet_variance_covariance(x, 0), latent::InvalidArgument);
  EXPECT_THROW(lv::wavelet_variance_covariance(x, 3, -1), latent::InvalidArgument);
  EXPECT_THROW(lv::wavelet_variance_covariance_model(nullptr, 0.0, 3, 64), latent::InvalidArgument);
  EXPECT_THROW(lv::wavelet_variance_covariance_model([](std::int64_t) { return 1.0; }, 0.0, 3, 2),
               latent::InvalidArgument);
}
