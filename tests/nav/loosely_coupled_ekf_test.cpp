// The closed-loop error-state EKF on a synthetic turn: initial errors and sensor biases are
// recovered within the filter's own σ.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/nav/ins_run.hpp"
#include "latent/nav/loosely_coupled_ekf.hpp"
#include "latent/nav/monte_carlo.hpp"
#include "nav_test_util.hpp"

namespace latent::nav {
namespace {

using testing::deg;

const Geodetic origin{46.56906655 * deg, 6.54108161 * deg, 517.891};

std::vector<process::Model> models(const std::string& text, double rate_hz) {
  std::vector<process::Model> m;
  for (int a = 0; a < 3; ++a) {
    m.push_back(process::Model::parse(text));
    m.back().set_rate_hz(rate_hz);
  }
  return m;
}

struct RunErrors {
  Eigen::Vector3d position_m, velocity_m_s, attitude_rad;  // estimated − true (NED; ψ)
  Eigen::Matrix<double, 9, 9> P;
  Eigen::Matrix<double, 6, 1> sensor_estimate;
  Eigen::Matrix<double, 6, 6> sensor_P;
};

// Runs the filter over `imu` (raw increments + `bias` per channel), GNSS every `gnss_every` steps
// from the truth plus N(0, σ²) noise, and returns the final errors.
RunErrors run(const EmulateResult& imu, LooselyCoupledEkf& ekf,
              const Eigen::Matrix<double, 6, 1>& bias, double gnss_sigma, std::size_t gnss_every,
              std::uint64_t seed, const Eigen::Vector3d& lever_arm_b = Eigen::Vector3d::Zero()) {
  Rng rng(seed);
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * gnss_sigma * gnss_sigma;
  for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
    ImuIncrement inc = imu.increment(i);
    inc.dtheta_b += bias.head<3>() * inc.dt_s;
    inc.dv_b += bias.tail<3>() * inc.dt_s;
    ekf.predict(inc);
    if (i % gnss_every == 0) {
      const Eigen::Vector3d noise(rng.normal(), rng.normal(), rng.normal());
      const NavState& truth = imu.reference[i];
      const Eigen::Vector3d antenna_n = truth.q_nb.toRotationMatrix() * lever_arm_b;
      const Geodetic measured = ned_to_geodetic(antenna_n + gnss_sigma * noise, truth.position);
      EXPECT_EQ(ekf.update_position(measured, R).status, Status::ok);
    }
  }
  const NavState& s = ekf.state();
  const NavState& t = imu.reference.back();
  RunErrors e;
  e.position_m = geodetic_to_ned(s.position, t.position);
  e.velocity_m_s = s.v_n - t.v_n;
  // Ĉ = (I − [ψ]×) C  ⇒  [ψ]× ≈ I − Ĉ Cᵀ: ψ = −rotation vector of Ĉ Cᵀ.
  e.attitude_rad = -rotation_vector(s.q_nb * t.q_nb.conjugate());
  e.P = ekf.P().topLeftCorner<9, 9>();
  e.sensor_estimate = ekf.sensor_error_estimate();
  e.sensor_P = ekf.sensor_error_covariance();
  return e;
}

TEST(NavLooselyCoupledEkf, RecoversInitialErrorsWithinItsSigma) {
  const EmulateResult imu = emulate(testing::turn_trajectory(120, 100, origin));
  NavState start = imu.reference[0];
  start.position = ned_to_geodetic(Eigen::Vector3d(3, -2, 1), start.position);
  start.v_n += Eigen::Vector3d(0.3, -0.2, 0.1);
  start.q_nb = rotation_quaternion(-Eigen::Vector3d(0.5, -0.5, 3) * deg) * start.q_nb;
  LooselyCoupledOptions o;
  // Small white noise only (per-sample variances at 100 Hz): 1e-4 rad/s and 1e-3 m/s² per sample.
  o.gyro_models = models("WN(sigma2=1e-8)", 100);
  o.accel_models = models("WN(sigma2=1e-6)", 100);
  o.position_sigma_m = Eigen::Vector3d::Constant(5);
  o.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.5);
  o.attitude_sigma_rad = Eigen::Vector3d(1, 1, 5) * deg;
  // A 2 m lever arm: a 3° yaw error moves the antenna by 10 cm, five GNSS σ.
  o.lever_arm_b = Eigen::Vector3d(1.5, 1.0, -0.8);
  LooselyCoupledEkf ekf(start, o);
  EXPECT_EQ(ekf.state_dim(), 9);
  const RunErrors e =
      run(imu, ekf, Eigen::Matrix<double, 6, 1>::Zero(), 0.02, 100, 7, o.lever_arm_b);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    // 3σ of the filter's own covariance (probability 0.27 % per component under the model;
    // one fixed seed), and well inside the initial errors.
    EXPECT_LT(std::abs(e.position_m[k]), 3 * std::sqrt(e.P(k, k)));
    EXPECT_LT(std::abs(e.velocity_m_s[k]), 3 * std::sqrt(e.P(3 + k, 3 + k)));
    EXPECT_LT(std::abs(e.attitude_rad[k]), 3 * std::sqrt(e.P(6 + k, 6 + k)));
  }
  EXPECT_LT(e.position_m.norm(), 0.1);
  EXPECT_LT(e.velocity_m_s.norm(), 0.05);
  // Yaw starts 3° off; the turn's centripetal acceleration makes it observable.
  EXPECT_LT(std::abs(e.attitude_rad.z()), 0.2 * deg);
  EXPECT_LT(std::sqrt(e.P(8, 8)), 0.2 * deg);
}

