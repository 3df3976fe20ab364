// Consistency of the closed-loop EKF when its sensor model equals the truth (issue 13, MATHS 6):
// Monte Carlo over sensor-error realisations simulated from the model, GNSS noise and initial
// errors drawn from P0, with a GNSS outage; the average NEES of the 9 navigation states against
// its two-sided 95 % χ² band (Bar-Shalom et al. 2001, §5.4).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "latent/core/distributions.hpp"
#include "latent/core/random.hpp"
#include "latent/nav/loosely_coupled_ekf.hpp"
#include "nav_test_util.hpp"

namespace latent::nav {
namespace {

using testing::deg;

TEST(NavLooselyCoupledMc, AverageNeesLiesInItsChiSquareBandDuringGnssAndOutage) {
  const Geodetic origin{46.56906655 * deg, 6.54108161 * deg, 517.891};
  const double rate = 100, span = 90, outage_start = 40, outage_end = 60;
  const EmulateResult imu = emulate(testing::turn_trajectory(span, rate, origin));
  const std::string gyro = "RC(sigma2=1e-8)+GM(beta=0.05,sigma2_gm=1e-8)+WN(sigma2=1e-8)";
  const std::string accel = "RC(sigma2=1e-4)+GM(beta=0.02,sigma2_gm=1e-4)+WN(sigma2=1e-6)";
  LooselyCoupledOptions o;
  for (int a = 0; a < 3; ++a) {
    o.gyro_models.push_back(process::Model::parse(gyro));
    o.gyro_models.back().set_rate_hz(rate);
    o.accel_models.push_back(process::Model::parse(accel));
    o.accel_models.back().set_rate_hz(rate);
  }
  o.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.05);
  o.attitude_sigma_rad = Eigen::Vector3d(0.1, 0.1, 0.5) * deg;
  const double gnss_sigma = 0.02;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * gnss_sigma * gnss_sigma;

  const int runs = 50;
  const std::size_t n = imu.time_s.size();
  const std::size_t every = 50;  // evaluate NEES twice per second
  std::vector<double> nees_sum(n / every + 1, 0.0);
  for (int r = 0; r < runs; ++r) {
    Rng rng(2024, static_cast<std::uint64_t>(r));
    // Sensor errors of this run, per channel, simulated from the truth (= filter) model.
    std::vector<std::vector<double>> err(6, std::vector<double>(n));
    for (int c = 0; c < 6; ++c) {
      const process::Model& m = c < 3 ? o.gyro_models[static_cast<std::size_t>(c)]
                                      : o.accel_models[static_cast<std::size_t>(c - 3)];
      m.simulate(rng(), err[static_cast<std::size_t>(c)]);
    }
    NavState start = imu.reference[0];
    Eigen::Vector3d dr, dv, psi;
    for (int k = 0; k < 3; ++k) {
      dr[k] = o.position_sigma_m[k] * rng.normal();
      dv[k] = o.velocity_sigma_m_s[k] * rng.normal();
      psi[k] = o.attitude_sigma_rad[k] * rng.normal();
    }
    start.position = ned_to_geodetic(dr, start.position);
    start.v_n += dv;
    start.q_nb = rotation_quaternion(-psi) * start.q_nb;
    LooselyCoupledEkf ekf(start, o);
    for (std::size_t i = 1; i < n; ++i) {
      ImuIncrement inc = imu.increment(i);
      for (int k = 0; k < 3; ++k) {
        inc.dtheta_b[k] += err[static_cast<std::size_t>(k)][i] * inc.dt_s;
        inc.dv_b[k] += err[static_cast<std::size_t>(3 + k)][i] * inc.dt_s;
      }
      ekf.predict(inc);
      const double t = imu.time_s[i];
      const bool gnss_epoch = i % static_cast<std::size_t>(rate) == 0;
      if (gnss_epoch && !(t > outage_start - 1e-6 && t < outage_end + 1e-6)) {
        const Eigen::Vector3d noise(rng.normal(), rng.normal(), rng.normal());
        ASSERT_EQ(
            ekf.update_position(ned_to_geodetic(gnss_sigma * noise, imu.reference[i].position), R)
                .status,
            Status::ok);
      }
      if (i % every == 0) {
        const NavState& s = ekf.state();
        const NavState& truth = imu.reference[i];
        Eigen::Matrix<double, 9, 1> e;
        e.segment<3>(0) = geodetic_to_ned(s.position, truth.position);
        e.segment<3>(3) = s.v_n - truth.v_n;
        e.segment<3>(6) = -rotation_vector(s.q_nb * truth.q_nb.conjugate());
        const Eigen::Matrix<double, 9, 9> P = ekf.P().topLeftCorner<9, 9>();
        nees_sum[i / every] += e.dot(P.ldlt().solve(e));
      }
    }
  }
  // Under the model, runs·ANEES(t) ~ χ²(9·runs) at each epoch: the two-sided 95 % band of ANEES
  // is [χ²_{0.025}, χ²_{0.975}](450)/50 ≈ [7.8, 10.3]. A filter whose P is off by a factor 1.5
  // leaves it at every epoch. The epochs are strongly correlated (the errors are smooth in time),
  // so the fraction inside has no binomial band: 80 % (against 95 % expected) with the outage's
  // 20 s included is the criterion.
  const double lo = chi2_quantile(0.025, 9.0 * runs) / runs;
  const double hi = chi2_quantile(0.975, 9.0 * runs) / runs;
  int inside = 0, total = 0, inside_outage = 0, total_outage = 0;
  for (std::size_t k = 1; k < nees_sum.size(); ++k) {
    const double t = static_cast<double>(k * every) / rate;
    if (k * every >= n) break;
    const double anees = nees_sum[k] / runs;
    const bool in = anees >= lo && anees <= hi;
    inside += in;
    ++total;
    if (t > outage_start && t < outage_end) {
      inside_outage += in;
      ++total_outage;
    }
  }
  std::printf("ANEES band [%.2f, %.2f]: %d of %d epochs inside (outage: %d of %d)\n", lo, hi,
              inside, total, inside_outage, total_outage);
  EXPECT_GE(inside, 0.8 * total);
  EXPECT_GE(inside_outage, 0.8 * total_outage);
}

}  // namespace
}  // namespace latent::nav
