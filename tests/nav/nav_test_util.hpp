#pragma once
// Synthetic trajectories and a round-trip driver for the nav tests.
#include <cmath>
#include <functional>
#include <numbers>

#include "latent/nav/attitude.hpp"
#include "latent/nav/emulate.hpp"
#include "latent/nav/mechanisation.hpp"
#include "latent/nav/trajectory.hpp"

namespace latent::nav::testing {

inline constexpr double deg = std::numbers::pi / 180.0;

// Samples `at(t)` (geodetic position and attitude) at `rate_hz` over [0, span_s].
inline Trajectory make_trajectory(double span_s, double rate_hz,
                                  const std::function<std::pair<Geodetic, Euler>(double)>& at) {
  Trajectory tr;
  tr.source = "synthetic";
  const auto n = static_cast<std::size_t>(std::llround(span_s * rate_hz)) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const auto [p, e] = at(t);
    tr.time_s.push_back(t);
    tr.position.push_back(p);
    tr.attitude.push_back(e);
  }
  return tr;
}

// A coordinated level turn (radius 200 m at 20 m/s, bank atan(v²/(R g))) with a slow climb, about
// `origin`.
inline Trajectory turn_trajectory(double span_s, double rate_hz, const Geodetic& origin) {
  const double R = 200, v = 20, rate = v / R;
  const double g = normal_gravity(origin.lat_rad, origin.h_m);
  const double bank = std::atan(v * v / (R * g));
  return make_trajectory(span_s, rate_hz, [=](double t) {
    const Eigen::Vector3d x(R * std::sin(rate * t), R * (1 - std::cos(rate * t)),
                            -5 * std::sin(0.05 * t));
    return std::pair{ned_to_geodetic(x, origin), Euler{bank, 0.0, rate * t}};
  });
}

struct RoundTrip {
  double max_position_m = 0;  // horizontal and vertical together
  double max_attitude_rad = 0;
  double max_velocity_m_s = 0;
};

// Mechanises the emulated IMU (optionally altered by `alter`) from the emulated initial state and
// compares with the emulator's reference states at every epoch.
inline RoundTrip round_trip(const EmulateResult& imu, const MechanisationOptions& options = {}) {
  Mechanisation mech(imu.reference[0], options);
  RoundTrip r;
  for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
    mech.step(imu.increment(i));
    const NavState& s = mech.state();
    const NavState& ref = imu.reference[i];
    r.max_position_m = std::max(r.max_position_m, geodetic_to_ned(s.position, ref.position).norm());
    r.max_velocity_m_s = std::max(r.max_velocity_m_s, (s.v_n - ref.v_n).norm());
    r.max_attitude_rad = std::max(r.max_attitude_rad, rotation_angle_between(s.q_nb, ref.q_nb));
  }
  return r;
}

// Position error against the trajectory's own samples (not the emulator's reference states).
inline double max_position_error_vs_samples(const Trajectory& tr, const EmulateResult& imu) {
  Mechanisation mech(imu.reference[0]);
  double worst = 0;
  for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
    mech.step(imu.increment(i));
    worst = std::max(worst, geodetic_to_ned(mech.state().position, tr.position[i]).norm());
  }
  return worst;
}

}  // namespace latent::nav::testing