TEST(NavLooselyCoupledEkf, EstimatesConstantSensorBiases) {
  const EmulateResult imu = emulate(testing::turn_trajectory(120, 100, origin));
  LooselyCoupledOptions o;
  o.gyro_models = models("RC(sigma2=2.5e-7)+WN(sigma2=1e-8)", 100);  // bias σ 5e-4 rad/s
  o.accel_models = models("RC(sigma2=0.01)+WN(sigma2=1e-6)", 100);   // bias σ 0.1 m/s²
  o.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.05);
  o.attitude_sigma_rad = Eigen::Vector3d::Constant(0.1 * deg);
  o.lever_arm_b = Eigen::Vector3d(0.5, 0.2, -1.0);  // antenna ahead, right, above the IMU
  LooselyCoupledEkf ekf(imu.reference[0], o);
  EXPECT_EQ(ekf.state_dim(), 15);
  Eigen::Matrix<double, 6, 1> bias;
  bias << 2e-4, -1e-4, 3e-4, 0.05, -0.03, 0.08;
  const RunErrors e = run(imu, ekf, bias, 0.02, 100, 11, o.lever_arm_b);
  for (int c = 0; c < 6; ++c) {
    SCOPED_TRACE(c);
    const double sd = std::sqrt(e.sensor_P(c, c));
    // Within 3σ of the filter's own covariance; the prior σ was 5e-4 rad/s and 0.1 m/s², and
    // 120 s of GNSS in a turn make every bias observable: σ at least halved.
    EXPECT_LT(std::abs(e.sensor_estimate[c] - bias[c]), 3 * sd);
    EXPECT_LT(sd, 0.5 * (c < 3 ? 5e-4 : 0.1));
  }
  EXPECT_LT(e.position_m.norm(), 0.1);
}

