#include "latent/statespace/kalman_filter.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/statespace/consistency.hpp"
#include "latent/statespace/rts_smoother.hpp"

namespace ss = latent::statespace;

namespace {

// A 2-state, 2-observation time-invariant model with correlated R, known initial state.
ss::DiscreteModel small_model() {
  ss::DiscreteModel m;
  m.system.Phi.resize(2, 2);
  m.system.Phi << 0.9, 0.2, -0.1, 0.7;
  m.system.Q.resize(2, 2);
  m.system.Q << 0.5, 0.1, 0.1, 0.3;
  m.system.H.resize(2, 2);
  m.system.H << 1.0, 0.0, 0.5, 1.0;
  m.system.R.resize(2, 2);
  m.system.R << 0.4, 0.1, 0.1, 0.6;
  m.x0 = Eigen::Vector2d(0.3, -0.2);
  m.P0.resize(2, 2);
  m.P0 << 2.0, 0.3, 0.3, 1.0;
  return m;
}

Eigen::MatrixXd simulate(const ss::DiscreteModel& m, int T, std::uint64_t seed) {
  latent::Rng rng(seed);
  auto draw = [&](const Eigen::MatrixXd& C) {
    Eigen::VectorXd e(C.rows());
    for (Eigen::Index i = 0; i < e.size(); ++i) e[i] = rng.normal();
    return Eigen::VectorXd(C.llt().matrixL() * e);
  };
  Eigen::VectorXd x = m.x0 + draw(m.P0);
  Eigen::MatrixXd Z(T, m.obs_dim());
  for (int k = 0; k < T; ++k) {
    Z.row(k) = (m.system.H * x + draw(m.system.R)).transpose();
    x = m.system.Phi * x + draw(m.system.Q);
  }
  return Z;
}

// Joint Gaussian of stacked states X = (x_0..x_{T−1}) and observations Z (row-major stack), built
// directly from the model: an independent check of filter likelihood and smoother.
struct Joint {
  Eigen::VectorXd mx, mz;
  Eigen::MatrixXd Sxx, Sxz, Szz;
};

Joint joint(const ss::DiscreteModel& m, int T) {
  const Eigen::Index n = m.state_dim(), p = m.obs_dim();
  std::vector<Eigen::VectorXd> mean(T);
  std::vector<Eigen::MatrixXd> var(T);
  mean[0] = m.x0;
  var[0] = m.P0;
  for (int k = 1; k < T; ++k) {
    mean[k] = m.system.Phi * mean[k - 1];
    var[k] = m.system.Phi * var[k - 1] * m.system.Phi.transpose() + m.system.Q;
  }
  Joint j;
  j.mx.resize(n * T);
  j.Sxx.resize(n * T, n * T);
  for (int a = 0; a < T; ++a) {
    j.mx.segment(n * a, n) = mean[a];
    Eigen::MatrixXd Pw = Eigen::MatrixXd::Identity(n, n);  // Φ^{b−a}
    for (int b = a; b < T; ++b) {
      const Eigen::MatrixXd c = Pw * var[a];  // Cov(x_b, x_a)
      j.Sxx.block(n * b, n * a, n, n) = c;
      j.Sxx.block(n * a, n * b, n, n) = c.transpose();
      Pw = m.system.Phi * Pw;
    }
  }
  Eigen::MatrixXd Hb = Eigen::MatrixXd::Zero(p * T, n * T);
  Eigen::MatrixXd Rb = Eigen::MatrixXd::Zero(p * T, p * T);
  for (int a = 0; a < T; ++a) {
    Hb.block(p * a, n * a, p, n) = m.system.H;
    Rb.block(p * a, p * a, p, p) = m.system.R;
  }
  j.mz = Hb * j.mx;
  j.Sxz = j.Sxx * Hb.transpose();
  j.Szz = Hb * j.Sxx * Hb.transpose() + Rb;
  return j;
}

Eigen::VectorXd stack(const Eigen::MatrixXd& Z) {
  Eigen::VectorXd z(Z.size());
  for (Eigen::Index k = 0; k < Z.rows(); ++k) z.segment(k * Z.cols(), Z.cols()) = Z.row(k);
  return z;
}

double gaussian_logpdf(const Eigen::VectorXd& z, const Eigen::VectorXd& mu,
                       const Eigen::MatrixXd& S) {
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd L = llt.matrixL();
  double logdet = 0;
  for (Eigen::Index i = 0; i < L.rows(); ++i) logdet += 2 * std::log(L(i, i));
  return -0.5 *
         (z.size() * std::log(2 * M_PI) + logdet + llt.matrixL().solve(z - mu).squaredNorm());
}

}  // namespace

