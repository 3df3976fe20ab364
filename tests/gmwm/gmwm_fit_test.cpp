// GMWM estimator (MATHS 4): determinism, order independence, quality of the optimum, closed form,
// gradients, statuses and bad input. Series are short (≤ 2^16) so the suite stays fast in Debug.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "gmwm_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/gmwm/closed_form.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/objective.hpp"
#include "latent/process/model.hpp"

namespace {

using latent::InvalidArgument;
using latent::gmwm::Options;
using latent::process::Model;

using latent::testing::simulate;

std::map<std::string, double> by_name(const latent::gmwm::Fit& f) {
  std::map<std::string, double> out;
  for (const auto& p : f.parameters) out[p.name] = p.value;
  return out;
}

TEST(GmwmFit, DeterministicAndIndependentOfComponentOrder) {
  const auto x = simulate("WN(sigma2=1)+GM(beta=0.05,sigma2_gm=0.5)+RW(gamma2=1e-5)", 1 << 15, 7);
  const auto a = latent::gmwm::fit(x, Model::parse("WN+GM+RW"), {}, 1.0);
  const auto b = latent::gmwm::fit(x, Model::parse("RW+WN+GM"), {}, 1.0);
  const auto c = latent::gmwm::fit(x, Model::parse("WN+GM+RW"), {}, 1.0);
  EXPECT_EQ(a.objective, b.objective);  // same canonical problem ⇒ bit-identical
  EXPECT_EQ(a.objective, c.objective);
  const auto na = by_name(a), nb = by_name(b);
  ASSERT_EQ(na.size(), 4u);  // WN σ², GM β and σ²_gm, RW γ²
  for (const auto& [name, v] : na) {
    ASSERT_TRUE(nb.count(name)) << name;
    EXPECT_EQ(v, nb.at(name)) << name;
  }
  // The output keeps the user's order.
  EXPECT_EQ(b.model[0].code(), "RW");
  EXPECT_EQ(b.model[1].code(), "WN");
}

TEST(GmwmFit, SeveralGaussMarkovAreLabelledByCorrelation) {
  const auto x =
      simulate("WN(sigma2=1)+AR1(phi=0.5,sigma2=0.5)+AR1(phi=0.995,sigma2=1e-3)", 1 << 15, 8);
  const auto f = latent::gmwm::fit(x, Model::parse("2*AR1+WN"), {}, 1.0);
  // MATHS 1: several AR1 are ordered by φ (the first in the text gets the smaller φ).
  EXPECT_LT(f.model[0].values()(0), f.model[1].values()(0));
}

// Objective reached from the automatic start ≤ objective reached from the true parameters.
struct TruthCase {
  const char* truth;
  const char* model;
  std::size_t n;
  std::uint64_t seed;
};

TEST(GmwmFit, AutomaticStartIsAtLeastAsGoodAsTruthStart) {
  const TruthCase cases[] = {
      {"WN(sigma2=1)+AR1(phi=0.99,sigma2=0.01)", "WN+AR1", 1 << 16, 1},
      {"WN(sigma2=1)+RW(gamma2=1e-4)+AR1(phi=0.9,sigma2=0.05)", "WN+RW+AR1", 1 << 16, 2},
      {"QN(q2=2)+WN(sigma2=1)+RW(gamma2=1e-4)+DR(omega=1e-4)", "QN+WN+RW+DR", 1 << 16, 3},
      {"DR(omega=5e-5)+WN(sigma2=1)+AR1(phi=0.6,sigma2=0.1)", "DR+WN+AR1", 1 << 16, 4},
      {"WN(sigma2=1)+GM(beta=0.2,sigma2_gm=0.3)+GM(beta=0.002,sigma2_gm=0.1)", "WN+2*GM", 1 << 16,
       5},
      // Series of the QN + WN + RW + DR Monte Carlo (gmwm_mc_test.cpp, replicate 64) on which the
      // drift collapsed in the automatic fit (objective 5.29 with the diagonal Ω, 11.83 with the
      // optimal Ω) while ω ≈ 5e-5 does better (4.60, 10.24): caught by the collapsed-drift
      // restart.
      {"QN(q2=2)+WN(sigma2=1)+RW(gamma2=1e-4)+DR(omega=1e-4)", "QN+WN+RW+DR", 100000, 3064},
  };
  for (const auto& c : cases) {
    const auto x = simulate(c.truth, c.n, c.seed);
    for (auto w : {latent::gmwm::Weights::diagonal, latent::gmwm::Weights::optimal}) {
      Options opt;
      opt.weights = w;
      opt.ci = latent::gmwm::Intervals::none;
      const auto automatic = latent::gmwm::fit(x, Model::parse(c.model), opt, 1.0);
      opt.use_start = true;
      // The same criterion for both: with two-step optimal weights Ω = V(θ̃)⁻¹ depends on the
      // first-step fit, whose last digits depend on the start (Ω differing by ~1e-9 moves the
      // objective by as much), so the truth-start fit minimises under the automatic fit's Ω.
      opt.weights = latent::gmwm::Weights::user;
      opt.omega = automatic.omega;
      Model truth = Model::parse(c.truth);
      const auto from_truth = latent::gmwm::fit(x, truth, opt, 1.0);
      // 1e-9 relative is the optimiser's stopping tolerance (function_tolerance 1e-15 per step,
      // accumulated), not a statistical allowance.
      EXPECT_LE(automatic.objective, from_truth.objective * (1 + 1e-9) + 1e-300)
          << c.model << " weights " << latent::gmwm::to_string(w);
    }
  }
}

TEST(GmwmFit, ClosedFormAgreesWithIterativeFitForLinearModels) {
  const auto x = simulate("WN(sigma2=1)+QN(q2=0.5)+RW(gamma2=1e-4)", 1 << 16, 21);
  Options opt;
  opt.ci = latent::gmwm::Intervals::none;
  const Model model = Model::parse("WN+QN+RW");
  const auto f = latent::gmwm::fit(x, model, opt, 1.0);
  ASSERT_EQ(f.status, latent::Status::ok) << f.message;
  std::vector<double> taus(f.wv.scales.data(), f.wv.scales.data() + f.wv.scales.size());
  const auto cf = latent::gmwm::closed_form_linear(model, taus, f.wv.variance, f.omega);
  ASSERT_EQ(cf.status, latent::Status::ok) << cf.message;
  for (Eigen::Index i = 0; i < f.theta.size(); ++i) {
    // Brief: closed form and iterative fit agree to 1e-8 relative (MATHS 4.9).
    EXPECT_NEAR(f.theta(i), cf.theta(i), 1e-8 * std::abs(cf.theta(i))) << i;
  }
}

TEST(GmwmObjective, GradientMatchesFiniteDifferences) {
  const auto x = simulate("WN(sigma2=1)+AR1(phi=0.9,sigma2=0.1)+RW(gamma2=1e-5)", 1 << 14, 31);
  const auto f = latent::gmwm::fit(x, Model::parse("WN+AR1+RW"), {}, 1.0);
  std::vector<double> taus(f.wv.scales.data(), f.wv.scales.data() + f.wv.scales.size());
  // Evaluate away from the optimum so the gradient is not ≈ 0.
  Model m = Model::parse("WN(sigma2=0.8)+AR1(phi=0.8,sigma2=0.2)+RW(gamma2=3e-5)");
  Eigen::VectorXd g;
  const double f0 = latent::gmwm::objective(m, taus, f.wv.variance, f.omega, &g);
  const Eigen::VectorXd theta = m.values();
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const double h = 1e-6 * std::abs(theta(i));
    Eigen::VectorXd tp = theta, tm = theta;
    tp(i) += h;
    tm(i) -= h;
    m.set_values(tp);
    const double fp = latent::gmwm::objective(m, taus, f.wv.variance, f.omega);
    m.set_values(tm);
    const double fm = latent::gmwm::objective(m, taus, f.wv.variance, f.omega);
    const double fd = (fp - fm) / (2 * h);
    // Central differences: truncation O(h²) and rounding ≈ 1e-16·f0/h; 1e-5 relative covers both.
    EXPECT_NEAR(g(i), fd, 1e-5 * std::abs(fd) + 1e-12 * f0) << i;
  }
}