// The block-wise covariance propagation computes the dense product's Φ(P + ½ΔtGQGᵀ)Φᵀ + ½ΔtGQGᵀ:
// run a dense and a block-wise filter side by side through 60 s of a turn with sensor biases and a
// lever arm, a GNSS fix every second and a 20 s outage, and compare P and the state at the end.
// Diagonal F_ss (RW, GM, RC) and DR's 2×2 blocks take different paths: both are run.
TEST(NavLooselyCoupledEkf, BlockPropagationEqualsTheDenseProduct) {
  const EmulateResult imu = emulate(testing::turn_trajectory(60, 100, origin));
  for (const auto& [gyro, accel] :
       {std::pair{"WN(sigma2=1e-8)+RW(gamma2=1e-12)+GM(beta=0.05,sigma2_gm=1e-9)+"
                  "GM(beta=2,sigma2_gm=1e-8)",
                  "WN(sigma2=1e-6)+RC(sigma2=1e-3)+GM(beta=0.02,sigma2_gm=1e-5)"},
        std::pair{"WN(sigma2=1e-8)+DR(omega=1e-7)+GM(beta=0.05,sigma2_gm=1e-9)",
                  "WN(sigma2=1e-6)+RW(gamma2=1e-9)+DR(omega=1e-6)"},
        std::pair{"WN(sigma2=1e-8)", "WN(sigma2=1e-6)"}}) {
    SCOPED_TRACE(gyro);
    LooselyCoupledOptions o;
    o.gyro_models = models(gyro, 100);
    o.accel_models = models(accel, 100);
    o.position_sigma_m = Eigen::Vector3d::Constant(0.5);
    o.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.05);
    o.attitude_sigma_rad = Eigen::Vector3d::Constant(0.2 * deg);
    o.lever_arm_b = Eigen::Vector3d(0.5, 0.2, -1.0);
    LooselyCoupledEkf blocks(imu.reference[0], o);
    o.dense_propagation = true;
    LooselyCoupledEkf dense(imu.reference[0], o);
    Eigen::Matrix<double, 6, 1> bias;
    bias << 2e-4, -1e-4, 3e-4, 0.05, -0.03, 0.08;
    Rng rng(5);
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 4e-4;
    double worst_predict = 0.0;
    for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
      ImuIncrement inc = imu.increment(i);
      inc.dtheta_b += bias.head<3>() * inc.dt_s;
      inc.dv_b += bias.tail<3>() * inc.dt_s;
      blocks.predict(inc);
      dense.predict(inc);
      worst_predict = std::max(worst_predict, (blocks.P() - dense.P()).cwiseAbs().maxCoeff() /
                                                  dense.P().cwiseAbs().maxCoeff());
      const double t = imu.time_s[i];
      if (i % 100 == 0 && !(t > 30 && t < 50)) {
        const Eigen::Vector3d noise(rng.normal(), rng.normal(), rng.normal());
        const NavState& truth = imu.reference[i];
        const Geodetic measured = ned_to_geodetic(
            truth.q_nb.toRotationMatrix() * o.lever_arm_b + 0.02 * noise, truth.position);
        ASSERT_EQ(blocks.update_position(measured, R).status, Status::ok);
        ASSERT_EQ(dense.update_position(measured, R).status, Status::ok);
      }
    }
    ASSERT_EQ(blocks.state_dim(), dense.state_dim());
    // Both compute the same sums in another order: agreement to a few hundred ulps of the
    // largest element after 6000 steps (the filter is stable, rounding does not grow).
    EXPECT_LT(worst_predict, 1e-11);
    const Eigen::MatrixXd dP = blocks.P() - dense.P();
    for (Eigen::Index i = 0; i < dP.rows(); ++i)
      for (Eigen::Index j = 0; j < dP.cols(); ++j)
        EXPECT_LE(std::abs(dP(i, j)), 1e-9 * std::sqrt(dense.P()(i, i) * dense.P()(j, j)) + 1e-300)
            << "P(" << i << ", " << j << ")";
    EXPECT_LT(geodetic_to_ned(blocks.state().position, dense.state().position).norm(), 1e-9);
    EXPECT_LT((blocks.sensor_error_estimate() - dense.sensor_error_estimate()).norm(),
              1e-9 * (1 + dense.sensor_error_estimate().norm()));
  }
}

TEST(NavLooselyCoupledEkf, LeverArmMakesYawObservableWhenSpinningOnTheSpot) {
  // At rest, level, yawing at 0.2 rad/s: no horizontal specific force, so the yaw error is seen
  // only through the lever arm, whose NED image rotates (and so separates from δr).
  const EmulateResult imu = emulate(testing::make_trajectory(60, 100, [](double t) {
    return std::pair{origin, Euler{0.0, 0.0, 0.2 * t}};
  }));
  NavState start = imu.reference[0];
  start.q_nb = rotation_quaternion(-Eigen::Vector3d(0, 0, 3) * deg) * start.q_nb;
  LooselyCoupledOptions o;
  o.gyro_models = models("WN(sigma2=1e-8)", 100);
  o.accel_models = models("WN(sigma2=1e-6)", 100);
  o.position_sigma_m = Eigen::Vector3d::Constant(1);
  o.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.05);
  o.attitude_sigma_rad = Eigen::Vector3d(0.1, 0.1, 5) * deg;
  o.lever_arm_b = Eigen::Vector3d(1.5, 0, 0);
  LooselyCoupledEkf ekf(start, o);
  const RunErrors e =
      run(imu, ekf, Eigen::Matrix<double, 6, 1>::Zero(), 0.01, 100, 3, o.lever_arm_b);
  // σ_yaw ≈ σ_gnss/(|l|·√(updates/2)) ≈ 0.01/(1.5·5.5) rad ≈ 0.07°; 3σ as above. With the lever
  // arm's sign wrong in H the yaw error grows instead.
  EXPECT_LT(std::abs(e.attitude_rad.z()), 3 * std::sqrt(e.P(8, 8)));
  EXPECT_LT(std::sqrt(e.P(8, 8)), 0.5 * deg);
  EXPECT_LT(std::abs(e.attitude_rad.z()), 0.3 * deg);
}

