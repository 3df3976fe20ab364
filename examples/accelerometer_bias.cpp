// Seed example (3), MATHS 5.5: the 1-D accelerometer with a random-constant bias ε_b,
// x = [δp, δv, ε_b], F = [[0,1,0],[0,0,1],[0,0,0]], P₀(ε_b) = σ_b²; then bias + AR1 (4 states,
// x = [δp, δv, ε_b, ε_ar], F = [[0,1,0,0],[0,0,1,1],[0,0,0,0],[0,0,0,−β]],
// G = [[0,0],[1,0],[0,0],[0,1]]). With a position fix every second the filter estimates the bias.
#include <cmath>

#include <fmt/format.h>

#include "latent/core/random.hpp"
#include "latent/statespace/discretise.hpp"
#include "latent/statespace/kalman_filter.hpp"

int main() {
  namespace ss = latent::statespace;
  const double sigma_b = 0.01;                     // bias standard deviation [m/s²]
  const double q_a = 1e-6;                         // accelerometer white-noise PSD [m²/s⁴/Hz]
  const double beta = 1.0 / 60, sigma_gm = 0.002;  // AR1/GM: T_c = 60 s, σ_gm [m/s²]
  const double dt = 0.1;

  // Random bias only: δp error grows like σ_b t²/2 without aiding.
  Eigen::Matrix3d F3;
  F3 << 0, 1, 0, 0, 0, 1, 0, 0, 0;
  const auto d3 =
      ss::discretise(F3, Eigen::Vector3d(0, 1, 0), Eigen::MatrixXd::Constant(1, 1, q_a), dt);
  ss::KalmanFilter<3, 1> kf3(Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(0, 0, sigma_b * sigma_b).asDiagonal());
  fmt::print("random bias (3 states), free inertial:\n{:>8} {:>14} {:>14}\n", "t [s]", "sd(dp) KF",
             "sigma_b t^2/2");
  for (int k = 1; k <= 600; ++k) {
    kf3.predict(d3.Phi, d3.Q);
    if (k % 100 == 0) {
      const double t = k * dt;
      fmt::print("{:8.0f} {:14.6e} {:14.6e}\n", t, std::sqrt(kf3.P()(0, 0)), sigma_b * t * t / 2);
    }
  }

  // Bias + AR1 with 1 Hz position fixes (σ = 0.5 m) on a simulated truth.
  Eigen::Matrix4d F;
  F << 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, -beta;
  Eigen::Matrix<double, 4, 2> G;
  G << 0, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix2d Qc = Eigen::Vector2d(q_a, 2 * beta * sigma_gm * sigma_gm).asDiagonal();
  const auto d = ss::discretise(F, G, Qc, dt);
  const Eigen::Matrix4d Phi = d.Phi, Q = d.Q;
  const Eigen::Matrix4d P0 =
      Eigen::Vector4d(0, 0, sigma_b * sigma_b, sigma_gm * sigma_gm).asDiagonal();
  latent::Rng rng(2024);
  const Eigen::Matrix4d LQ = Q.llt().matrixL();
  Eigen::Vector4d truth(0, 0, sigma_b * rng.normal(), sigma_gm * rng.normal());
  ss::KalmanFilter<4, 1> kf(Eigen::Vector4d::Zero(), P0);
  const Eigen::RowVector4d H(1, 0, 0, 0);
  const double r = 0.25;
  fmt::print("\nbias + AR1 (4 states) with 1 Hz position fixes:\n{:>8} {:>12} {:>12} {:>12}\n",
             "t [s]", "bias true", "bias est", "sd(bias)");
  for (int k = 1; k <= 3000; ++k) {
    Eigen::Vector4d e;
    for (int i = 0; i < 4; ++i) e[i] = rng.normal();
    truth = Phi * truth + LQ * e;
    kf.predict(Phi, Q);
    if (k % 10 == 0) {
      const double z = truth[0] + std::sqrt(r) * rng.normal();
      kf.update(Eigen::Matrix<double, 1, 1>(z), H, Eigen::Matrix<double, 1, 1>(r));
    }
    if (k % 500 == 0)
      fmt::print("{:8.0f} {:12.5f} {:12.5f} {:12.5f}\n", k * dt, truth[2], kf.x()[2],
                 std::sqrt(kf.P()(2, 2)));
  }
  return 0;
}
