// Seed example (2), MATHS 5.5: a 1-axis INS on Earth, x = [δp, δv, φ] with
// F = [[0,1,0],[0,0,−g],[0,1/R,0]] and inputs (ε_a, ε_g). An initial velocity error makes the
// error oscillate with the Schuler period 2π√(R/g) ≈ 84.4 min; the accelerometer and gyro noise
// make the covariance grow around that oscillation.
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "latent/statespace/discretise.hpp"
#include "latent/statespace/kalman_filter.hpp"

int main() {
  namespace ss = latent::statespace;
  const double g = 9.80665, R = 6.371e6;  // standard gravity [m/s²], mean Earth radius [m]
  const double dt = 1.0;
  Eigen::Matrix3d F;
  F << 0, 1, 0, 0, 0, -g, 0, 1 / R, 0;
  Eigen::Matrix<double, 3, 2> G;
  G << 0, 0, 1, 0, 0, 1;
  // Noise densities: accelerometer 1e-4 m/s²/√Hz, gyro 1e-6 rad/s/√Hz (a navigation-grade unit).
  const Eigen::Matrix2d Qc = Eigen::Vector2d(1e-8, 1e-12).asDiagonal();
  const auto d = ss::discretise(F, G, Qc, dt);
  const Eigen::Matrix3d Phi = d.Phi, Q = d.Q;
  ss::KalmanFilter<3, 1> kf(Eigen::Vector3d(0, 0.1, 0), Eigen::Matrix3d::Zero());  // δv₀ = 0.1 m/s
  const double period = 2 * std::numbers::pi * std::sqrt(R / g);
  fmt::print("1-axis INS: Schuler period 2*pi*sqrt(R/g) = {:.1f} s = {:.2f} min\n", period,
             period / 60);
  fmt::print("{:>8} {:>12} {:>12} {:>12} {:>12}\n", "t [min]", "dp [m]", "dv [m/s]", "phi [urad]",
             "sd(dp) [m]");
  double last_v = kf.x()[1], last_cross = -1;
  int crossings = 0;
  double first_cross = 0;
  for (int k = 1; k <= 4 * 3600; ++k) {
    kf.predict(Phi, Q);
    const double v = kf.x()[1];
    if ((last_v > 0) != (v > 0)) {  // zero crossing of δv, interpolated
      last_cross = (k - 1 + last_v / (last_v - v)) * dt;
      if (crossings++ == 0) first_cross = last_cross;
    }
    last_v = v;
    if (k % 600 == 0)
      fmt::print("{:8.0f} {:12.3f} {:12.5f} {:12.4f} {:12.3f}\n", k * dt / 60, kf.x()[0], kf.x()[1],
                 kf.x()[2] * 1e6, std::sqrt(kf.P()(0, 0)));
  }
  const double measured = 2 * (last_cross - first_cross) / (crossings - 1);
  fmt::print("period from {} zero crossings of dv: {:.1f} s = {:.2f} min\n", crossings, measured,
             measured / 60);
  return 0;
}
