// calibrate_imu on simulated axes: the datasheet rows are the fit's engineering values in
// datasheet units, the model's bias instability matches its own AD, Kalibr folds the GMs.
#include "latent/calibrate/imu_calibration.hpp"

#include <cmath>
#include <numbers>
#include <span>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/units.hpp"

namespace latent::calibrate {
namespace {

AxisInput axis(const char* model, const char* name, Sensor s, char ax, std::uint64_t seed) {
  auto m = process::Model::parse(model);
  m.set_rate_hz(100);
  AxisInput in;
  in.series.samples.resize(1 << 16);
  m.simulate(seed, in.series.samples);
  in.series.rate_hz = 100;
  in.series.name = name;
  in.series.unit = std::string(si_unit(s));
  in.sensor = s;
  in.axis = ax;
  return in;
}

const DatasheetRow* find(const ImuCalibration& c, const std::string& col, const std::string& q) {
  for (const auto& r : c.datasheet)
    if (r.column == col && r.quantity == q) return &r;
  return nullptr;
}

TEST(ImuCalibration, DatasheetKalibrAndProgress) {
  const std::vector<AxisInput> axes = {
      axis("WN(1e-6)+GM(beta=0.05,sigma2_gm=1e-8)", "gx", Sensor::gyro, 'x', 1),
      axis("WN(1e-4)+RW(1e-12)", "ax", Sensor::accel, 'x', 2)};
  ImuCalibrationOptions opt;
  opt.maximal = process::Model::parse("WN+RW+GM");
  int calls = 0;
  opt.progress = [&](std::string_view, std::size_t, double) { ++calls; };
  const ImuCalibration c = calibrate_imu(axes, opt);
  ASSERT_EQ(c.axes.size(), 2u);
  // Per axis: "allan" at 0 and 1, then "select" once per candidate (WN+RW+GM: 7 candidates).
  EXPECT_GE(calls, 2 * (2 + 7));
  for (const auto& a : c.axes) {
    const auto& fit = a.selection.fit;
    const bool gyro = a.sensor == Sensor::gyro;
    // ARW / VRW: the fit's WN noise density × 60 (× 180/π for a gyro).
    const auto* n = find(c, a.column, gyro ? "angle_random_walk" : "velocity_random_walk");
    ASSERT_NE(n, nullptr);
    double nd = std::nan("");
    for (const auto& e : fit.engineering)
      if (e.name == "noise_density" && fit.model[e.component].code() == "WN") nd = e.value;
    const double k = gyro ? units::rad_to_deg * 60 : 60;
    ASSERT_TRUE(n->gmwm);
    EXPECT_DOUBLE_EQ(n->gmwm->value, nd * k);
    EXPECT_LT(n->gmwm->low, n->gmwm->value);
    EXPECT_GT(n->gmwm->high, n->gmwm->value);
    ASSERT_TRUE(n->allan);
    // The model's bias instability is its AD minimum over the octave τ / 0.664.
    std::vector<double> m(a.allan.m.begin(), a.allan.m.end());
    const Eigen::VectorXd av = fit.model.allan_variance(m);
    EXPECT_NEAR(a.model_bias_instability.value, std::sqrt(av.minCoeff()) / 0.664,
                1e-12 * a.model_bias_instability.value);
    const auto* b = find(c, a.column, "bias_instability");
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->unit, gyro ? "deg/h" : "µg");
    EXPECT_NEAR(
        b->gmwm->value,
        a.model_bias_instability.value * (gyro ? units::rad_to_deg * 3600 : 1e6 / units::g0),
        1e-9 * b->gmwm->value);
  }
  // The gyro's GM is found and gets a correlation time near 1/β = 20 s.
  const auto* tc = find(c, "gx", "correlation_time");
  ASSERT_NE(tc, nullptr);
  EXPECT_GT(tc->gmwm->value, 5.0);
  EXPECT_LT(tc->gmwm->value, 80.0);
  // Kalibr: noise density of the gyro's WN; its random walk is the folded GM: √(K² + 2βσ²_gm).
  const auto kal = kalibr_export(c);
  ASSERT_TRUE(kal);
  const auto& gfit = c.axes[0].selection.fit;
  double q = 0, k2 = 0;
  for (const auto& e : gfit.engineering) {
    if (e.name == "driving_psd") q += e.value;
    if (e.name == "rate_random_walk" && gfit.model[e.component].code() == "RW")
      k2 += e.value * e.value;
  }
  EXPECT_DOUBLE_EQ(kal->gyroscope_random_walk, std::sqrt(k2 + q));
  EXPECT_DOUBLE_EQ(kal->update_rate, 100.0);
  EXPECT_FALSE(kal->notes.empty());
  // One sensor only: no Kalibr file.
  ImuCalibration gyro_only;
  gyro_only.axes.push_back(c.axes[0]);
  EXPECT_FALSE(kalibr_export(gyro_only));
  EXPECT_THROW(calibrate_imu({}, opt), InvalidArgument);
}

}  // namespace
}  // namespace latent::calibrate

