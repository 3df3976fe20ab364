// KF self-tuning: the innovation likelihood through the navigation EKF, maximised from a wrong
// start on a training run whose sensor errors come from a known WN+GM model.
#include "latent/nav/tune.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/nav/emulate.hpp"
#include "nav_test_util.hpp"

namespace latent::nav {
namespace {

using testing::deg;

const Geodetic origin{46.56906655 * deg, 6.54108161 * deg, 517.891};

process::Model at_100hz(const std::string& text) {
  auto m = process::Model::parse(text);
  m.set_rate_hz(100);
  return m;
}

struct Training {
  NavState initial;
  ImuSamples imu;
  std::vector<GnssFix> gnss;
};

// 60 s of a turn at 100 Hz, every channel's error simulated from `gyro` / `accel`, GNSS at 1 Hz
// with σ 2 cm.
Training training(const process::Model& gyro, const process::Model& accel, std::uint64_t seed) {
  const EmulateResult emu = emulate(testing::turn_trajectory(60, 100, origin));
  Training t;
  t.initial = emu.reference[0];
  const std::size_t n = emu.time_s.size();
  std::vector<std::vector<double>> err(6, std::vector<double>(n - 1));
  for (std::size_t c = 0; c < 6; ++c) (c < 3 ? gyro : accel).simulate(seed * 10 + c, err[c]);
  for (std::size_t i = 1; i < n; ++i) {
    const ImuIncrement inc = emu.increment(i);
    t.imu.time_s.push_back(emu.time_s[i]);
    Eigen::Vector3d g = inc.dtheta_b / inc.dt_s, f = inc.dv_b / inc.dt_s;
    for (int k = 0; k < 3; ++k) {
      g[k] += err[static_cast<std::size_t>(k)][i - 1];
      f[k] += err[static_cast<std::size_t>(3 + k)][i - 1];
    }
    t.imu.gyro_rad_s.push_back(g);
    t.imu.accel_m_s2.push_back(f);
  }
  Rng rng(seed);
  for (std::size_t i = 100; i < n; i += 100) {
    Eigen::Vector3d noise;
    for (int k = 0; k < 3; ++k) noise[k] = 0.02 * rng.normal();
    t.gnss.push_back(
        {emu.time_s[i], ned_to_geodetic(noise, emu.reference[i].position), std::nullopt});
  }
  return t;
}

TuneOptions options() {
  TuneOptions o;
  o.run.gnss_sigma_m = 0.02;
  o.run.filter.position_sigma_m = Eigen::Vector3d::Constant(0.02);
  o.run.filter.velocity_sigma_m_s = Eigen::Vector3d::Constant(0.01);
  o.run.filter.attitude_sigma_rad = Eigen::Vector3d::Constant(0.01 * deg);
  return o;
}

// The maximised likelihood is at least the likelihood at the true models (it is a maximum over a
// set that contains them): the optimiser must find it from a start 10× off in every variance and
// 5× off in the correlation time, and the white-noise levels move from the start towards the truth.
TEST(NavTune, FindsALikelihoodAtLeastTheTruthsFromAWrongStart) {
  const auto gyro = at_100hz("WN(sigma2=1e-6)+GM(beta=0.2,sigma2_gm=1e-7)");
  const auto accel = at_100hz("WN(sigma2=1e-3)+GM(beta=0.1,sigma2_gm=1e-4)");
  const Training t = training(gyro, accel, 3);
  TuneOptions o = options();
  int calls = 0;
  o.progress = [&](int, double) { ++calls; };
  o.gyro_start = at_100hz("WN(sigma2=1e-5)+GM(beta=1,sigma2_gm=1e-6)");
  o.accel_start = at_100hz("WN(sigma2=1e-2)+GM(beta=0.5,sigma2_gm=1e-3)");
  const TuneResult r = tune(t.initial, t.imu, t.gnss, o);
  EXPECT_EQ(r.gnss_used, 60u);  // 1 … 60 s
  // The likelihood at the truth, by the same filter run.
  InsRunOptions at_truth = o.run;
  at_truth.filter.gyro_models.assign(3, gyro);
  at_truth.filter.accel_models.assign(3, accel);
  const double truth = run_ins(t.initial, t.imu, t.gnss, at_truth).loglik;
  EXPECT_GT(r.loglik, r.loglik_start);
  // Up to the optimiser's stopping rule (an expected further gain below 1e-3).
  EXPECT_GE(r.loglik, truth - 1e-3) << "truth " << truth << ", tuned " << r.loglik;
  EXPECT_EQ(r.gyro.to_string().substr(0, 3), "WN(");
  // Each white-noise variance ends nearer the truth than it started (log distance).
  const auto dist = [](double a, double b) { return std::abs(std::log(a / b)); };
  EXPECT_LT(dist(r.accel[0].values()(0), 1e-3), dist(1e-2, 1e-3)) << r.accel.to_string();
  EXPECT_LT(dist(r.gyro[0].values()(0), 1e-6), dist(1e-5, 1e-6)) << r.gyro.to_string();
  EXPECT_EQ(calls + 1, r.evaluations);  // every evaluation but the start's is reported
  EXPECT_GT(r.evaluations, 10);
}

// `nav tune --start` turns a bias-instability read-off into a GM with T_c = τ_B/1.89 and σ_gm =
// B·0.664/0.618 (apps/latent/nav_tune_command.cpp): the first-order GM's Allan deviation peaks at
// 0.618 σ_gm near τ = 1.89 T_c. Checked on the model's own AV (T_c = 100 s at 100 Hz, τ on a grid
// of 0.1 % steps): peak within 0.5 % of 0.618 σ, at τ within 1 % of 1.89 T_c.
TEST(NavTune, TheStartsGaussMarkovPeakRule) {
  const auto gm = at_100hz("GM(beta=0.01,sigma2_gm=1)");
  std::vector<double> n;
  for (double tau = 50; tau < 500; tau *= 1.001) n.push_back(tau * 100);
  const Eigen::VectorXd av = gm.allan_variance(n);
  Eigen::Index k = 0;
  const double peak = std::sqrt(av.maxCoeff(&k));
  EXPECT_NEAR(peak / 0.618, 1.0, 5e-3);
  EXPECT_NEAR(n[static_cast<std::size_t>(k)] / 100 / (1.89 * 100), 1.0, 1e-2);
}

TEST(NavTune, RefusesNoStartAModelWithoutValuesAndNoFix) {
  const auto m = at_100hz("WN(sigma2=1e-6)");
  const Training t = training(m, at_100hz("WN(sigma2=1e-4)"), 1);
  TuneOptions o = options();
  EXPECT_THROW(tune(t.initial, t.imu, t.gnss, o), InvalidArgument);
  o.gyro_start = process::Model::parse("WN");
  EXPECT_THROW(tune(t.initial, t.imu, t.gnss, o), InvalidArgument);
  o.gyro_start = m;
  EXPECT_THROW(tune(t.initial, t.imu, {}, o), InvalidArgument);
}

}  // namespace
}  // namespace latent::nav
