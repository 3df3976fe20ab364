// Seed example (1), MATHS 5.5: a 1-D accelerometer in space, x = [δp, δv], F = [[0,1],[0,0]], the
// accelerometer white noise ε_a (noise density σ_a/√f) drives δv. Covariance growth is that of
// integrated white noise: P_pp = q t³/3, P_pv = q t²/2, P_vv = q t.
#include <cmath>

#include <fmt/format.h>

#include "latent/statespace/discretise.hpp"
#include "latent/statespace/kalman_filter.hpp"

int main() {
  namespace ss = latent::statespace;
  const double f_hz = 100.0;                  // accelerometer rate
  const double sigma_a = 1e-3;                // per-sample white-noise standard deviation [m/s²]
  const double q = sigma_a * sigma_a / f_hz;  // PSD [m²/s⁴/Hz] (MATHS 1.3: WN → q = σ²/f)
  Eigen::Matrix2d F;
  F << 0, 1, 0, 0;
  const Eigen::Vector2d G(0, 1);
  const auto d = ss::discretise(F, G, Eigen::MatrixXd::Constant(1, 1, q), 1.0 / f_hz);
  ss::KalmanFilter<2, 1> kf(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero());
  const Eigen::Matrix2d Phi = d.Phi, Q = d.Q;
  fmt::print("1-D accelerometer in space: sigma_a = {} m/s^2 per sample at {} Hz (q = {:.3e})\n",
             sigma_a, f_hz, q);
  fmt::print("{:>8} {:>14} {:>14} {:>14} {:>14}\n", "t [s]", "sd(dp) KF", "sd(dp) closed",
             "sd(dv) KF", "sd(dv) closed");
  int k = 0;
  for (double t_print : {1.0, 10.0, 60.0, 600.0, 3600.0}) {
    for (; k < static_cast<int>(std::lround(t_print * f_hz)); ++k) kf.predict(Phi, Q);
    const double t = k / f_hz;
    fmt::print("{:8.0f} {:14.6e} {:14.6e} {:14.6e} {:14.6e}\n", t, std::sqrt(kf.P()(0, 0)),
               std::sqrt(q * t * t * t / 3), std::sqrt(kf.P()(1, 1)), std::sqrt(q * t));
  }
  return 0;
}