TEST(GmwmFit, ResultIsCompleteAndIntervalsAreTwoSided) {
  const auto x = simulate("WN(sigma2=1)+AR1(phi=0.95,sigma2=0.02)", 1 << 15, 41);
  Options opt;
  opt.weights = latent::gmwm::Weights::optimal;
  const auto f = latent::gmwm::fit(x, Model::parse("WN+AR1"), opt, 100.0);
  EXPECT_EQ(f.status, latent::Status::ok) << f.message;
  ASSERT_EQ(f.parameters.size(), 3u);
  EXPECT_EQ(f.covariance.rows(), 3);
  EXPECT_EQ(f.fitted_wv.size(), f.wv.levels());
  EXPECT_EQ(f.fitted_wv_components.cols(), 2);
  EXPECT_TRUE(f.j_test.computed);
  EXPECT_EQ(f.j_test.dof, f.wv.levels() - 3);
  EXPECT_GE(f.j_test.p_value, 0.0);
  EXPECT_LE(f.j_test.p_value, 1.0);
  EXPECT_EQ(f.omega_kind, latent::gmwm::Weights::optimal);
  EXPECT_DOUBLE_EQ(f.rate_hz, 100.0);
  const double z = 1.959963984540054;  // Φ⁻¹(0.975): two-sided 95 % (MATHS 9)
  for (const auto& p : f.parameters) {
    EXPECT_LT(p.ci_low, p.value) << p.name;
    EXPECT_GT(p.ci_high, p.value) << p.name;
    EXPECT_GT(p.se, 0.0) << p.name;
  }
  // WN σ² is positive: interval on the log scale, log-symmetric with half-width z·SE/σ².
  const auto& wn = f.parameters[0];
  EXPECT_NEAR(std::log(wn.ci_high / wn.value), z * wn.se / wn.value, 1e-12);
  EXPECT_NEAR(std::log(wn.value / wn.ci_low), z * wn.se / wn.value, 1e-12);
  EXPECT_FALSE(f.engineering.empty());
  // Fitted WV is the sum of the component WVs.
  for (Eigen::Index j = 0; j < f.fitted_wv.size(); ++j) {
    EXPECT_NEAR(f.fitted_wv(j), f.fitted_wv_components.row(j).sum(), 1e-12 * f.fitted_wv(j));
  }
}

