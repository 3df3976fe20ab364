// Physics of the free inertial errors (no GNSS), from a static, level IMU emulated at 46.5° N:
// the Schuler oscillation of an initial north velocity error and the error growth of a gyro bias.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "nav_test_util.hpp"

namespace latent::nav {
namespace {

using testing::deg;

const Geodetic site{46.56906655 * deg, 6.54108161 * deg, 517.891};

EmulateResult static_imu(double span_s, double rate_hz) {
  return emulate(testing::make_trajectory(span_s, rate_hz, [](double) {
    return std::pair{site, Euler{0.0, 0.0, 0.0}};
  }));
}

// North position error [m] of a static run with an initial error, every step.
std::vector<double> north_errors(const EmulateResult& imu, const NavState& start,
                                 const Eigen::Vector3d& gyro_bias_rad_s = Eigen::Vector3d::Zero(),
                                 int axis = 0) {
  Mechanisation mech(start, {.hold_vertical = true});
  std::vector<double> e(imu.time_s.size(), 0.0);
  for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
    ImuIncrement inc = imu.increment(i);
    inc.dtheta_b += gyro_bias_rad_s * inc.dt_s;
    mech.step(inc);
    e[i] = geodetic_to_ned(mech.state().position, site)[axis];
  }
  return e;
}

TEST(NavInertialErrors, InitialNorthVelocityErrorOscillatesWithTheSchulerPeriod) {
  const double rate = 10, span = 10500;  // two Schuler periods at 10 Hz
  const EmulateResult imu = static_imu(span, rate);
  NavState start = imu.reference[0];
  const double dv = 0.1;
  start.v_n.x() += dv;
  const std::vector<double> e = north_errors(imu, start);
  // Downward zero crossings after the start (the error starts at 0 going up), interpolated.
  std::vector<double> crossings;
  for (std::size_t i = 2; i < e.size(); ++i)
    if (e[i - 1] > 0 && e[i] <= 0)
      crossings.push_back(imu.time_s[i - 1] +
                          (imu.time_s[i] - imu.time_s[i - 1]) * e[i - 1] / (e[i - 1] - e[i]));
  ASSERT_GE(crossings.size(), 2u);
  const double period = crossings[1] - crossings[0];
  // Theory (error equations of the NED mechanisation, horizontal channels with the vertical
  // held): the north channel's Schuler frequency is ω_N² = g/(R_N + h), the east one's
  // g/(R_E + h); Earth rate couples them (Foucault), shifting the frequency to
  // √(ω² + (Ω sin φ)²), and couples the tilts to the azimuth error, which moves it by terms of
  // relative order (Ω/ω_s)² ≈ 3.5e-3 (not modelled here). The period therefore lies within
  // [2π/√(g/(R_N+h) + (Ω sin φ)²), 2π/√(g/(R_E+h))] widened by ½(Ω/ω_s)² on each side:
  // 5050.5 s … 5081 s, i.e. 84.2–84.7 min (the textbook 84.4 min). Reading it from zero
  // crossings interpolated at 10 Hz adds < 0.01 s. A 1 % error in g or R moves it by 25 s.
  const double g = normal_gravity(site.lat_rad, site.h_m);
  const double wz = wgs84::omega_ie_rad_s * std::sin(site.lat_rad);
  const double t_lo =
      2 * std::numbers::pi / std::sqrt(g / (meridian_radius(site.lat_rad) + site.h_m) + wz * wz);
  const double t_hi =
      2 * std::numbers::pi / std::sqrt(g / (transverse_radius(site.lat_rad) + site.h_m));
  const double coupling =
      0.5 * std::pow(wgs84::omega_ie_rad_s / std::sqrt(g / transverse_radius(site.lat_rad)), 2);
  std::printf("Schuler period %.2f s = %.3f min (theory %.2f … %.2f s, ±%.2f s coupling)\n", period,
              period / 60, t_lo, t_hi, coupling * t_hi);
  EXPECT_GT(period, t_lo * (1 - coupling) - 0.01);
  EXPECT_LT(period, t_hi * (1 + coupling) + 0.01);
  EXPECT_NEAR(period / 60, 84.4, 0.1);
  // Amplitude δv/ω_s ≈ 80.8 m, reduced by the Foucault factor |cos(Ω sin φ·t)| ≥ cos(0.07) at
  // the first peak (t ≈ T/4) and by the channel coupling: within 3 %.
  const double amp = *std::max_element(e.begin(), e.begin() + static_cast<long>(e.size() / 4));
  const double w_s = 2 * std::numbers::pi / (0.5 * (t_lo + t_hi));
  EXPECT_NEAR(amp, dv / w_s, 0.03 * dv / w_s);
}

TEST(NavInertialErrors, NorthGyroBiasGrowsTheEastErrorAsTheSchulerLoopPredicts) {
  const double rate = 10, span = 300;
  const EmulateResult imu = static_imu(span, rate);
  const double b = 1e-5;  // rad/s (≈ 2°/h) on the body x axis, level and heading north
  const std::vector<double> east = north_errors(imu, imu.reference[0], Eigen::Vector3d(b, 0, 0), 1);
  // A positive x rate makes the computed attitude roll right by ψ ≈ b·t, so gravity leaks into
  // east: δv̇_E = g ψ, and the transport rate feeds back ψ̇ = b − δv_E/R. Hence
  // δE(t) = R b (t − sin(ω_s t)/ω_s) ≈ g b t³/6 for t ≪ 1/ω_s (441 m at 300 s).
  const double g = normal_gravity(site.lat_rad, site.h_m);
  const double R = transverse_radius(site.lat_rad) + site.h_m;
  const double w_s = std::sqrt(g / R);
  for (double t : {60.0, 120.0, 300.0}) {
    SCOPED_TRACE(t);
    const auto i = static_cast<std::size_t>(std::llround(t * rate));
    const double expected = R * b * (t - std::sin(w_s * t) / w_s);
    // Neglected: the Earth-rate couplings of the tilt (Ω t ≤ 0.022 at 300 s, entering the east
    // error at second order, ≤ (Ω t)² ≈ 5e-4 relative) and the first-order gyro-bias terms
    // through Ω × ψ (b·Ω·t³ ≪ g·b·t³): 1 % covers them with margin, and a wrong sign, a missing
    // transport-rate feedback (8 % at 300 s: (ω_s t)²/20) or a wrong g would fail it.
    EXPECT_NEAR(east[i], expected, 0.01 * expected);
  }
}

}  // namespace
}  // namespace latent::nav
