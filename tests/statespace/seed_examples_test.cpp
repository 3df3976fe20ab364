// Seed examples 1–3 (MATHS 5.5): the propagated solutions against closed forms.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "latent/statespace/discretise.hpp"
#include "latent/statespace/kalman_filter.hpp"

namespace ss = latent::statespace;

// (1) Integrated white noise: P_pp = q t³/3, P_pv = q t²/2, P_vv = q t after N exact steps.
TEST(SeedExamples, AccelerometerCovarianceIsIntegratedWhiteNoise) {
  const double q = 1e-8, dt = 0.01;
  Eigen::Matrix2d F;
  F << 0, 1, 0, 0;
  const auto d = ss::discretise(F, Eigen::Vector2d(0, 1), Eigen::MatrixXd::Constant(1, 1, q), dt);
  ss::KalmanFilter<2, 1> kf(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero());
  const int steps = 60000;  // 600 s
  for (int k = 0; k < steps; ++k) kf.predict(d.Phi, d.Q);
  const double t = steps * dt;
  // Exact discretisation: only rounding accumulated over 6e4 steps, relative 1e-9 is generous.
  EXPECT_NEAR(kf.P()(0, 0) / (q * t * t * t / 3), 1.0, 1e-9);
  EXPECT_NEAR(kf.P()(0, 1) / (q * t * t / 2), 1.0, 1e-9);
  EXPECT_NEAR(kf.P()(1, 1) / (q * t), 1.0, 1e-9);
}

// (2) Schuler oscillation: the period of δv zero crossings equals 2π√(R/g) (undamped, exactly
// periodic: the eigenvalues of F are 0 and ±i√(g/R)).
TEST(SeedExamples, InsErrorOscillatesWithSchulerPeriod) {
  const double g = 9.80665, R = 6.371e6, dt = 1.0;
  Eigen::Matrix3d F;
  F << 0, 1, 0, 0, 0, -g, 0, 1 / R, 0;
  const auto d = ss::discretise(F, Eigen::MatrixXd::Identity(3, 3), Eigen::Matrix3d::Zero(), dt);
  Eigen::Vector3d x(0, 0.1, 0);
  double last = x[1], first_cross = -1, last_cross = -1;
  int crossings = 0;
  for (int k = 1; k <= 6 * 3600; ++k) {
    x = d.Phi * x;
    if ((last > 0) != (x[1] > 0)) {
      last_cross = (k - 1 + last / (last - x[1])) * dt;  // linear interpolation of the crossing
      if (crossings++ == 0) first_cross = last_cross;
    }
    last = x[1];
  }
  ASSERT_GE(crossings, 8);  // 6 h ≈ 4.3 periods ≈ 8 crossings
  const double period = 2 * (last_cross - first_cross) / (crossings - 1);
  const double schuler = 2 * std::numbers::pi * std::sqrt(R / g);
  EXPECT_NEAR(schuler / 60, 84.4, 0.05);  // MATHS 5.5 "≈ 84.4 min"
  // Linear interpolation of a sine sampled at 1 s with period 5064 s: error ≲ (Δt/T)²·T ≈ 2e-4 s
  // per crossing; 0.01 s is a safe bound on the averaged period.
  EXPECT_NEAR(period, schuler, 0.01);
  // Position error: δp(t) = δv₀ sin(ω_s t)/ω_s for the velocity start, so its amplitude is
  // δv₀/ω_s ≈ 80.6 m; after an integer number of periods it returns to 0.
  Eigen::Vector3d y(0, 0.1, 0);
  const auto dp =
      ss::discretise(F, Eigen::MatrixXd::Identity(3, 3), Eigen::Matrix3d::Zero(), schuler);
  y = dp.Phi * y;
  EXPECT_NEAR(y[0], 0.0, 1e-6);
  EXPECT_NEAR(y[1], 0.1, 1e-9);
}

// (3a) Random bias: δp = ε_b t²/2, so Var(δp) = σ_b² t⁴/4 (no white noise).
TEST(SeedExamples, RandomBiasPositionVariance) {
  const double sb2 = 1e-4, dt = 0.1;
  Eigen::Matrix3d F;
  F << 0, 1, 0, 0, 0, 1, 0, 0, 0;
  const auto d = ss::discretise(F, Eigen::Vector3d(0, 1, 0), Eigen::MatrixXd::Zero(1, 1), dt);
  ss::KalmanFilter<3, 1> kf(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, sb2).asDiagonal());
  for (int k = 0; k < 1000; ++k) kf.predict(d.Phi, d.Q);
  const double t = 100.0;
  EXPECT_NEAR(kf.P()(0, 0) / (sb2 * t * t * t * t / 4), 1.0, 1e-10);
  EXPECT_NEAR(kf.P()(1, 1) / (sb2 * t * t), 1.0, 1e-10);
}

// (3b) Bias + AR1 (MATHS 5.5 F and G): with a stationary start the AR1 state keeps its variance
// σ²_gm and the velocity error from it has Var(∫₀ᵗ ε_ar) = 2σ²_gm (βt − 1 + e^{−βt})/β².
TEST(SeedExamples, BiasPlusAr1Variances) {
  const double beta = 0.05, s2gm = 4e-6, sb2 = 1e-6, dt = 0.5;
  Eigen::Matrix4d F;
  F << 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, -beta;
  Eigen::Matrix<double, 4, 2> G;
  G << 0, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix2d Qc = Eigen::Vector2d(0.0, 2 * beta * s2gm).asDiagonal();  // MATHS 1.3
  const auto d = ss::discretise(F, G, Qc, dt);
  ss::KalmanFilter<4, 1> kf(Eigen::Vector4d::Zero(), Eigen::Vector4d(0, 0, sb2, s2gm).asDiagonal());
  const int steps = 400;
  for (int k = 0; k < steps; ++k) kf.predict(d.Phi, d.Q);
  const double t = steps * dt, bt = beta * t;
  EXPECT_NEAR(kf.P()(3, 3) / s2gm, 1.0, 1e-10);
  const double var_v = sb2 * t * t + 2 * s2gm * (bt - 1 + std::exp(-bt)) / (beta * beta);
  EXPECT_NEAR(kf.P()(1, 1) / var_v, 1.0, 1e-9);
  // The GM block discretises to φ = e^{−βΔt}, Var(w) = σ²_gm(1 − e^{−2βΔt}) (MATHS 1.3).
  EXPECT_NEAR(d.Phi(3, 3), std::exp(-beta * dt), 1e-15);
  EXPECT_NEAR(d.Q(3, 3), s2gm * (1 - std::exp(-2 * beta * dt)), 1e-18);
}