namespace latent::calibrate {
namespace {

gmwm::Fit fit_of(const char* text) {
  gmwm::Fit f;
  f.model = process::Model::parse(text);
  f.model.set_rate_hz(100);
  f.rate_hz = 100;
  f.theta = f.model.values();
  const auto p = f.theta.size();
  f.covariance = Eigen::MatrixXd::Zero(p, p);
  return f;
}

TEST(ImuCalibration, AGmFasterThanOneSampleCountsAsWhiteNoise) {
  // T_c = 5 ms < Δt = 10 ms: white on every Allan scale, density √(σ²(1+φ)/((1−φ)f)), the
  // sampled AR1's long-run variance (φ = e⁻², 1.31·σ² against the continuous 2σ²f/β = 1.0·σ²).
  auto f = fit_of("GM(beta=200,sigma2_gm=1e-4)+RW(gamma2=1e-12)");
  auto w = white_noise_density(f, 0.95);
  ASSERT_TRUE(w.found);
  const double phi = std::exp(-2.0), lrv = 1e-4 * (1 + phi) / (1 - phi);
  EXPECT_DOUBLE_EQ(w.value, std::sqrt(lrv / 100));
  // It is the model's own Allan deviation in the white-noise regime: AV(n)·τ at n = 1000 samples
  // (the RW's share there is γ²n/3·τ = 3e-8 of N² = 1.3e-6: negligible).
  {
    auto m = process::Model::parse("GM(beta=200,sigma2_gm=1e-4)");
    m.set_rate_hz(100);
    const double n = 1000;
    const double av = m.allan_variance(std::span<const double>(&n, 1))(0);
    EXPECT_NEAR(std::sqrt(av * n / 100) / w.value, 1.0, 2e-3);
  }
  ASSERT_EQ(w.folded_white.size(), 1u);
  EXPECT_TRUE(std::isnan(w.low));  // a zero covariance gives no interval
  // With a WN the densities add in power; its interval follows Cov(θ̂) by the delta method.
  f = fit_of("WN(sigma2=1e-4)+GM(beta=200,sigma2_gm=1e-4)");
  f.covariance(0, 0) = 1e-12;
  w = white_noise_density(f, 0.95);
  const double S = 1e-4 / 100 + lrv / 100;
  EXPECT_DOUBLE_EQ(w.value, std::sqrt(S));
  const double sd = 0.5 * (1.0 / 100) / S * 1e-6;  // ∂ln N/∂σ²_WN · SE
  EXPECT_NEAR(std::log(w.high / w.value), 1.959963984540054 * sd, 1e-9);
  // T_c = 20 ms > Δt: a correlated process, not white noise.
  EXPECT_FALSE(white_noise_density(fit_of("GM(beta=50,sigma2_gm=1e-4)"), 0.95).found);
}

}  // namespace
}  // namespace latent::calibrate
