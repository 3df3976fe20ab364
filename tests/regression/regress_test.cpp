// regress(): OLS, GMWMX and GMWMX-2 against dense computations, recovery on simulated series, and
// bad input.
#include "latent/regression/regress.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "latent/core/error.hpp"
#include "latent/process/model.hpp"

namespace latent::regression {
namespace {

using ::testing::HasSubstr;

struct Simulated {
  std::vector<double> t, y;
};

// Daily series: 2 mm/yr trend, 3 mm annual, a 5 mm step, plus `noise`; `gap_every` drops days.
Simulated simulate(const std::string& noise, int days, std::uint64_t seed, int gap_every = 0) {
  const auto m = process::Model::parse(noise);
  std::vector<double> e(static_cast<std::size_t>(days));
  m.simulate(seed, e);
  Simulated s;
  const double t0 = 55000.0, tmid = t0 + (days - 1) / 2.0;
  for (int k = 0; k < days; ++k) {
    if (gap_every > 0 && k % gap_every == 3) continue;
    const double t = t0 + k;
    s.t.push_back(t);
    s.y.push_back(0.01 + 2e-3 / 365.25 * (t - tmid) + 3e-3 * std::sin(2 * M_PI * t / 365.25) +
                  (t >= t0 + days / 3 ? 5e-3 : 0.0) + e[static_cast<std::size_t>(k)]);
  }
  return s;
}

TrajectoryModel trajectory(int days) {
  TrajectoryModel m;
  m.seasonal = 1;
  m.steps_mjd = {55000.0 + days / 3};
  return m;
}

TEST(Design, ColumnsNamesAndGrid) {
  const auto s = simulate("WN(1e-6)", 400, 1, 10);
  const auto d = build_design(s.t, s.y, trajectory(400));
  ASSERT_EQ(d.X.cols(), 5);
  EXPECT_EQ(d.names[0], "intercept");
  EXPECT_EQ(d.names[1], "trend");
  EXPECT_EQ(d.units[1], "m/day");
  EXPECT_EQ(d.names[2], "annual_sin");
  EXPECT_EQ(d.names[4], "step_55133");
  EXPECT_EQ(d.grid_mjd.size(), 400u);
  EXPECT_EQ(d.n_observed, 360u);
  EXPECT_NEAR(d.missing_fraction(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(d.t_ref_mjd, 55000.0 + 399 / 2.0);
  for (Eigen::Index i = 0; i < d.X.rows(); ++i)
    if (!d.observed[static_cast<std::size_t>(i)]) {
      EXPECT_TRUE(d.X.row(i).isZero());
    }
}

TEST(Regress, OlsIsLeastSquaresWithWhiteNoiseErrors) {
  const auto s = simulate("WN(1e-6)", 500, 2, 7);
  const auto d = build_design(s.t, s.y, trajectory(500));
  Options o;
  o.method = Method::ols;
  const auto r = regress(d, process::Model(), o);
  // Dense least squares on the observed rows.
  const Eigen::Index p = d.X.cols();
  const Eigen::MatrixXd XtX = d.X.transpose() * d.X;
  const Eigen::VectorXd b = XtX.lu().solve(d.X.transpose() * d.y);
  const double s2 = (d.y - d.X * b).squaredNorm() / (static_cast<double>(d.n_observed) - p);
  const Eigen::MatrixXd cov = s2 * XtX.inverse();
  for (Eigen::Index c = 0; c < p; ++c) {
    EXPECT_NEAR(r.beta(c), b(c), 1e-9 * (1 + std::abs(b(c))));
    EXPECT_NEAR(r.coefficients[static_cast<std::size_t>(c)].se, std::sqrt(cov(c, c)),
                1e-9 * std::sqrt(cov(c, c)));
  }
  EXPECT_TRUE(std::isnan(r.residuals(3)));  // day 3 is missing
}

TEST(Regress, GmwmxSandwichAndGlsMatchDenseAlgebra) {
  // Given γ̂ (whatever it is), Var(β̂_OLS) = A XᵀΣX A and the GLS estimate solve the dense systems.
  const auto s = simulate("WN(4e-7)+AR1(0.95,1e-7)", 300, 3, 11);
  const auto d = build_design(s.t, s.y, trajectory(300));
  for (Method method : {Method::gmwmx, Method::gmwmx2}) {
    Options o;
    o.method = method;
    const auto r = regress(d, process::Model::parse("WN+AR1"), o);
    ASSERT_EQ(r.noise.size(), 2u);
    const auto n = static_cast<Eigen::Index>(d.grid_mjd.size());
    Eigen::MatrixXd Sigma(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index l = 0; l < n; ++l) Sigma(i, l) = r.noise.autocovariance(std::abs(i - l));
    const Eigen::MatrixXd A = (d.X.transpose() * d.X).inverse();
    Eigen::MatrixXd expect;
    Eigen::VectorXd beta;
    if (method == Method::gmwmx) {
      expect = A * d.X.transpose() * Sigma * d.X * A;
      beta = A * d.X.transpose() * d.y;
    } else {
      std::vector<Eigen::Index> obs;
      for (Eigen::Index i = 0; i < n; ++i)
        if (d.observed[static_cast<std::size_t>(i)]) obs.push_back(i);
      const auto m = static_cast<Eigen::Index>(obs.size());
      Eigen::MatrixXd So(m, m), Xo(m, d.X.cols());
      Eigen::VectorXd yo(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        Xo.row(a) = d.X.row(obs[static_cast<std::size_t>(a)]);
        yo(a) = d.y(obs[static_cast<std::size_t>(a)]);
        for (Eigen::Index b = 0; b < m; ++b)
          So(a, b) = Sigma(obs[static_cast<std::size_t>(a)], obs[static_cast<std::size_t>(b)]);
      }
      const Eigen::MatrixXd SiX = So.llt().solve(Xo);
      expect = (Xo.transpose() * SiX).inverse();
      beta = expect * (SiX.transpose() * yo);
    }
    for (Eigen::Index a = 0; a < d.X.cols(); ++a) {
      EXPECT_NEAR(r.beta(a), beta(a), 1e-7 * (std::abs(beta(a)) + std::sqrt(expect(a, a))))
          << to_string(method);
      for (Eigen::Index b = 0; b < d.X.cols(); ++b)
        EXPECT_NEAR(r.beta_covariance(a, b), expect(a, b),
                    1e-7 * std::sqrt(expect(a, a) * expect(b, b)))
            << to_string(method);
    }
  }
}

TEST(Regress, NonStationaryNoiseCovarianceMatchesDense) {
  // RW: Cov(X_i, X_l) = γ² min(i, l) from the first grid day.
  const auto s = simulate("WN(1e-6)+RW(1e-8)", 250, 4, 13);
  const auto d = build_design(s.t, s.y, trajectory(250));
  const auto r = regress(d, process::Model::parse("WN+RW"));
  const auto n = static_cast<Eigen::Index>(d.grid_mjd.size());
  const double wn = r.noise[0].values()(0), rw = r.noise[1].values()(0);
  Eigen::MatrixXd Sigma(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index l = 0; l < n; ++l)
      Sigma(i, l) = rw * static_cast<double>(std::min(i, l)) + (i == l ? wn : 0.0);
  const Eigen::MatrixXd A = (d.X.transpose() * d.X).inverse();
  const Eigen::MatrixXd expect = A * d.X.transpose() * Sigma * d.X * A;
  // The intercept depends on the (arbitrary) start; the other coefficients do not.
  for (Eigen::Index a = 1; a < d.X.cols(); ++a)
    EXPECT_NEAR(r.beta_covariance(a, a), expect(a, a), 1e-8 * expect(a, a));
}

TEST(Regress, GmwmxRecoversTheNoiseAndTheTrend) {
  // 20 years of daily WN + AR1: the estimates lie within 4 of their standard errors of the truth
  // for 3 seeds (a failure rate of about 6e-5 per parameter and seed if the standard errors are
  // right), and the GMWMX trend standard error exceeds OLS's white-noise one.
  const double wn = 1e-6, phi = 0.98, s2 = 2e-8;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const auto s = simulate("WN(1e-6)+AR1(0.98,2e-8)", 7305, seed, 9);
    const auto d = build_design(s.t, s.y, trajectory(7305));
    const auto r = regress(d, process::Model::parse("WN+AR1"));
    ASSERT_EQ(r.status, Status::ok) << r.message;
    const double truth[] = {wn, phi, s2};
    for (int i = 0; i < 3; ++i) {
      const auto& e = r.noise_parameters[static_cast<std::size_t>(i)];
      EXPECT_LT(std::abs(e.value - truth[i]), 4 * e.se) << e.name << " seed " << seed;
      EXPECT_LE(e.ci_low, e.value);
      EXPECT_GE(e.ci_high, e.value);
    }
    const auto& trend = r.coefficients[1];
    EXPECT_EQ(trend.name, "trend");
    EXPECT_LT(std::abs(trend.value - 2e-3 / 365.25), 4 * trend.se) << seed;
    EXPECT_GT(trend.se, r.beta_ols_white_se(1));
    EXPECT_NEAR(r.missing_fraction, 812.0 / 7305.0, 1e-3);
  }
}

TEST(Regress, SeasonalAmplitudeAndPhase) {
  const auto s = simulate("WN(1e-8)", 1500, 5);
  const auto d = build_design(s.t, s.y, trajectory(1500));
  const auto r = regress(d, process::Model::parse("WN"));
  ASSERT_EQ(r.derived.size(), 2u);
  EXPECT_EQ(r.derived[0].name, "annual_amplitude");
  EXPECT_NEAR(r.derived[0].value, 3e-3, 5 * r.derived[0].se);
  EXPECT_NEAR(r.derived[1].value, 0.0, 5 * r.derived[1].se);  // a pure sine: phase 0
  EXPECT_EQ(r.derived[1].unit, "deg");
}

void expect_invalid(const std::function<void()>& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << what << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr(what));
  }
}

TEST(Regress, BadInputIsNamed) {
  const auto s = simulate("WN(1e-6)", 200, 6);
  TrajectoryModel annual;
  annual.seasonal = 1;
  expect_invalid(
      [&] {
        (void)build_design({s.t.data(), 5}, {s.y.data(), 5}, annual);
      },
      "too short");
  TrajectoryModel out = trajectory(200);
  out.steps_mjd = {56000.0};
  expect_invalid([&] { (void)build_design(s.t, s.y, out); }, "outside the span");
  std::vector<double> t = s.t;
  t[5] = t[4];
  expect_invalid([&] { (void)build_design(t, s.y, trajectory(200)); }, "must increase");
  t = s.t;
  t[5] = t[4] + 0.5;
  expect_invalid([&] { (void)build_design(t, s.y, trajectory(200)); }, "not on the 1-day grid");
  // Two steps inside one gap (all days missing between them): the same column twice.
  std::vector<double> t2, y2;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    if (k >= 80 && k < 120) continue;
    t2.push_back(s.t[k]);
    y2.push_back(s.y[k]);
  }
  TrajectoryModel gap;
  gap.seasonal = 0;
  gap.steps_mjd = {55090.0, 55100.0};
  expect_invalid([&] { (void)build_design(t2, y2, gap); }, "cannot be told apart");
  TrajectoryModel twice = trajectory(200);
  twice.steps_mjd.push_back(twice.steps_mjd[0]);
  expect_invalid([&] { (void)build_design(s.t, s.y, twice); }, "given twice");
  TrajectoryModel seasonal3 = trajectory(200);
  seasonal3.seasonal = 3;
  expect_invalid([&] { (void)build_design(s.t, s.y, seasonal3); }, "seasonal order 3");
  std::vector<double> ynan = s.y;
  ynan[7] = std::nan("");
  expect_invalid([&] { (void)build_design(s.t, ynan, trajectory(200)); }, "not finite");

  const auto d = build_design(s.t, s.y, trajectory(200));
  expect_invalid([&] { (void)regress(d, process::Model()); }, "noise model is empty");
  expect_invalid([&] { (void)regress(d, process::Model::parse("WN+DR")); }, "drift (DR)");
  expect_invalid([&] { (void)regress(d, process::Model::parse("WN+RC")); }, "intercept");
  expect_invalid([&] { (void)regress(d, process::Model::parse("WN+2*WN")); }, "not identifiable");
  expect_invalid([&] { (void)parse_method("mle2"); }, "expected gmwmx, gmwmx2, mle or ols");
  Options bad;
  bad.alpha = 1.5;
  expect_invalid([&] { (void)regress(d, process::Model::parse("WN"), bad); }, "alpha");
  TrajectoryModel none;
  none.seasonal = 0;
  const auto shortd = build_design({s.t.data(), 20}, {s.y.data(), 20}, none);
  expect_invalid([&] { (void)regress(shortd, process::Model::parse("WN+AR1+AR1")); },
                 "too few for the");
}

}  // namespace
}  // namespace latent::regression