TEST(NavLooselyCoupledEkf, VelocityUpdatesCarryTheLeverArmRotation) {
  // Spinning on the spot at 0.2 rad/s with a 1.5 m lever arm: the antenna moves at 0.3 m/s while
  // the IMU is still. Position and velocity fixes at 1 Hz; a filter that forgot ω × l in the
  // velocity measurement would pull the IMU velocity towards 0.3 m/s.
  const EmulateResult imu = emulate(testing::make_trajectory(60, 100, [](double t) {
    return std::pair{origin, Euler{0.0, 0.0, 0.2 * t}};
  }));
  NavState start = imu.reference[0];
  start.v_n += Eigen::Vector3d(0.2, -0.1, 0.05);
  LooselyCoupledOptions o;
  o.gyro_models = models("WN(sigma2=1e-8)", 100);
  o.accel_models = models("WN(sigma2=1e-6)", 100);
  o.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.3);
  o.attitude_sigma_rad = Eigen::Vector3d(0.1, 0.1, 1) * deg;
  o.lever_arm_b = Eigen::Vector3d(1.5, 0, 0);
  LooselyCoupledEkf ekf(start, o);
  Rng rng(5);
  const double sp = 0.01, sv = 0.005;
  for (std::size_t i = 1; i < imu.time_s.size(); ++i) {
    ekf.predict(imu.increment(i));
    if (i % 100 != 0) continue;
    const NavState& t = imu.reference[i];
    const Eigen::Matrix3d C = t.q_nb.toRotationMatrix();
    const Eigen::Vector3d np(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d nv(rng.normal(), rng.normal(), rng.normal());
    ASSERT_EQ(ekf.update_position(ned_to_geodetic(C * o.lever_arm_b + sp * np, t.position),
                                  Eigen::Matrix3d::Identity() * sp * sp)
                  .status,
              Status::ok);
    const Eigen::Vector3d v_ant = t.v_n + C * imu.gyro_rad_s[i].cross(o.lever_arm_b) + sv * nv;
    ASSERT_EQ(ekf.update_velocity(v_ant, Eigen::Matrix3d::Identity() * sv * sv).status, Status::ok);
  }
  const Eigen::Vector3d dv = ekf.state().v_n - imu.reference.back().v_n;
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(dv[k]), 3 * std::sqrt(ekf.P()(3 + k, 3 + k))) << k;
  // σ_v of a fix is 5 mm/s; between fixes the velocity drifts by the accelerometer noise only.
  EXPECT_LT(dv.norm(), 0.01);
}

