// Emulation and mechanisation on synthetic trajectories (no ../shared needed): the emulated
// signals against their closed forms, and the noise-free round trip.
#include <cmath>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "nav_test_util.hpp"

namespace latent::nav {
namespace {

using testing::deg;

const Geodetic origin{46.56906655 * deg, 6.54108161 * deg, 517.891};

Trajectory static_trajectory(double span_s, double rate_hz, double yaw_rad = 30 * deg) {
  return testing::make_trajectory(span_s, rate_hz, [=](double) {
    return std::pair{origin, Euler{0.0, 0.0, yaw_rad}};
  });
}

TEST(NavEmulate, StaticSignalsAreEarthRateAndGravityReaction) {
  const Euler att{2 * deg, -3 * deg, 30 * deg};
  const Trajectory tr = testing::make_trajectory(10, 100, [&](double) {
    return std::pair{origin, att};
  });
  const EmulateResult imu = emulate(tr);
  ASSERT_EQ(imu.samples(), 1000u);
  const Eigen::Matrix3d C_bn = C_nb_from_euler(att).transpose();
  const Eigen::Vector3d w = C_bn * omega_ie_n(origin.lat_rad);
  const Eigen::Vector3d f = -(C_bn * gravity_n(origin));
  for (std::size_t i = 1; i <= imu.samples(); ++i) {
    // Exact in theory; round-off: the rotation vector of a quaternion whose parts are O(1) is
    // resolved to ~2 ulp(1) = 4.4e-16 rad, i.e. 4.4e-14 rad/s at Δt = 0.01 s.
    ASSERT_LT((imu.gyro_rad_s[i] - w).norm(), 5e-14) << i;
    ASSERT_LT((imu.accel_m_s2[i] - f).norm(), 1e-11) << i;
  }
}

TEST(NavEmulate, StaticRoundTripOverTenMinutes) {
  const EmulateResult imu = emulate(static_trajectory(600, 100));
  const testing::RoundTrip r = testing::round_trip(imu);
  // Round-off only (the spline of a constant is the constant): 60000 steps of 1e-16 relative
  // errors on 6.4e6 m radii, amplified at most ×3 by the vertical channel over 600 s; the
  // attitude gains at most ~1 ulp(1) = 2.2e-16 rad per step: 60000 steps, 1.3e-11 rad.
  EXPECT_LT(r.max_position_m, 1e-6);
  EXPECT_LT(r.max_attitude_rad, 2e-11);
}

TEST(NavEmulate, ConstantNorthVelocitySeesCoriolisAndTransportRate) {
  const double v = 20.0;
  const double rn = meridian_radius(origin.lat_rad) + origin.h_m;
  const Trajectory tr = testing::make_trajectory(60, 100, [&](double t) {
    return std::pair{Geodetic{origin.lat_rad + v * t / rn, origin.lon_rad, origin.h_m},
                     Euler{0.0, 0.0, 0.0}};
  });
  const EmulateResult imu = emulate(tr);
  // Level, heading north: body = NED. f^n = v̇ − g + (2ω_ie + ω_en) × v, ω_ib^b = ω_ie + ω_en.
  for (std::size_t i = 10; i < imu.samples(); i += 500) {
    const NavState& s = imu.reference[i];
    const Eigen::Vector3d vn(v, 0, 0);
    const Eigen::Vector3d w = omega_ie_n(s.position.lat_rad) + omega_en_n(s.position, vn);
    const Eigen::Vector3d f =
        -gravity_n(s.position) +
        (omega_ie_n(s.position.lat_rad) * 2 + omega_en_n(s.position, vn)).cross(vn);
    // v_N changes with R_N along the run: v̇ = v·Ṙ_N/R_N ≈ 6e-7 m/s². And the latitude is held
    // to ulp(0.81 rad) = 1.1e-16 rad = 7e-10 m: its second differences over Δt² = 1e-4 s² give
    // accelerations of a few 7e-6 m/s² (round-off of the trajectory itself): 3e-5.
    EXPECT_LT((imu.accel_m_s2[i] - f).norm(), 3e-5) << i;
    EXPECT_LT((imu.gyro_rad_s[i] - w).norm(), 1e-11) << i;
  }
  const testing::RoundTrip r = testing::round_trip(imu);
  EXPECT_LT(r.max_position_m, 1e-6);
  EXPECT_LT(r.max_velocity_m_s, 1e-9);
  EXPECT_LT(r.max_attitude_rad, 2e-12);  // 6000 steps of ≤ 2.2e-16 rad
}

// The coordinated turn of nav_test_util.hpp.
Trajectory turn(double span_s, double rate_hz) {
  return testing::turn_trajectory(span_s, rate_hz, origin);
}

TEST(NavEmulate, CoordinatedTurnSignalsArePhysical) {
  const EmulateResult imu = emulate(turn(120, 100));
  for (std::size_t i = 100; i + 100 < imu.samples(); i += 97) {
    // |ω_ib^b| = turn rate 0.1 rad/s, give or take Earth rate (7.3e-5), transport rate (3e-6)
    // and the climb's pitch-free path (the attitude does not follow the 0.25 m/s climb): 1e-4.
    EXPECT_NEAR(imu.gyro_rad_s[i].norm(), 0.1, 1e-4) << i;
    // Coordinated: no lateral specific force, give or take Coriolis 2Ω·v ≈ 2.9e-3 m/s² and the
    // climb's vertical acceleration (≤ 5·0.05² = 0.0125 m/s²) projected by the 11.5° bank
    // (≤ 2.5e-3): 6e-3.
    EXPECT_LT(std::abs(imu.accel_m_s2[i].y()), 6e-3) << i;
  }
}

TEST(NavEmulate, CoordinatedTurnRoundTripAtTrajectoryAndOtherRates) {
  const Trajectory tr = turn(120, 100);
  for (double rate : {0.0, 200.0, 50.0, 137.0}) {
    SCOPED_TRACE(rate);
    const EmulateResult imu = emulate(tr, {.imu_rate_hz = rate});
    const testing::RoundTrip r = testing::round_trip(imu);
    // Against the emulator's reference states: round-off (velocity and attitude are inverted
    // exactly; the position is the same trapezoid on both sides).
    EXPECT_LT(r.max_position_m, 1e-6);
    EXPECT_LT(r.max_velocity_m_s, 1e-8);
    EXPECT_LT(r.max_attitude_rad, 1e-11);
    // Against the interpolated trajectory: the first interval's trapezoid term Δt²/12·|s̈(t₁)|
    // of emulate.hpp; s̈ is the centripetal 2 m/s² here: 1.7e-5 m at 100 Hz, 6.7e-5 m at 50 Hz
    // (the other rates resample the trajectory at their epochs first).
    EXPECT_LT(imu.position_offset_m, 1e-4);
  }
}

TEST(NavEmulate, PositionOffsetIsTheFirstIntervalsTrapezoidTerm) {
  // A path that starts at rest with an acceleration growing from zero (north t³/6 m, east
  // 50 sin(0.2 t) m: s̈ = [t, −2 sin(0.2 t)] m/s², up to 20 m/s² at 20 s), so that the first
  // interval's s̈(t₁) ≈ 0.01 m/s² is far below max|s̈|: only that interval's trapezoid term
  // Δt²/12·s̈(t₁) should remain (emulate.hpp), not the Δt²/12·max|s̈| a trapezoid rule gives.
  const Trajectory tr = testing::make_trajectory(20, 100, [=](double t) {
    const Eigen::Vector3d x(t * t * t / 6, 50 * std::sin(0.2 * t), 0.0);
    return std::pair{ned_to_geodetic(x, origin), Euler{0.1, 0.05, 0.2 * t}};
  });
  const EmulateResult imu = emulate(tr);
  const TrajectoryInterpolant interp(tr);
  double max_acc = 0;
  for (double t : tr.time_s)
    max_acc = std::max(max_acc, interp.position_second_derivative_m_s2(t).norm());
  const double dt2_12 = 0.01 * 0.01 / 12;
  const double first = dt2_12 * interp.position_second_derivative_m_s2(tr.time_s[1]).norm();
  std::printf("offset %.3e m, first-interval term %.3e m, trapezoid bound %.3e m\n",
              imu.position_offset_m, first, dt2_12 * max_acc);
  ASSERT_LT(first, 0.5 * dt2_12 * max_acc);  // the construction separates the two claims
  // Equal up to round-off: the latitude's ulp is 7e-10 m, and each parity of the two-step rule
  // keeps its own round-off, a random walk over 1000 steps: ~2e-8 m. The trapezoid bound is
  // 2000 times larger, so this separates the schemes.
  EXPECT_NEAR(imu.position_offset_m, first, 1e-3 * first + 2e-8);
  EXPECT_LE(testing::max_position_error_vs_samples(tr, imu), first * 1.001 + 2e-8);
}

TEST(NavEmulate, BadInputIsRefused) {
  Trajectory tr = turn(1, 100);
  EXPECT_THROW(emulate(tr, {.imu_rate_hz = -1}), InvalidArgument);
  EXPECT_THROW(emulate(tr, {.imu_rate_hz = 1}), InvalidArgument);  // 2 epochs over 1 s
  Trajectory two = tr;
  two.time_s.resize(2);
  two.position.resize(2);
  two.attitude.resize(2);
  EXPECT_THROW(emulate(two), InvalidArgument);
  Trajectory back = tr;
  back.time_s[5] = back.time_s[4];
  EXPECT_THROW(emulate(back), InvalidArgument);
  Trajectory up = tr;
  up.attitude[3].pitch_rad = std::numbers::pi / 2;
  EXPECT_THROW(emulate(up), InvalidArgument);
}

TEST(NavMechanisation, RefusesBadIncrements) {
  Mechanisation m(NavState{});
  EXPECT_THROW(m.step({0.0, {}, {}}), InvalidArgument);
  EXPECT_THROW(m.step({std::nan(""), {}, {}}), InvalidArgument);
  EXPECT_THROW(m.step({0.01, Eigen::Vector3d(INFINITY, 0, 0), {}}), InvalidArgument);
}

}  // namespace
}  // namespace latent::nav
