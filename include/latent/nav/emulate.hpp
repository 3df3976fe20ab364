#pragma once
// Noise-free IMU signals along a reference trajectory (docs/navigation.md "Emulation"), on WGS-84
// with Earth rotation, transport rate and normal gravity.
//
// The trajectory is interpolated by natural cubic splines (TrajectoryInterpolant); the velocity at
// each IMU epoch is the spline's derivative, the attitude the sample (or the interpolated Euler
// angles between samples). The increments of each interval are the ones that make one step of
// Mechanisation go exactly from the state at the interval's start to the state at its end: the
// exact inverse of the scheme in mechanisation.hpp. Mechanising them therefore reproduces the
// velocity and attitude to round-off. The position rule of the mechanisation is exact between the
// knots of a C² cubic spline, so the positions are reproduced too, except for the first interval,
// which has no history and is trapezoidal: its error e₁ = Δt²/12·s̈(t₁) (s̈(t₀) = 0 for a natural
// spline) stays on every other epoch (the two-step rule maps e_{k+1} = e_{k−1}), and nothing
// accumulates. At another IMU rate the trajectory is resampled at the IMU epochs (positions and
// Euler angles from its splines) and splined again through them, so the same holds at the IMU
// epochs.

#include <vector>

#include <Eigen/Core>

#include "latent/nav/mechanisation.hpp"
#include "latent/nav/trajectory.hpp"

namespace latent::nav {

struct EmulateOptions {
  // IMU output rate [Hz]; 0 = one sample per trajectory interval (the trajectory's own epochs).
  // Otherwise epochs t_0 + i/rate up to the trajectory's end, the trajectory resampled there.
  double imu_rate_hz = 0.0;
};

struct EmulateResult {
  // Sample i covers the interval (time_s[i−1], time_s[i]] (i ≥ 1) and holds its mean angular
  // rate ω_ib^b [rad/s] and mean specific force f^b [m/s²]: increment = rate·Δt.
  // time_s[0] is the start epoch; samples start at index 1 (gyro_rad_s[0] is unused, zero).
  std::vector<double> time_s;
  std::vector<Eigen::Vector3d> gyro_rad_s;
  std::vector<Eigen::Vector3d> accel_m_s2;
  // The state a mechanisation follows at every IMU epoch (reference[0] is its initial state).
  std::vector<NavState> reference;
  // max over epochs of |reference position − interpolant position| [m]: the round-trip position
  // error above, evaluated.
  double position_offset_m = 0.0;

  std::size_t samples() const { return time_s.empty() ? 0 : time_s.size() - 1; }
  ImuIncrement increment(std::size_t i) const {  // i ≥ 1
    const double dt = time_s[i] - time_s[i - 1];
    return {dt, gyro_rad_s[i] * dt, accel_m_s2[i] * dt};
  }
};

// Throws InvalidArgument for an invalid trajectory (validate_trajectory's checks) or a rate that
// is not finite ≥ 0 or gives fewer than min_trajectory_epochs epochs.
EmulateResult emulate(const Trajectory& trajectory, const EmulateOptions& options = {});

}  // namespace latent::nav