TEST(NavInsRun, FollowsTheTruthWithGnssBetweenImuEpochsAndRefusesFixesOutsideTheRun) {
  const EmulateResult emu = emulate(testing::turn_trajectory(30, 100, origin));
  ImuSamples imu;
  imu.time_s.assign(emu.time_s.begin() + 1, emu.time_s.end());
  imu.gyro_rad_s.assign(emu.gyro_rad_s.begin() + 1, emu.gyro_rad_s.end());
  imu.accel_m_s2.assign(emu.accel_m_s2.begin() + 1, emu.accel_m_s2.end());
  // Exact fixes at t = k + 0.003 s (between IMU epochs): the run moves them to the nearest epoch
  // with the estimated velocity (20 m/s · 3 ms = 6 cm if it did not).
  const TrajectoryInterpolant truth(testing::turn_trajectory(30, 100, origin));
  std::vector<GnssFix> gnss;
  for (int k = 1; k < 30; ++k) gnss.push_back({k + 0.003, truth.position(k + 0.003), std::nullopt});
  NavState start = emu.reference[0];
  start.v_n += Eigen::Vector3d(0.2, 0, 0);  // an initial error the fixes must remove
  InsRunOptions o;
  o.filter.gyro_models = models("WN(sigma2=1e-8)", 100);
  o.filter.accel_models = models("WN(sigma2=1e-6)", 100);
  o.filter.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.3);
  o.gnss_sigma_m = 0.005;
  const InsRunResult r = run_ins(start, imu, gnss, o);
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.gnss_used, 29u);
  ASSERT_EQ(r.epochs.size(), emu.time_s.size());
  const NavState& end = r.epochs.back().state;
  // The interpolation of the fix over 3 ms with the estimated velocity leaves ½·a·dt² = 1e-5 m
  // (2 m/s² centripetal); GNSS σ 5 mm: the final error is a few mm, within 3σ of the filter.
  const Eigen::Vector3d dr = geodetic_to_ned(end.position, emu.reference.back().position);
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(dr[k]), 3 * r.epochs.back().sigma[k]) << k;
  EXPECT_LT(dr.norm(), 0.02);
  EXPECT_THROW(run_ins(start, imu, {{100.0, origin, std::nullopt}}, o), InvalidArgument);
  ImuSamples late = imu;
  late.time_s[0] = start.time_s;
  EXPECT_THROW(run_ins(start, late, gnss, o), InvalidArgument);
}

// GNSS velocities in the fixes: a second update per fix, which removes an initial velocity error
// at the first fix (σ_v 1 m/s before it: one position fix alone leaves most of it, the velocity
// fix brings it to its 2 cm/s), with the velocity read from the file's v_N_m_s, v_E_m_s, v_D_m_s
// columns.
TEST(NavInsRun, GnssVelocitiesFromTheFileUpdateTheVelocity) {
  const Trajectory tr = testing::turn_trajectory(5, 100, origin);
  const EmulateResult emu = emulate(tr);
  ImuSamples imu;
  imu.time_s.assign(emu.time_s.begin() + 1, emu.time_s.end());
  imu.gyro_rad_s.assign(emu.gyro_rad_s.begin() + 1, emu.gyro_rad_s.end());
  imu.accel_m_s2.assign(emu.accel_m_s2.begin() + 1, emu.accel_m_s2.end());
  const TrajectoryInterpolant truth(tr);
  const std::string path = ::testing::TempDir() + "/gnss_velocity.csv";
  {
    std::ofstream f(path);
    f.precision(17);
    f << "t_s,lat_rad,lon_rad,alt_m,v_N_m_s,v_E_m_s,v_D_m_s\n";
    for (int k = 1; k <= 3; ++k) {
      const Geodetic p = truth.position(k);
      const Eigen::Vector3d v = truth.velocity_n(k);
      f << k << "," << p.lat_rad << "," << p.lon_rad << "," << p.h_m << "," << v.x() << "," << v.y()
        << "," << v.z() << "\n";
    }
  }
  const std::vector<GnssFix> with_v = read_gnss(path);
  ASSERT_EQ(with_v.size(), 3u);
  ASSERT_TRUE(with_v[0].velocity_n.has_value());
  EXPECT_NEAR((*with_v[1].velocity_n - truth.velocity_n(2)).norm(), 0.0, 1e-12);
  std::vector<GnssFix> without_v = with_v;
  for (auto& f : without_v) f.velocity_n.reset();
  NavState start = emu.reference[0];
  start.v_n += Eigen::Vector3d(0.5, -0.3, 0.1);
  InsRunOptions o;
  o.filter.velocity_sigma_m_s = Eigen::Vector3d::Constant(1.0);
  o.filter.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.filter.gyro_models = models("WN(sigma2=1e-8)", 100);
  o.filter.accel_models = models("WN(sigma2=1e-6)", 100);
  o.gnss_velocity_sigma_m_s = 0.02;
  const InsRunResult a = run_ins(start, imu, with_v, o), b = run_ins(start, imu, without_v, o);
  ASSERT_EQ(a.status, Status::ok) << a.message;
  EXPECT_EQ(a.velocity_used, 3u);
  EXPECT_EQ(b.velocity_used, 0u);
  const std::size_t at1 = 100;  // the epoch of the first fix
  for (int k = 3; k < 6; ++k) {
    EXPECT_LT(a.epochs[at1].sigma[k], 0.5 * b.epochs[at1].sigma[k]) << k;
    EXPECT_LT(a.epochs[at1].sigma[k], 0.021) << k;  // at most the fix's 2 cm/s
  }
  const std::size_t at3 = 300;  // and after the third, the error within 3σ
  const Eigen::Vector3d dv = a.epochs[at3].state.v_n - emu.reference[at3].v_n;
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(dv[k]), 3 * a.epochs[at3].sigma[3 + k]) << k;
  // Two of the three velocity columns: refused, naming them.
  {
    std::ofstream f(path);
    f << "t_s,x_N_m,x_E_m,x_D_m,v_N_m_s,v_E_m_s\n1,0,0,0,1,0\n";
  }
  try {
    read_gnss(path);
    ADD_FAILURE() << "two velocity columns accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("2 of the velocity columns"), std::string::npos)
        << e.what();
  }
}