// Issue 3: intervals of bounded quantities stay inside their domain. Near-unit φ (long correlation
// times) is where a symmetric or log-scale delta interval of φ = e^{−β/f} crossed 1.
TEST(GmwmFit, IntervalsOfBoundedQuantitiesStayInTheirDomain) {
  struct Case {
    const char* truth;
    const char* model;
    double rate_hz;
    std::uint64_t seed;
    std::size_t n = 100000;
  };
  const Case cases[] = {
      {"WN(sigma2=1)+AR1(phi=0.999,sigma2=1e-3)", "WN+AR1", 1.0, 71},
      // β = 2e-4 /s at 1 Hz: φ = e^{−2e-4} ≈ 0.9998, T_c = 5000 samples (200 in the series). The
      // log-scale delta interval of φ gave [0.999728, 1.00004] here at 1e5 samples before the
      // fix. At 1e5 (20 correlation times) the GM's WV peak lies at the last levels, which have
      // fewer than 10 degrees of freedom and which the weak-identification check leaves out: β
      // is then weakly identified, with the whole domain as interval, which this test is not
      // about.
      {"WN(sigma2=1)+GM(beta=0.0002,sigma2_gm=0.1)", "WN+GM", 1.0, 1, 1000000},
      // 200 correlation times of the slow GM: at 1e5 samples (20) the split between the two GMs
      // is weakly identified (another minimum inside the joint confidence set), and the slow β's
      // interval is then the whole domain, which this test is not about.
      {"WN(sigma2=1)+GM(beta=0.02,sigma2_gm=0.2)+GM(beta=2,sigma2_gm=0.5)", "WN+2*GM", 100.0, 73,
       1000000},
  };
  for (const auto& c : cases) {
    Model truth = Model::parse(c.truth);
    truth.set_rate_hz(c.rate_hz);
    std::vector<double> x(c.n);
    truth.simulate(c.seed, x);
    // Asymptotic intervals with both Ω, and basic-bootstrap intervals (on the transformed scale,
    // mapped back) with the diagonal Ω.
    for (const auto ci : {latent::gmwm::Intervals::asymptotic, latent::gmwm::Intervals::bootstrap})
      for (const auto w : {latent::gmwm::Weights::diagonal, latent::gmwm::Weights::optimal}) {
        if (ci == latent::gmwm::Intervals::bootstrap && w != latent::gmwm::Weights::diagonal)
          continue;
        Options opt;
        opt.weights = w;
        opt.ci = ci;
        opt.bootstrap_replicates = 29;
        const auto f = latent::gmwm::fit(x, Model::parse(c.model), opt, c.rate_hz);
        const std::string where = std::string(c.truth) + " Ω " + std::string(to_string(w)) + " " +
                                  std::string(to_string(ci));
        for (const auto& p : f.parameters) {
          ASSERT_TRUE(std::isfinite(p.ci_low) && std::isfinite(p.ci_high)) << where << p.name;
          EXPECT_LE(p.ci_low, p.value) << where << p.name;
          EXPECT_GE(p.ci_high, p.value) << where << p.name;
          if (p.name.find("phi") != std::string::npos) {
            EXPECT_GT(p.ci_low, -1.0) << where << p.name;
            EXPECT_LT(p.ci_high, 1.0) << where << p.name;
          } else {
            EXPECT_GT(p.ci_low, 0.0) << where << p.name;  // every other parameter here is positive
          }
        }
        ASSERT_FALSE(f.engineering.empty()) << where;
        for (const auto& e : f.engineering) {
          const std::string what = where + " " + e.name;
          ASSERT_TRUE(std::isfinite(e.ci_low) && std::isfinite(e.ci_high)) << what;
          EXPECT_LE(e.ci_low, e.value) << what;
          EXPECT_GE(e.ci_high, e.value) << what;
          if (e.name == "phi") {
            EXPECT_GT(e.ci_low, 0.0) << what;  // GM φ = e^{−β/f} ∈ (0, 1)
            EXPECT_LT(e.ci_high, 1.0) << what;
          } else if (e.value > 0) {
            // Correlation time, β, σ, PSDs: positive quantities keep positive intervals.
            EXPECT_GT(e.ci_low, 0.0) << what;
          }
        }
      }
  }
}

