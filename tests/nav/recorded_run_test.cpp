// A recorded drive without attitude truth (recorded_run.hpp): the IMU clock fitted against an
// RTKLIB time tag, GNSS thinning, the static-then-course alignment, and the outage comparison.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/nav/attitude.hpp"
#include "latent/nav/earth.hpp"
#include "latent/nav/recorded_run.hpp"

namespace latent::nav {
namespace {

using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;

// A 100 Hz IMU log of n lines (40 bytes each, CR LF offsets), IMU tick 10 ms apart from 5000, and
// a tag whose records say when each chunk of 8 lines arrived: 3.5 ms after the chunk's last
// sample, plus a jitter of up to ±2 ms.
struct Logged {
  RtklibImuLog log;
  RtklibTimeTag tag;
};
Logged logged(std::size_t n, double ms_per_tick = 1.0) {
  Logged l;
  l.tag.start_gpst_s = 1752003261.854;
  Rng rng(7);
  for (std::size_t i = 0; i < n; ++i) {
    l.log.tick_ms.push_back(5000 + 10 * static_cast<std::int64_t>(i));
    l.log.byte_offset.push_back(40 * i);
    l.log.crlf_offset.push_back(40 * i);
    l.log.accel_g.emplace_back(0.0, 0.0, 1.0);
    l.log.gyro_deg_s.emplace_back(1.0, 2.0, 3.0);
  }
  for (std::size_t c = 0; c * 8 < n; ++c) {
    const std::size_t last = std::min(n, (c + 1) * 8) - 1;
    const double arrival =
        10.0 * static_cast<double>(last) * ms_per_tick + 3.5 + 4.0 * (rng.uniform() - 0.5);
    l.tag.tick_ms.push_back(static_cast<std::uint32_t>(std::lround(arrival + 100.0)));
    l.tag.file_pos.push_back(static_cast<std::uint32_t>(40 * (last + 1)));
  }
  return l;
}

TEST(RecordedRun, TheImuClockIsTheTagsArrivalTimesSmoothedByALineInTheTick) {
  const Logged l = logged(2000);
  RtklibImuImport ii;
  ii.delay_s = -0.125;
  ii.C_bi = C_nb_from_euler({180 * kDeg, 0.0, 180 * kDeg});  // diag(−1, 1, −1)
  double slope = 0;
  const ImuSamples s = imu_from_rtklib(l.log, l.tag, ii, &slope);
  ASSERT_EQ(s.time_s.size(), 2000u);
  EXPECT_NEAR(slope, 1e-3, 1e-7);
  // Every step is 10 ticks of the fitted clock (a line: no jitter left), to the resolution of a
  // double at 1.75e9 s (2.4e-7 s; a difference of two rounded times is within 2 of them).
  for (std::size_t i = 1; i < s.time_s.size(); ++i)
    EXPECT_NEAR(s.time_s[i] - s.time_s[i - 1], 10 * slope, 5e-7);
  // A line's time is when its chunk began to be written: within one chunk's span (8 lines,
  // 80 ms) plus the latency and jitter of the arrival, then the delay.
  const double t0 = l.tag.start_gpst_s + 0.1;  // the tag's first records are 100 ms in
  EXPECT_GT(s.time_s.front(), t0 - 0.125 - 0.01);
  EXPECT_LT(s.time_s.front(), t0 - 0.125 + 0.09);
  // Units and rotation: 1 g down the IMU's z is −g along body z; deg/s → rad/s with signs.
  EXPECT_NEAR(s.accel_m_s2[0].z(), -standard_gravity_m_s2, 1e-12);
  EXPECT_NEAR(s.accel_m_s2[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s[0].x(), -1.0 * kDeg, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s[0].y(), 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s[0].z(), -3.0 * kDeg, 1e-12);
}

TEST(RecordedRun, ATagThatIsNotTheImuLogsIsRefused) {
  // Arrival times 2 % faster than the tick: another stream's tag, or a tick not in ms.
  const Logged l = logged(2000, 1.02);
  try {
    (void)imu_from_rtklib(l.log, l.tag, {});
    FAIL() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ms of GPST per tick; expected 1 (within 1 %)"));
  }
  Logged one = logged(1);
  EXPECT_THROW((void)imu_from_rtklib(one.log, one.tag, {}), InvalidArgument);
}

RtklibSolution solution(double t, int q, double vn = 0, double ve = 0, double vu = 0) {
  RtklibSolution s;
  s.gpst_s = t;
  s.lat_deg = 40.0966;
  s.lon_deg = -105.1474;
  s.height_m = 1601.0;
  s.q = q;
  s.velocity_neu = Eigen::Vector3d(vn, ve, vu);
  return s;
}

TEST(RecordedRun, GnssFixesAreThinnedToTheFirstOfEachPeriodAndFiltered) {
  std::vector<RtklibSolution> sol;
  for (int i = 0; i < 12; ++i) sol.push_back(solution(1000.0 + 0.25 * i + 0.1, i == 4 ? 2 : 1));
  sol[1].velocity_neu = Eigen::Vector3d(1.0, 2.0, 3.0);
  const auto all = gnss_from_rtklib(sol, {.max_q = 1, .rate_hz = 0.0});
  EXPECT_EQ(all.size(), 11u);                    // the float solution dropped
  EXPECT_NEAR(all[1].velocity_n->z(), -3.0, 0);  // up → down
  EXPECT_NEAR(all[0].antenna.lat_rad, 40.0966 * kDeg, 1e-15);
  const auto one = gnss_from_rtklib(sol, {.max_q = 1, .rate_hz = 1.0});
  // Seconds 1000, 1001, 1002: first fixed epochs 1000.1, 1001.35 (1001.1 is the float one), 1002.1.
  ASSERT_EQ(one.size(), 3u);
  EXPECT_DOUBLE_EQ(one[0].time_s, 1000.1);
  EXPECT_DOUBLE_EQ(one[1].time_s, 1001.35);
  EXPECT_DOUBLE_EQ(one[2].time_s, 1002.1);
  EXPECT_EQ(gnss_from_rtklib(sol, {.max_q = 2, .rate_hz = 1.0})[1].time_s, 1001.1);
}

TEST(RecordedRun, AlignmentLevelsTheLeadInAndTakesTheHeadingFromTheCourse) {
  // At rest for 20 s with roll 2°, pitch −1.5°, a gyro bias and noise; then a fix at 8 m/s
  // towards north-east (heading 45°).
  const Euler truth{2.0 * kDeg, -1.5 * kDeg, 45.0 * kDeg};
  const Eigen::Matrix3d C_nb = C_nb_from_euler(truth);
  const Geodetic p{40.0 * kDeg, -105.0 * kDeg, 1600.0};
  const Eigen::Vector3d bias(1e-3, -2e-3, 5e-4);
  Rng rng(3);
  ImuSamples imu;
  for (int i = 0; i < 2500; ++i) {
    imu.time_s.push_back(100.0 + 0.01 * i);
    imu.accel_m_s2.push_back(-C_nb.transpose() * gravity_n(p) +
                             Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.01);
    imu.gyro_rad_s.push_back(C_nb.transpose() * omega_ie_n(p.lat_rad) + bias +
                             Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 1e-3);
  }
  std::vector<GnssFix> gnss;
  for (int k = 0; k < 20; ++k) gnss.push_back({100.0 + k, p, Eigen::Vector3d(0.0, 0.01, 0.0)});
  const double v = 8.0 / std::sqrt(2.0);
  gnss.push_back({120.0, p, Eigen::Vector3d(v * 0.5, v * 0.5, 0.0)});  // 4 m/s: not yet
  gnss.push_back({121.0, p, Eigen::Vector3d(v, v, 0.1)});
  AlignmentOptions o;
  o.lever_arm_b = Eigen::Vector3d(0.0, 0.0, -1.0);  // antenna 1 m above the IMU
  const Alignment a = align_static_then_course(imu, gnss, o);
  // Levelling over 2000 samples of 0.01 m/s² noise: σ(angle) = 0.01/(g·√2000) = 2.3e-5 rad.
  EXPECT_NEAR(a.levelled.roll_rad, truth.roll_rad, 1e-4);
  EXPECT_NEAR(a.levelled.pitch_rad, truth.pitch_rad, 1e-4);
  EXPECT_NEAR(static_cast<double>(a.static_samples), 2001.0, 1.0);  // 100.00 … 120.00 s
  EXPECT_DOUBLE_EQ(a.state.time_s, 121.0);
  const Euler e = euler_from_C_nb(a.state.q_nb.toRotationMatrix());
  EXPECT_NEAR(e.yaw_rad, 45.0 * kDeg, 1e-12);
  EXPECT_NEAR(e.roll_rad, a.levelled.roll_rad, 1e-12);
  // Bias: mean of 2001 samples with 1e-3 noise (σ 2.2e-5), the Earth rate removed.
  EXPECT_NEAR((a.gyro_bias_rad_s - bias).norm(), 0.0, 1e-4);
  EXPECT_NEAR(a.gyro_sd_rad_s.x(), 1e-3, 1e-4);
  // The IMU is 1 m below the antenna (down in NED, roll and pitch small).
  EXPECT_NEAR(geodetic_to_ned(a.state.position, p).z(), 1.0, 2e-3);
  EXPECT_EQ(a.state.v_n, Eigen::Vector3d(v, v, 0.1));

  // No lead-in (moving from the first fix), or never fast enough: named errors.
  std::vector<GnssFix> moving(gnss.end() - 1, gnss.end());
  EXPECT_THROW((void)align_static_then_course(imu, moving, o), InvalidArgument);
  std::vector<GnssFix> slow(gnss.begin(), gnss.end() - 1);
  try {
    (void)align_static_then_course(imu, slow, o);
    FAIL() << "accepted";
  } catch (const InvalidArgument& x) {
    EXPECT_THAT(x.what(), HasSubstr("no GNSS fix with a speed above 5 m/s"));
  }
}

TEST(RecordedRun, OutagesWithholdFixesAndTheCoastingErrorIsAgainstTheWithheldOnes) {
  // A run at 10 m/s north, epochs every 0.01 s, its σ growing with time; the truth 0.3 m east of
  // the run's antenna.
  const Geodetic o{40.0 * kDeg, -105.0 * kDeg, 1600.0};
  const Eigen::Vector3d lever(0.0, 0.0, -0.5);
  InsRunResult run;
  for (int i = 0; i <= 6000; ++i) {
    InsEpoch e;
    e.state.time_s = 1000.0 + 0.01 * i;
    e.state.position = ned_to_geodetic(Eigen::Vector3d(0.1 * i, 0.0, 0.0), o);
    e.state.v_n = Eigen::Vector3d(10.0, 0.0, 0.0);
    e.sigma.setConstant(0.001 * i);
    run.epochs.push_back(e);
  }
  std::vector<GnssFix> truth;
  for (int k = 0; k <= 240; ++k) {
    const double t = 1000.0 + 0.25 * k + 0.003;  // between epochs
    const Eigen::Vector3d x(10.0 * (t - 1000.0), 0.3, -0.5);
    truth.push_back({t, ned_to_geodetic(x, o), std::nullopt});
  }
  const std::vector<Outage> cut = {{1010.0, 10.0}, {1030.0, 5.0}};
  const auto kept = withhold(truth, cut);
  EXPECT_EQ(kept.size(), truth.size() - 40 - 20);
  const auto r = compare_outages(run, truth, cut, lever);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].checks.size(), 40u);
  EXPECT_EQ(r[1].checks.size(), 20u);
  // The step from an epoch to the fix (≤ 0.03 m of velocity, 0.5 m of lever arm) is taken in the
  // epoch's NED frame, the truth is laid out in the origin's: the two frames differ by a rotation
  // of ≤ 600 m / R = 1e-4 rad, so by < 1e-4 m on that step (a wrong epoch or lever arm would be
  // 0.1–0.5 m off).
  for (const auto& x : r)
    for (const auto& c : x.checks) {
      EXPECT_NEAR(c.error_ned.x(), 0.0, 1e-4);
      EXPECT_NEAR(c.error_ned.y(), -0.3, 1e-4);
      EXPECT_NEAR(c.error_ned.z(), 0.0, 1e-4);
    }
  EXPECT_NEAR(r[0].end_horizontal_m, 0.3, 1e-4);
  // The last check of the first outage: 1019.753 s, the epoch at 1019.75 (index 1975).
  EXPECT_NEAR(r[0].end_sigma_horizontal_m, std::sqrt(2.0) * 1.975, 1e-9);
  EXPECT_NEAR(r[0].end_sigma_vertical_m, 1.975, 1e-9);
  EXPECT_THROW((void)compare_outages(run, truth, {{1055.0, 10.0}}, lever), InvalidArgument);
  EXPECT_THROW((void)compare_outages(run, {}, {{1010.0, 10.0}}, lever), InvalidArgument);
}

}  // namespace
}  // namespace latent::nav