TEST(NavMonteCarlo, SameNumbersForAnyThreadCountAndBadOptionsRefused) {
  const Trajectory tr = testing::turn_trajectory(20, 100, origin);
  MonteCarloOptions o;
  o.truth_gyro_models = models("RC(sigma2=1e-8)+WN(sigma2=1e-8)", 100);
  o.truth_accel_models = models("RC(sigma2=1e-4)+WN(sigma2=1e-6)", 100);
  o.filter.gyro_models = o.truth_gyro_models;
  o.filter.accel_models = o.truth_accel_models;
  o.filter.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.runs = 6;
  o.outages = {{5.0, 10.0}};
  o.threads = 1;
  const MonteCarloResult a = monte_carlo(tr, {}, o);
  o.threads = 3;
  // The progress callback sees every run once, counting up to the total, one call at a time.
  std::vector<int> seen;
  o.progress = [&seen](int done, int total) {
    EXPECT_EQ(total, 6);
    seen.push_back(done);
  };
  const MonteCarloResult b = monte_carlo(tr, {}, o);
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  o.progress = nullptr;
  ASSERT_EQ(a.status, Status::ok) << a.message;
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  ASSERT_EQ(a.epochs.size(), 21u);  // 0, 1, …, 20 s
  for (std::size_t k = 0; k < a.epochs.size(); ++k) {
    EXPECT_EQ(a.epochs[k].anees, b.epochs[k].anees) << k;
    EXPECT_EQ(a.epochs[k].rms_position_m, b.epochs[k].rms_position_m) << k;
  }
  EXPECT_EQ(a.outages[0].rms_horizontal_m, b.outages[0].rms_horizontal_m);
  EXPECT_TRUE(a.epochs[7].in_outage);
  EXPECT_FALSE(a.epochs[11].in_outage);
  o.outages = {{15.0, 25.0}};
  EXPECT_THROW(monte_carlo(tr, {}, o), InvalidArgument);  // outage past the run
  o.outages = {{8.0, 6.0}};
  EXPECT_THROW(monte_carlo(tr, {}, o), InvalidArgument);
  o.outages = {};
  o.runs = 0;
  EXPECT_THROW(monte_carlo(tr, {}, o), InvalidArgument);
  o.runs = 2;
  o.truth_gyro_models.pop_back();
  EXPECT_THROW(monte_carlo(tr, {}, o), InvalidArgument);
  o.truth_gyro_models = {};
  o.noise_recording.assign(5, std::vector<double>(3000, 0.0));  // 5 columns
  EXPECT_THROW(monte_carlo(tr, {}, o), InvalidArgument);
  o.noise_recording.assign(6, std::vector<double>(1000, 0.0));  // shorter than the 2000 samples
  EXPECT_THROW(monte_carlo(tr, {}, o), InvalidArgument);
}