TEST(GmwmFit, UnneededComponentIsReportedAtBound) {
  const auto x = simulate("WN(sigma2=1)", 1 << 14, 51);
  const auto f = latent::gmwm::fit(x, Model::parse("WN+DR+RW"), {}, 1.0);
  EXPECT_EQ(f.status, latent::Status::at_bound) << f.message;
  EXPECT_FALSE(f.message.empty());
  // The data are white noise: WN is estimated inside its domain; the drift and the random walk
  // are not in the data, and at least one of them is the parameter reported at its bound.
  int unneeded_at_bound = 0;
  for (const auto& p : f.parameters) {
    if (p.name.rfind("WN.", 0) == 0)
      EXPECT_FALSE(p.at_bound) << p.name;
    else if (p.at_bound)
      ++unneeded_at_bound;
  }
  EXPECT_GE(unneeded_at_bound, 1) << f.message;
}

TEST(GmwmFit, BootstrapIsIdenticalForAnyThreadCount) {
  const auto x = simulate("WN(sigma2=1)+RW(gamma2=1e-4)", 1 << 12, 61);
  Options opt;
  opt.ci = latent::gmwm::Intervals::bootstrap;
  opt.bootstrap_replicates = 16;
  opt.seed = 99;
  opt.threads = 1;
  const auto a = latent::gmwm::fit(x, Model::parse("WN+RW"), opt, 1.0);
  opt.threads = 2;
  const auto b = latent::gmwm::fit(x, Model::parse("WN+RW"), opt, 1.0);
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (std::size_t i = 0; i < a.parameters.size(); ++i) {
    EXPECT_EQ(a.parameters[i].ci_low, b.parameters[i].ci_low);
    EXPECT_EQ(a.parameters[i].ci_high, b.parameters[i].ci_high);
    EXPECT_LT(a.parameters[i].ci_low, a.parameters[i].ci_high);
  }
  opt.weights = latent::gmwm::Weights::bootstrap;
  const auto c = latent::gmwm::fit(x, Model::parse("WN+RW"), opt, 1.0);
  EXPECT_EQ(c.omega_kind, latent::gmwm::Weights::bootstrap);
  EXPECT_TRUE(c.omega.allFinite());
}