// Prediction-error decomposition equals the joint Gaussian density of all observations.
TEST(KalmanFilter, LoglikEqualsJointGaussianDensity) {
  const auto m = small_model();
  const int T = 12;
  const Eigen::MatrixXd Z = simulate(m, T, 7);
  const auto f = ss::kalman_filter(m, Z);
  ASSERT_EQ(f.status, latent::Status::ok);
  const Joint j = joint(m, T);
  // Both sides are sums of ~T·p terms of order 1: 1e-10 is rounding.
  EXPECT_NEAR(f.loglik, gaussian_logpdf(stack(Z), j.mz, j.Szz), 1e-10);
  EXPECT_EQ(f.loglik_steps, T);
  EXPECT_EQ(f.observations, 2 * T);
}

// Filtered and smoothed means/covariances equal Gaussian conditioning of the joint distribution.
TEST(RtsSmoother, EqualsGaussianConditioning) {
  const auto m = small_model();
  const int T = 10;
  const Eigen::MatrixXd Z = simulate(m, T, 11);
  const auto f = ss::kalman_filter(m, Z);
  const auto s = ss::rts_smoother(f);
  ASSERT_EQ(s.status, latent::Status::ok);
  const Joint j = joint(m, T);
  Eigen::LDLT<Eigen::MatrixXd> Szz(j.Szz);
  const Eigen::VectorXd mean = j.mx + j.Sxz * Szz.solve(stack(Z) - j.mz);
  const Eigen::MatrixXd cov = j.Sxx - j.Sxz * Szz.solve(j.Sxz.transpose());
  for (int k = 0; k < T; ++k) {
    EXPECT_LT((s.x[k] - mean.segment(2 * k, 2)).cwiseAbs().maxCoeff(), 1e-10) << k;
    EXPECT_LT((s.P[k] - cov.block(2 * k, 2 * k, 2, 2)).cwiseAbs().maxCoeff(), 1e-10) << k;
    if (k + 1 < T) {  // lag-one covariance Cov(x_{k+1}, x_k | Z)
      EXPECT_LT((s.P_lag[k] - cov.block(2 * (k + 1), 2 * k, 2, 2)).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
  // Last filtered state equals the last smoothed one by definition; check against conditioning.
  EXPECT_LT((f.x_filt[T - 1] - mean.segment(2 * (T - 1), 2)).cwiseAbs().maxCoeff(), 1e-10);
}

// A NaN component is skipped: the likelihood equals the joint density of the observed entries.
TEST(KalmanFilter, MissingComponentsAreSkipped) {
  const auto m = small_model();
  const int T = 8;
  Eigen::MatrixXd Z = simulate(m, T, 5);
  Z(2, 0) = std::nan("");
  Z(5, 1) = std::nan("");
  Z(6, 0) = Z(6, 1) = std::nan("");
  const auto f = ss::kalman_filter(m, Z);
  ASSERT_EQ(f.status, latent::Status::ok);
  const Joint j = joint(m, T);
  const Eigen::VectorXd z = stack(Z);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (!std::isnan(z[i])) keep.push_back(i);
  const auto q = static_cast<Eigen::Index>(keep.size());
  Eigen::VectorXd zo(q), mo(q);
  Eigen::MatrixXd So(q, q);
  for (Eigen::Index a = 0; a < q; ++a) {
    zo[a] = z[keep[a]];
    mo[a] = j.mz[keep[a]];
    for (Eigen::Index b = 0; b < q; ++b) So(a, b) = j.Szz(keep[a], keep[b]);
  }
  EXPECT_NEAR(f.loglik, gaussian_logpdf(zo, mo, So), 1e-10);
  EXPECT_EQ(f.observations, 2 * T - 4);
  EXPECT_EQ(f.loglik_steps, T - 1);
  EXPECT_TRUE(std::isnan(f.nis[6]));
  EXPECT_TRUE(std::isnan(f.innovation[2][0]));
}

// Fixed-size and dynamic filters give the same numbers.
TEST(KalmanFilter, FixedSizeEqualsDynamic) {
  const auto m = small_model();
  const Eigen::MatrixXd Z = simulate(m, 20, 3);
  ss::KalmanFilter<2, 2> a(m.x0, m.P0);
  ss::KalmanFilter<> b(m.x0, m.P0);
  double la = 0, lb = 0;
  for (int k = 0; k < 20; ++k) {
    la += a.update(Z.row(k).transpose(), m.system.H, m.system.R).loglik;
    lb += b.update(Z.row(k).transpose(), m.system.H, m.system.R).loglik;
    a.predict(m.system.Phi, m.system.Q);
    b.predict(m.system.Phi, m.system.Q);
  }
  EXPECT_NEAR(la, lb, 1e-12);
  EXPECT_LT((a.P() - b.P()).cwiseAbs().maxCoeff(), 1e-14);
}

// Scalar filter against hand algebra: p⁺ = p⁻σ_v²/(p⁻ + σ_v²) (MATHS §9: not (1 − k) p with a
// typo).
TEST(KalmanFilter, ScalarUpdateMatchesClosedForm) {
  ss::KalmanFilter<1, 1> kf(Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(4.0));
  const auto info = kf.update(Eigen::Matrix<double, 1, 1>(3.0), Eigen::Matrix<double, 1, 1>(1.0),
                              Eigen::Matrix<double, 1, 1>(2.0));
  EXPECT_NEAR(kf.x()[0], 1.0 + 4.0 / 6.0 * 2.0, 1e-15);
  EXPECT_NEAR(kf.P()(0, 0), 4.0 * 2.0 / 6.0, 1e-15);
  EXPECT_NEAR(info.nis, 4.0 / 6.0, 1e-15);
}

TEST(KalmanFilter, LossOfDefinitenessIsAStatus) {
  auto m = small_model();
  // S = H P Hᵀ + R singular: no noise anywhere (an indefinite R or Q is now rejected on input by
  // DiscreteModel::validate, issue 9).
  m.system.R.setZero();
  m.system.Q.setZero();
  m.P0.setZero();
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(3, 2);
  const auto f = ss::kalman_filter(m, Z);
  EXPECT_EQ(f.status, latent::Status::not_positive_definite);
  EXPECT_FALSE(f.message.empty());
}

TEST(KalmanFilter, RejectsBadShapes) {
  auto m = small_model();
  EXPECT_THROW(ss::kalman_filter(m, Eigen::MatrixXd::Zero(3, 3)), latent::InvalidArgument);
  m.system.Q.resize(3, 3);
  EXPECT_THROW(ss::kalman_filter(m, Eigen::MatrixXd::Zero(3, 2)), latent::InvalidArgument);
}

namespace {
// Local level model: x_{k+1} = x_k + u, z = x + v; state diffuse.
ss::DiscreteModel local_level(double s2v, double s2u) {
  ss::DiscreteModel m;
  m.system.Phi = Eigen::MatrixXd::Ones(1, 1);
  m.system.Q = Eigen::MatrixXd::Constant(1, 1, s2u);
  m.system.H = Eigen::MatrixXd::Ones(1, 1);
  m.system.R = Eigen::MatrixXd::Constant(1, 1, s2v);
  m.P0 = Eigen::MatrixXd::Zero(1, 1);
  m.diffuse = {true};
  return m;
}
}  // namespace

// Exact diffuse: the first observation contributes −½ ln 2π (F_∞ = 1) and fixes x = z_0 with
// variance σ_v²; the rest is the known-initialisation filter from there.
TEST(KalmanFilter, ExactDiffuseLocalLevel) {
  const double s2v = 2.0, s2u = 0.5;
  auto m = local_level(s2v, s2u);
  Eigen::MatrixXd Z(6, 1);
  Z << 1.0, 2.5, 1.7, 3.0, 2.2, 2.9;
  const auto f = ss::kalman_filter(m, Z);
  ASSERT_EQ(f.status, latent::Status::ok);
  EXPECT_EQ(f.diffuse_steps, 1);
  ss::DiscreteModel k = local_level(s2v, s2u);
  k.diffuse.clear();
  k.x0 = Eigen::VectorXd::Constant(1, Z(0, 0));
  k.P0 = Eigen::MatrixXd::Constant(1, 1, s2v + s2u);
  const auto rest = ss::kalman_filter(k, Z.bottomRows(5));
  EXPECT_NEAR(f.loglik, -0.5 * std::log(2 * M_PI) + rest.loglik, 1e-12);
  EXPECT_NEAR(f.P_filt[0](0, 0), s2v, 1e-12);
  // Approximate diffuse with κ → ∞ and the first step skipped tends to the same likelihood minus
  // the −½ ln 2π of the first observation (here κ = 1e10: error O(1/κ)).
  ss::FilterOptions o;
  o.initialisation = ss::Initialisation::approximate_diffuse;
  o.kappa = 1e10;
  const auto a = ss::kalman_filter(m, Z, o);
  EXPECT_NEAR(a.loglik, rest.loglik, 1e-8);
  EXPECT_EQ(a.loglik_steps, 5);
}

// Exact diffuse with two diffuse states (local linear trend) resolves after two observations and
// matches the approximate diffuse limit (κ = 1e8, both likelihoods without the burn-in steps plus
// the diffuse terms −½(ln 2π + ln F_∞)).
TEST(KalmanFilter, ExactDiffuseTwoStatesResolvesAfterTwoSteps) {
  ss::DiscreteModel m;
  m.system.Phi.resize(2, 2);
  m.system.Phi << 1, 1, 0, 1;
  m.system.Q = Eigen::Matrix2d(Eigen::Vector2d(0.3, 0.01).asDiagonal());
  m.system.H = Eigen::RowVector2d(1, 0);
  m.system.R = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.P0 = Eigen::MatrixXd::Zero(2, 2);
  m.diffuse = {true, true};
  Eigen::MatrixXd Z(8, 1);
  Z << 0.5, 1.2, 2.8, 3.1, 4.9, 5.5, 7.2, 7.9;
  const auto f = ss::kalman_filter(m, Z);
  ASSERT_EQ(f.status, latent::Status::ok);
  EXPECT_EQ(f.diffuse_steps, 2);
  ss::FilterOptions o;
  o.initialisation = ss::Initialisation::approximate_diffuse;
  o.kappa = 1e8;
  const auto a = ss::kalman_filter(m, Z, o);
  // Diffuse terms: F_∞ = 1 at step 0; at step 1 the slope direction has F_∞ = 1 as well
  // (P_∞ after step 0 is [[0,0],[0,1]], predicted [[1,1],[1,1]], h P_∞ hᵀ = 1).
  EXPECT_NEAR(f.loglik, a.loglik - std::log(2 * M_PI), 1e-5);  // O(1/κ) differences
  EXPECT_LT((f.x_filt[7] - a.x_filt[7]).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(Consistency, NeesAndBand) {
  Eigen::MatrixXd P(2, 2);
  P << 4, 0, 0, 1;
  EXPECT_NEAR(ss::nees(Eigen::Vector2d(2, 1), Eigen::Vector2d(0, 0), P), 2.0, 1e-15);
  const auto b = ss::average_chi2_band(2, 50);
  // χ²_100 quantiles 74.2219 and 129.5612 (standard tables), divided by 50.
  EXPECT_NEAR(b.lower, 74.2219 / 50, 1e-4);
  EXPECT_NEAR(b.upper, 129.5612 / 50, 1e-4);
}