TEST(NavMonteCarlo, NoiseRecordingWindowsHaveTheirMeanRemoved) {
  // A recording that is a pure offset (1e-3 rad/s, 0.1 m/s²) with a slow ramp: with each window's
  // mean removed only the ramp's ±0.5e-4 (rad/s, m/s²) remains, far below what a 0.1 m/s² bias
  // would do in the 5 s outage (½·0.1·5² = 1.25 m).
  const Trajectory tr = testing::turn_trajectory(20, 100, origin);
  MonteCarloOptions o;
  o.filter.gyro_models = models("WN(sigma2=1e-8)", 100);
  o.filter.accel_models = models("WN(sigma2=1e-6)", 100);
  o.runs = 4;
  o.outages = {{10.0, 15.0}};
  o.draw_initial_errors = false;
  std::vector<double> g(5000), f(5000);
  for (std::size_t i = 0; i < g.size(); ++i) {
    g[i] = 1e-3 + 1e-8 * static_cast<double>(i);
    f[i] = 0.1 + 1e-8 * static_cast<double>(i);
  }
  o.noise_recording = {g, g, g, f, f, f};
  const MonteCarloResult r = monte_carlo(tr, {}, o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  EXPECT_LT(r.outages[0].rms_horizontal_m, 0.05);
}

// The comparison runs every filter on one realisation per run: filter k's numbers equal a
// separate monte_carlo() with that filter, to the last bit, and the better model is the more
// consistent one (the too-simple WN-only filter ignores a bias and its ANEES leaves the band).
TEST(NavMonteCarlo, CompareRunsEveryFilterOnTheSameRealisations) {
  const Trajectory tr = testing::turn_trajectory(20, 100, origin);
  MonteCarloOptions o;
  o.truth_gyro_models = models("RC(sigma2=1e-8)+WN(sigma2=1e-8)", 100);
  o.truth_accel_models = models("RC(sigma2=1e-4)+WN(sigma2=1e-6)", 100);
  o.filter.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.filter.lever_arm_b = Eigen::Vector3d(0.3, 0, -0.5);
  o.runs = 8;
  o.outages = {{5.0, 10.0}};
  o.threads = 2;
  std::vector<FilterUnderTest> filters(2, FilterUnderTest{"truth", o.filter});
  filters[0].options.gyro_models = o.truth_gyro_models;
  filters[0].options.accel_models = o.truth_accel_models;
  filters[1].name = "wn";
  filters[1].options.gyro_models = models("WN(sigma2=1e-8)", 100);
  filters[1].options.accel_models = models("WN(sigma2=1e-6)", 100);
  const std::vector<MonteCarloResult> both = monte_carlo_compare(tr, {}, o, filters);
  ASSERT_EQ(both.size(), 2u);
  for (std::size_t f = 0; f < 2; ++f) {
    SCOPED_TRACE(filters[f].name);
    o.filter = filters[f].options;
    const MonteCarloResult alone = monte_carlo(tr, {}, o);
    ASSERT_EQ(alone.status, Status::ok) << alone.message;
    ASSERT_EQ(both[f].epochs.size(), alone.epochs.size());
    for (std::size_t k = 0; k < alone.epochs.size(); ++k) {
      EXPECT_EQ(both[f].epochs[k].anees, alone.epochs[k].anees) << k;
      EXPECT_EQ(both[f].epochs[k].rms_position_m, alone.epochs[k].rms_position_m) << k;
    }
    EXPECT_EQ(both[f].outages[0].rms_horizontal_m, alone.outages[0].rms_horizontal_m);
  }
  // The filters saw the same initial errors: the first epoch (before any update or bias effect)
  // has the same errors.
  EXPECT_EQ(both[0].epochs[0].rms_position_m, both[1].epochs[0].rms_position_m);
  EXPECT_GT(both[0].fraction_inside, both[1].fraction_inside);
  filters[1].options.lever_arm_b = Eigen::Vector3d::Zero();
  EXPECT_THROW(monte_carlo_compare(tr, {}, o, filters), InvalidArgument);
  EXPECT_THROW(monte_carlo_compare(tr, {}, o, {}), InvalidArgument);
}

TEST(NavLooselyCoupledEkf, ComponentsFasterThanOneSampleRunAsWhiteNoiseOfTheirLongRunVariance) {
  auto m = process::Model::parse(
      "WN(sigma2=1e-6)+GM(beta=183,sigma2_gm=3.7e-5)+GM(beta=0.05,sigma2_gm=1e-8)+RW(gamma2=1e-"
      "12)");
  m.set_rate_hz(100);
  std::vector<std::string> folded;
  const process::Model r = filter_channel_model(m, &folded);
  ASSERT_EQ(folded.size(), 1u);
  const double phi = std::exp(-1.83);
  ASSERT_EQ(r.size(), 3u);  // WN, the slow GM, RW
  EXPECT_EQ(r[0].code(), "WN");
  EXPECT_NEAR(r[0].values()(0), 1e-6 + 3.7e-5 * (1 + phi) / (1 - phi), 1e-18);
  EXPECT_EQ(r[1].code(), "GM");
  EXPECT_DOUBLE_EQ(r[1].values()(0), 0.05);
  EXPECT_EQ(r.rate_hz(), 100.0);
  // No WN in the model: one is added. An AR1 with φ < e⁻¹ (also negative) folds, φ = 0.9 not.
  auto a = process::Model::parse("AR1(phi=-0.3,sigma2=2e-6)+AR1(phi=0.9,sigma2=1e-6)");
  a.set_rate_hz(50);
  const process::Model ra = filter_channel_model(a);
  ASSERT_EQ(ra.size(), 2u);
  EXPECT_EQ(ra[0].code(), "AR1");
  EXPECT_EQ(ra[1].code(), "WN");
  EXPECT_NEAR(ra[1].values()(0), 2e-6 / (1.3 * 1.3), 1e-18);
  // One sample exactly (β = f, φ = e⁻¹) is kept as a state.
  auto edge = process::Model::parse("GM(beta=100,sigma2_gm=1e-6)");
  edge.set_rate_hz(100);
  EXPECT_EQ(filter_channel_model(edge)[0].code(), "GM");
}

// Gyros whose noise is mostly a GM with T_c = 3.1 ms at 100 Hz (the ADIS16405's gyro_z fit; as a
// state, the step's second-order Φ would be 1 − 3.18 + 3.18²/2 = 2.9: unstable): with the filter
// model equal to the truth, the horizontal drift at the end of a 10 s outage matches the
// filter's σ. R = 60 runs: RMS²/σ² ~ χ²(2R)/(2R) (2 horizontal axes per run, the filter's σ is
// the same every run), so RMS/σ lies in [√(χ²₀.₀₀₅(120)/120), √(χ²₀.₉₉₅(120)/120)] =
// [0.822, 1.166] with probability 0.99.
TEST(NavMonteCarlo, AGyroGaussMarkovFasterThanOneSampleKeepsTheFilterConsistent) {
  const Trajectory tr = testing::turn_trajectory(25, 100, origin);
  MonteCarloOptions o;
  o.truth_gyro_models = models("GM(beta=318,sigma2_gm=5.8e-5)+RW(gamma2=3e-12)", 100);
  o.truth_accel_models = models("GM(beta=170,sigma2_gm=1.5e-3)+WN(sigma2=1e-5)", 100);
  o.filter.gyro_models = o.truth_gyro_models;
  o.filter.accel_models = o.truth_accel_models;
  o.filter.position_sigma_m = Eigen::Vector3d::Constant(0.05);
  o.filter.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.02);
  o.filter.attitude_sigma_rad = Eigen::Vector3d::Constant(0.05 * deg);
  o.runs = 60;
  o.outages = {{12.0, 22.0}};
  const MonteCarloResult r = monte_carlo(tr, {}, o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  const double ratio = r.outages[0].rms_horizontal_m / r.outages[0].mean_sigma_horizontal_m;
  EXPECT_GT(ratio, std::sqrt(chi2_quantile(0.005, 120.0) / 120.0));
  EXPECT_LT(ratio, std::sqrt(chi2_quantile(0.995, 120.0) / 120.0));
}

TEST(NavLooselyCoupledEkf, RefusesModelsForTheWrongNumberOfAxes) {
  LooselyCoupledOptions o;
  o.gyro_models = models("WN(sigma2=1e-8)", 100);
  o.gyro_models.pop_back();
  EXPECT_THROW(LooselyCoupledEkf(NavState{}, o), InvalidArgument);
  o.gyro_models = {};
  o.accel_models = {process::Model::parse("WN")};  // no values
  EXPECT_THROW(LooselyCoupledEkf(NavState{}, o), InvalidArgument);
}

}  // namespace
}  // namespace latent::nav