// With bootstrap intervals the drift keeps its asymptotic SE and interval, and so do its
// engineering quantities (docs/gmwm.md: the bootstrap is not consistent near ω = 0); the other
// parameters get bootstrap values.
TEST(GmwmFit, DriftKeepsAsymptoticIntervalUnderBootstrap) {
  const auto x = simulate("DR(omega=5e-4)+WN(sigma2=1)+AR1(phi=0.6,sigma2=0.1)", 1 << 14, 81);
  Options opt;
  opt.weights = latent::gmwm::Weights::optimal;
  const auto a = latent::gmwm::fit(x, Model::parse("DR+WN+AR1"), opt, 1.0);
  opt.ci = latent::gmwm::Intervals::bootstrap;
  opt.bootstrap_replicates = 19;
  opt.seed = 5;
  const auto b = latent::gmwm::fit(x, Model::parse("DR+WN+AR1"), opt, 1.0);
  ASSERT_EQ(a.parameters[0].name, "DR.omega");
  EXPECT_EQ(a.parameters[0].se, b.parameters[0].se);
  EXPECT_EQ(a.parameters[0].ci_low, b.parameters[0].ci_low);
  EXPECT_EQ(a.parameters[0].ci_high, b.parameters[0].ci_high);
  EXPECT_NE(a.parameters[1].ci_low, b.parameters[1].ci_low);  // WN: bootstrap interval
  ASSERT_EQ(a.engineering.size(), b.engineering.size());
  for (std::size_t e = 0; e < a.engineering.size(); ++e) {
    if (a.engineering[e].component != 0) continue;
    EXPECT_EQ(a.engineering[e].se, b.engineering[e].se) << a.engineering[e].name;
    EXPECT_EQ(a.engineering[e].ci_low, b.engineering[e].ci_low) << a.engineering[e].name;
    EXPECT_EQ(a.engineering[e].ci_high, b.engineering[e].ci_high) << a.engineering[e].name;
  }
}

TEST(GmwmFit, RobustResistsOutliers) {
  const std::string truth = "WN(sigma2=1)+AR1(phi=0.99,sigma2=0.01)";
  auto x = simulate(truth, 1 << 15, 71);
  // 1 % of samples replaced by gross errors (±30σ), deterministic positions.
  for (std::size_t i = 50; i < x.size(); i += 100) x[i] += (i % 200 == 50 ? 30.0 : -30.0);
  Options opt;
  const auto classical = latent::gmwm::fit(x, Model::parse("WN+AR1"), opt, 1.0);
  opt.robust = true;
  const auto robust = latent::gmwm::fit(x, Model::parse("WN+AR1"), opt, 1.0);
  EXPECT_TRUE(robust.wv.robust);
  // WN σ² = 1: the outliers add 0.01·900 = 9 to the classical variance at the small scales.
  const double wn_c = classical.theta(0), wn_r = robust.theta(0);
  EXPECT_GT(std::abs(wn_c - 1.0), 1.0);
  EXPECT_LT(std::abs(wn_r - 1.0), 0.5 * std::abs(wn_c - 1.0));
}

TEST(GmwmFit, BadInputThrowsWithClearMessage) {
  const auto x = simulate("WN(sigma2=1)", 1 << 10, 81);
  // Two WN: not identifiable (MATHS 1).
  EXPECT_THROW(latent::gmwm::fit(x, Model::parse("WN+WN"), {}, 1.0), InvalidArgument);
  EXPECT_THROW(Model::parse("WN+FOO"), InvalidArgument);  // unknown process
  // More parameters than levels: N = 32 gives J = 4 levels; WN+QN+RW+DR+AR1 has 6 parameters.
  std::vector<double> shortx(x.begin(), x.begin() + 32);
  try {
    latent::gmwm::fit(shortx, Model::parse("WN+QN+RW+DR+AR1"), {}, 1.0);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("parameters"), std::string::npos) << e.what();
  }
  std::vector<double> tiny(x.begin(), x.begin() + 3);
  EXPECT_THROW(latent::gmwm::fit(tiny, Model::parse("WN"), {}, 1.0), InvalidArgument);
  std::vector<double> constant(1000, 2.5);
  try {
    latent::gmwm::fit(constant, Model::parse("WN"), {}, 1.0);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("constant"), std::string::npos) << e.what();
  }
  auto with_nan = x;
  with_nan[17] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(latent::gmwm::fit(with_nan, Model::parse("WN"), {}, 1.0), InvalidArgument);
  Options bad;
  bad.alpha = 1.5;
  EXPECT_THROW(latent::gmwm::fit(x, Model::parse("WN"), bad, 1.0), InvalidArgument);
  Options nostart;
  nostart.use_start = true;
  EXPECT_THROW(latent::gmwm::fit(x, Model::parse("WN"), nostart, 1.0), InvalidArgument);
  Options user;
  user.weights = latent::gmwm::Weights::user;  // omega missing
  EXPECT_THROW(latent::gmwm::fit(x, Model::parse("WN"), user, 1.0), InvalidArgument);
  EXPECT_THROW(latent::gmwm::fit(x, Model::parse("WN"), {}, 0.0), InvalidArgument);  // rate
}

}  // namespace
