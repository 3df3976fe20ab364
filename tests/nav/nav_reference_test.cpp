// The round trip of issue 13 on every trajectory of ../shared/data/trajectories/smac_navigation:
// emulate the noise-free IMU, mechanise it without GNSS, compare with the trajectory's samples.
// Also: the NED files are the tangent-plane form of the ellipsoidal ones about the course origin.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "nav_test_util.hpp"
#include "testing/shared_data.hpp"

namespace latent::nav {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> trajectory_files(const fs::path& shared) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(shared / "trajectories" / "smac_navigation"))
    if (e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(NavReference, RoundTripReproducesEveryCourseTrajectory) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto files = trajectory_files(shared);
  ASSERT_EQ(files.size(), 11u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    const auto t0 = std::chrono::steady_clock::now();
    const Trajectory tr = read_trajectory(f);
    const auto t1 = std::chrono::steady_clock::now();
    const EmulateResult imu = emulate(tr);
    const auto t2 = std::chrono::steady_clock::now();
    Mechanisation mech(imu.reference[0]);
    double pos = 0, att = 0, euler = 0, pos_ref = 0;
    for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
      mech.step(imu.increment(i));
      const NavState& s = mech.state();
      pos = std::max(pos, geodetic_to_ned(s.position, tr.position[i]).norm());
      pos_ref = std::max(pos_ref, geodetic_to_ned(s.position, imu.reference[i].position).norm());
      att = std::max(att, rotation_angle_between(s.q_nb, q_nb_from_euler(tr.attitude[i])));
      const Euler e = euler_from_C_nb(s.q_nb.toRotationMatrix());
      euler = std::max({euler, std::abs(wrap_pi(e.roll_rad - tr.attitude[i].roll_rad)),
                        std::abs(wrap_pi(e.pitch_rad - tr.attitude[i].pitch_rad)),
                        std::abs(wrap_pi(e.yaw_rad - tr.attitude[i].yaw_rad))});
    }
    const auto t3 = std::chrono::steady_clock::now();
    const auto ms = [](auto a, auto b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    std::printf(
        "%-32s %6zu epochs: position %.3e m (trapezoid offset %.3e m, vs reference states %.3e m), "
        "attitude %.3e deg, Euler %.3e deg; read %.0f ms, emulate %.0f ms, mechanise %.0f ms\n",
        f.filename().string().c_str(), tr.size(), pos, imu.position_offset_m, pos_ref,
        att / testing::deg, euler / testing::deg, ms(t0, t1), ms(t1, t2), ms(t2, t3));
    // Issue 13's bounds: < 1 cm in position, < 1e-4 deg in attitude. What the scheme gives is far
    // below: velocity and attitude are inverted exactly, and the position departs from the
    // samples only by the telescoped trapezoid term Δt²/12·s̈ (≈ 0.1–1 mm with the files'
    // millimetre rounding of the altitude; emulate.hpp), which the second assertion checks
    // against the emulator's own evaluation of it.
    EXPECT_LT(pos, 0.01);
    EXPECT_LE(pos, imu.position_offset_m + 1e-6);
    EXPECT_LT(pos_ref, 1e-6);  // round-off of 60000 steps on 6.4e6 m radii
    EXPECT_LT(att / testing::deg, 1e-4);
    EXPECT_LT(att, 1e-10);  // round-off: ≤ 60000 steps of ~1 ulp(1) rad
    EXPECT_LT(euler / testing::deg, 1e-4);
  }
}

TEST(NavReference, RoundTripAtOtherImuRates) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const fs::path dir = shared / "trajectories" / "smac_navigation";
  for (const char* name : {"example_2_traj_ned.csv", "example_5_traj_ned.csv"}) {
    const Trajectory tr = read_trajectory(dir / name);
    const TrajectoryInterpolant interp(tr);
    for (double rate : {50.0, 137.0, 200.0}) {
      SCOPED_TRACE(::testing::Message() << name << " at " << rate << " Hz");
      const EmulateResult imu = emulate(tr, {.imu_rate_hz = rate});
      Mechanisation mech(imu.reference[0]);
      double pos = 0, att = 0;
      for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
        mech.step(imu.increment(i));
        const double t = imu.time_s[i];
        pos = std::max(pos, geodetic_to_ned(mech.state().position, interp.position(t)).norm());
        att = std::max(
            att, rotation_angle_between(mech.state().q_nb, q_nb_from_euler(interp.attitude(t))));
      }
      std::printf("%s at %g Hz: position %.3e m, attitude %.3e deg\n", name, rate, pos,
                  att / testing::deg);
      // Against the trajectory's interpolant at the IMU epochs: the same bounds, and the same
      // first-interval term (emulate.hpp: the trajectory is resampled at the IMU epochs).
      EXPECT_LT(pos, 0.01);
      EXPECT_LE(pos, imu.position_offset_m + 1e-6);
      EXPECT_LT(att / testing::deg, 1e-4);
    }
  }
}

TEST(NavReference, NedFilesAreTheTangentPlaneOfTheEllipsoidalOnes) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const fs::path dir = shared / "trajectories" / "smac_navigation";
  // The README's origin in degrees (8 decimals); the default is the radian form (course_origin).
  const Geodetic readme_origin_deg{46.56906655 * testing::deg, 6.54108161 * testing::deg, 517.891};
  for (int k = 1; k <= 5; ++k) {
    SCOPED_TRACE(k);
    const std::string stem = "example_" + std::to_string(k) + "_traj_";
    const Trajectory ell = read_trajectory(dir / (stem + "ellipsoidal.csv"));
    for (const bool readme_origin : {true, false}) {
      SCOPED_TRACE(readme_origin);
      TrajectoryReadOptions o;
      if (readme_origin) o.origin = readme_origin_deg;
      const Trajectory ned = read_trajectory(dir / (stem + "ned.csv"), o);
      ASSERT_EQ(ned.size(), ell.size());
      double worst_h = 0, worst_v = 0;
      for (std::size_t i = 0; i < ned.size(); ++i) {
        const Eigen::Vector3d d = geodetic_to_ned(ned.position[i], ell.position[i]);
        worst_h = std::max(worst_h, d.head<2>().norm());
        worst_v = std::max(worst_v, std::abs(d.z()));
      }
      std::printf(
          "example_%d, %s origin: NED vs ellipsoidal file: horizontal %.3e m, vertical "
          "%.3e m\n",
          k, readme_origin ? "README (degrees)" : "default", worst_h, worst_v);
      // With the default origin the NED files are the tangent-plane images of the ellipsoidal
      // files' values to the round-off of the ECEF route (a few ulp(6.4e6 m) ≈ 1e-9 m; measured
      // 4e-9 m). The README's degrees round the origin to 8 decimals: ≤ 0.56 mm north, 0.38 mm
      // east (measured 0.46 mm). The vertical is unaffected either way.
      EXPECT_LT(worst_h, readme_origin ? 0.68e-3 : 1e-7);
      EXPECT_LT(worst_v, 1e-6);
    }
  }
}

}  // namespace
}  // namespace latent::nav
