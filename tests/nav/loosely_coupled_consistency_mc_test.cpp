// Consistency of the closed-loop EKF when its sensor model equals the truth (issue 13, MATHS 6),
// through nav::monte_carlo: sensor errors simulated from the model, GNSS noise, initial errors
// drawn from P0, a GNSS outage; the average NEES of the 9 navigation states against its two-sided
// 95 % χ² band (Bar-Shalom et al. 2001, §5.4) and the coverage of the 95 % intervals.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "latent/nav/monte_carlo.hpp"
#include "nav_test_util.hpp"

namespace latent::nav {
namespace {

using testing::deg;

std::vector<process::Model> three(const std::string& text, double rate_hz) {
  std::vector<process::Model> m;
  for (int a = 0; a < 3; ++a) {
    m.push_back(process::Model::parse(text));
    m.back().set_rate_hz(rate_hz);
  }
  return m;
}

TEST(NavLooselyCoupledMc, AverageNeesLiesInItsChiSquareBandDuringGnssAndOutage) {
  const Geodetic origin{46.56906655 * deg, 6.54108161 * deg, 517.891};
  const Trajectory tr = testing::turn_trajectory(90, 100, origin);
  MonteCarloOptions o;
  o.truth_gyro_models = three("RC(sigma2=1e-8)+GM(beta=0.05,sigma2_gm=1e-8)+WN(sigma2=1e-8)", 100);
  o.truth_accel_models = three("RC(sigma2=1e-4)+GM(beta=0.02,sigma2_gm=1e-4)+WN(sigma2=1e-6)", 100);
  o.filter.gyro_models = o.truth_gyro_models;
  o.filter.accel_models = o.truth_accel_models;
  o.filter.position_sigma_m = Eigen::Vector3d::Constant(0.1);
  o.filter.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.05);
  o.filter.attitude_sigma_rad = Eigen::Vector3d(0.1, 0.1, 0.5) * deg;
  o.filter.lever_arm_b = Eigen::Vector3d(0.3, 0.1, -0.5);
  o.runs = 50;
  o.gnss_rate_hz = 1;
  o.gnss_sigma_m = 0.02;
  o.outages = {{40.0, 60.0}};
  o.report_every_s = 0.5;
  o.seed = 2024;
  const MonteCarloResult r = monte_carlo(tr, {}, o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  int covered = 0;
  for (const auto& e : r.epochs)
    covered += e.coverage_position >= r.coverage_band_lo && e.coverage_position <= 1.0;
  std::printf(
      "ANEES band [%.2f, %.2f]: %.1f %% of epochs inside (outage %.1f %%); position coverage "
      "≥ %.3f at %d of %zu epochs; drift at the outage's end %.3f m RMS vs σ %.3f m; %.2f s\n",
      r.anees_band_lo, r.anees_band_hi, 100 * r.fraction_inside, 100 * r.fraction_inside_outage,
      r.coverage_band_lo, covered, r.epochs.size(), r.outages[0].rms_horizontal_m,
      r.outages[0].mean_sigma_horizontal_m, r.seconds);
  // Under the model, runs·ANEES(t) ~ χ²(9·runs) at each epoch: the band is [7.86, 10.21] for 50
  // runs, and a P off by a factor 1.5 leaves it at every epoch. The epochs are strongly correlated
  // (the errors are smooth in time), so the fraction inside has no binomial band: 80 % (95 %
  // expected) over the run and over the 20 s outage is the criterion.
  EXPECT_GE(r.fraction_inside, 0.8);
  EXPECT_GE(r.fraction_inside_outage, 0.8);
  // Coverage of the 95 % position intervals: binomial band over 150 (run, axis) trials, with the
  // same correlation caveat: 80 % of the epochs at or above its lower end.
  EXPECT_GE(covered, 0.8 * static_cast<double>(r.epochs.size()));
  // The drift at the end of the outage is what the filter predicts: RMS over 50 runs within
  // ±30 % of the mean predicted σ (the RMS of 50 draws of a 2-dof error has a relative spread of
  // about 1/√(2·50) = 10 %: 3 spreads).
  EXPECT_NEAR(r.outages[0].rms_horizontal_m / r.outages[0].mean_sigma_horizontal_m, 1.0, 0.3);
}

}  // namespace
}  // namespace latent::nav
