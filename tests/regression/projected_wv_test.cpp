// The expected WV of projected, zero-filled residuals and the Toeplitz products (projected_wv.hpp),
// against dense computations written independently of the fast paths.
#include "regression/projected_wv.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "latent/process/model.hpp"
#include "latent/regression/design.hpp"

namespace latent::regression {
namespace {

// A short series with gaps (a long one and scattered days), a step and a post-seismic term; the
// "year" is 40 days so that the seasonal columns are identified on 150 days.
Design small_design(bool gaps) {
  std::vector<double> t, y;
  for (int k = 0; k < 150; ++k) {
    if (gaps && ((k >= 30 && k < 41) || k % 17 == 5)) continue;
    t.push_back(50000.0 + k);
    y.push_back(std::sin(0.1 * k));
  }
  TrajectoryModel m;
  m.seasonal = 2;
  m.year_days = 40.0;
  m.steps_mjd = {50070.0};
  m.postseismic = {{50100.5, 20.0, Relaxation::exponential}};
  return build_design(t, y, m);
}

// Dense Cov(X_i, X_l) of the model on n grid days; the non-stationary components start from zero
// at day 0 (any start gives the same residual WV: the residual filters sum to zero).
Eigen::MatrixXd dense_covariance(const process::Model& m, int n) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t c = 0; c < m.size(); ++c) {
    const auto& p = m[c];
    for (int i = 0; i < n; ++i) {
      for (int l = 0; l < n; ++l) {
        if (p.stationary()) {
          S(i, l) += p.autocovariance(std::abs(i - l));
        } else {
          // X_i = Σ_{a=1..i} ΔX_a: Cov = Σ_{a≤i, b≤l} γ_Δ(a − b).
          double s = 0.0;
          for (int a = 1; a <= i; ++a)
            for (int b = 1; b <= l; ++b) s += p.increment_autocovariance(a - b);
          S(i, l) += s;
        }
      }
    }
  }
  return S;
}

Eigen::VectorXd dense_expected_wv(const Design& d, const Eigen::MatrixXd& Sigma, int levels) {
  const auto n = static_cast<Eigen::Index>(d.grid_mjd.size());
  Eigen::VectorXd Z(n);
  for (Eigen::Index i = 0; i < n; ++i) Z(i) = d.observed[static_cast<std::size_t>(i)];
  const Eigen::MatrixXd& X = d.X;
  const Eigen::MatrixXd H = X * (X.transpose() * X).inverse() * X.transpose();
  const Eigen::MatrixXd D = Eigen::MatrixXd(Z.asDiagonal()) - H;
  const Eigen::MatrixXd C = D * Sigma * D;  // covariance of the zero-filled residuals
  Eigen::VectorXd nu(levels);
  for (int j = 1; j <= levels; ++j) {
    const Eigen::Index tau = Eigen::Index{1} << j, m = tau / 2;
    double s = 0.0;
    for (Eigen::Index t = tau - 1; t < n; ++t) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
      for (Eigen::Index i = t - tau + 1; i <= t; ++i) w(i) = (i > t - m ? 1.0 : -1.0) / tau;
      s += w.dot(C * w);
    }
    nu(j - 1) = s / static_cast<double>(n - tau + 1);
  }
  return nu;
}

void expect_match(const Design& d, const std::string& model_text) {
  const auto m = process::Model::parse(model_text);
  const int levels = 6;
  const auto n = d.grid_mjd.size();
  const auto pw = detail::projected_wv(d, levels);
  std::vector<double> g(n);
  m.semivariogram(g);
  const Eigen::VectorXd fast = pw.expected(g);
  const Eigen::VectorXd dense =
      dense_expected_wv(d, dense_covariance(m, static_cast<int>(n)), levels);
  for (int j = 0; j < levels; ++j)
    EXPECT_NEAR(fast(j), dense(j), 1e-10 * std::abs(dense(j))) << model_text << " level " << j + 1;
}

TEST(ProjectedWv, MatchesDenseComputationWithoutGaps) {
  const auto d = small_design(false);
  EXPECT_EQ(d.n_observed, 150u);
  expect_match(d, "WN(0.7)");
  expect_match(d, "WN(0.3)+AR1(0.9,0.2)");
  expect_match(d, "RW(0.05)+WN(1)");
  expect_match(d, "MA1(0.4,1)+QN(0.2)");
}

TEST(ProjectedWv, MatchesDenseComputationWithGaps) {
  const auto d = small_design(true);
  EXPECT_LT(d.n_observed, 150u);
  EXPECT_EQ(d.grid_mjd.size(), 150u);
  expect_match(d, "WN(0.7)");
  expect_match(d, "WN(0.3)+AR1(0.9,0.2)");
  expect_match(d, "RW(0.05)+WN(1)");
  expect_match(d, "ARMA11(0.5,0.3,1)+GM(0.2,2)");
}

TEST(ProjectedWv, ZeroFillingAndProjectionLowerTheWhiteNoiseWv) {
  // Without a design the WV of a white noise is σ²/τ; the projection removes p degrees of freedom
  // and the zeros remove the missing days' share: the expected WV is below σ²/τ at every level.
  const auto d = small_design(true);
  const auto pw = detail::projected_wv(d, 6);
  std::vector<double> g(d.grid_mjd.size(), 1.0);
  g[0] = 0.0;
  const Eigen::VectorXd nu = pw.expected(g);
  for (int j = 1; j <= 6; ++j) {
    EXPECT_GT(nu(j - 1), 0.0);
    EXPECT_LT(nu(j - 1), 1.0 / std::exp2(j));
  }
}

TEST(ToeplitzProduct, MatchesDenseProduct) {
  const int n = 37;
  std::vector<double> g(n);
  for (int k = 0; k < n; ++k) g[k] = std::cos(0.3 * k) / (1.0 + k);
  Eigen::MatrixXd T(n, n);
  for (int i = 0; i < n; ++i)
    for (int l = 0; l < n; ++l) T(i, l) = g[static_cast<std::size_t>(std::abs(i - l))];
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(n, 3);
  const detail::ToeplitzProduct tp(g);
  EXPECT_LT((tp(X) - T * X).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace latent::regression
