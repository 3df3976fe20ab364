// GMWM at the edges of the Gauss–Markov domain (issue 3): a GM whose β → 0 (random constant /
// RW over the record), β → ∞ (white noise) or σ²_gm → 0 is reported at a bound, and the rest of
// the fit (optimal Ω, intervals of the other parameters) stays usable. Series ≤ 2^15: fast.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gmwm_test_util.hpp"
#include "latent/core/random.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/objective.hpp"
#include "latent/gmwm/wv_covariance.hpp"
#include "latent/process/model.hpp"

namespace {

using latent::Status;
using latent::gmwm::Options;
using latent::process::Model;

using latent::testing::simulate;

const latent::gmwm::ParameterEstimate& param(const latent::gmwm::Fit& f, const std::string& n) {
  for (const auto& p : f.parameters) {
    if (p.name == n) return p;
  }
  ADD_FAILURE() << "no parameter " << n;
  return f.parameters.front();
}

void dump(const latent::gmwm::Fit& f) {  // on failure only: what the fit did
  std::string s = std::string(latent::to_string(f.status)) + ": " + f.message + "\n";
  for (const auto& p : f.parameters) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %s = %.4g [%.4g, %.4g]%s\n", p.name.c_str(), p.value,
                  p.ci_low, p.ci_high, p.at_bound ? " at_bound" : "");
    s += buf;
  }
  std::fputs(s.c_str(), stderr);
}

Options optimal() {
  Options o;
  o.weights = latent::gmwm::Weights::optimal;
  return o;
}

// The analytic V must stay finite with a positive diagonal when φ = e^{−βΔt} rounds to 1 or 0:
// before the fix σ²_gm(1 − φ²) cancelled to 0 and S_D(0) was 0/0 = NaN (the real-data failure
// "the covariance of the WV at the first-step fit has a non-positive diagonal").
TEST(GmwmDegenerate, WvCovarianceFiniteAtGmLimits) {
  for (const char* text :
       {"WN(sigma2=1)+GM(beta=6e-58,sigma2_gm=1e52)", "WN(sigma2=1)+GM(beta=2.2e47,sigma2_gm=0.5)",
        "WN(sigma2=1)+GM(beta=1e-300,sigma2_gm=1e-3)"}) {
    const Model m = Model::parse(text);
    const Eigen::MatrixXd V = latent::gmwm::model_wv_covariance(m, 12, 1 << 14, 1, 12);
    ASSERT_TRUE(V.allFinite()) << text;
    EXPECT_TRUE((V.diagonal().array() > 0).all()) << text;
    EXPECT_TRUE(latent::gmwm::inverse_weights(V).ok) << text;
  }
  // β → ∞: the GM is WN of variance σ²_gm (φ < e^{-50}), so V equals that of WN(1.5) to rounding
  // (1e-9: the quadrature is the same, only summation order differs).
  const Eigen::MatrixXd Vg = latent::gmwm::model_wv_covariance(
      Model::parse("WN(sigma2=1)+GM(beta=2.2e47,sigma2_gm=0.5)"), 10, 1 << 14, 1, 10);
  const Eigen::MatrixXd Vw =
      latent::gmwm::model_wv_covariance(Model::parse("WN(sigma2=1.5)"), 10, 1 << 14, 1, 10);
  EXPECT_LT((Vg - Vw).norm(), 1e-9 * Vw.norm());
  // β → 0 with σ²_gm(1 − φ²) = γ² fixed: the GM's increments are a RW's (MATHS 1), so V equals
  // that of WN + RW(γ²) (relative 1e-6: the GM's φ differs from 1 by 1e-40, far below that).
  const Eigen::MatrixXd Vr = latent::gmwm::model_wv_covariance(
      Model::parse("WN(sigma2=1)+GM(beta=1e-40,sigma2_gm=5e35)"), 10, 1 << 14, 1, 10);
  const Eigen::MatrixXd Vrw = latent::gmwm::model_wv_covariance(
      Model::parse("WN(sigma2=1)+RW(gamma2=1e-4)"), 10, 1 << 14, 1, 10);
  EXPECT_LT((Vr - Vrw).norm(), 1e-6 * Vrw.norm());
}

// Interval covers truth: the nominal 95 % interval of one replicate; a fixed seed, so this is a
// deterministic check that the interval is finite and sensible (one draw fails with prob. 5 %;
// the seed is fixed, not tuned: seed = 1 for every case below).
void expect_covers(const latent::gmwm::ParameterEstimate& p, double truth) {
  EXPECT_TRUE(std::isfinite(p.ci_low) && std::isfinite(p.ci_high)) << p.name;
  EXPECT_LE(p.ci_low, truth) << p.name;
  EXPECT_GE(p.ci_high, truth) << p.name;
  EXPECT_FALSE(p.at_bound) << p.name;
}

// WN+GM fitted to pure WN: the GM collapses (σ² → 0 or β → ∞).
TEST(GmwmDegenerate, GmOnPureWhiteNoiseIsAtBound) {
  const auto x = simulate("WN(sigma2=1)", 1 << 15, 1);
  const auto f = latent::gmwm::fit(x, Model::parse("WN+GM"), optimal(), 1.0);
  EXPECT_EQ(f.status, Status::at_bound) << f.message;
  EXPECT_TRUE(param(f, "GM.beta").at_bound || param(f, "GM.sigma2_gm").at_bound);
  EXPECT_NE(f.message.find("GM"), std::string::npos) << f.message;
  expect_covers(param(f, "WN.sigma2"), 1.0);
  if (::testing::Test::HasFailure()) dump(f);
}

// WN+GM+GM where the data hold one GM: the second collapses, the others keep covering intervals.
TEST(GmwmDegenerate, SecondGmCollapses) {
  const auto x = simulate("WN(sigma2=1)+GM(beta=0.02,sigma2_gm=2)", 1 << 15, 1);
  const auto f = latent::gmwm::fit(x, Model::parse("WN+GM+GM"), optimal(), 1.0);
  EXPECT_EQ(f.status, Status::at_bound) << f.message;
  const bool b1 = param(f, "GM[1].beta").at_bound || param(f, "GM[1].sigma2_gm").at_bound;
  const bool b2 = param(f, "GM[2].beta").at_bound || param(f, "GM[2].sigma2_gm").at_bound;
  EXPECT_TRUE(b1 != b2) << "exactly one GM should be degenerate";
  const std::string live = b1 ? "GM[2]" : "GM[1]";
  // Which way the spare GM collapses depends on the last bits of the optimisation (Release and
  // ASan builds differ): σ²_gm → 0 leaves WN alone, β → ∞ makes the spare GM a second white noise,
  // whose variance the fit then counts in WN (only the sum is identified). Either way WN's
  // interval is that of the data's white noise.
  if (f.message.find("behaves as white noise") != std::string::npos) {
    EXPECT_NE(f.message.find("is counted in WN"), std::string::npos) << f.message;
  }
  expect_covers(param(f, "WN.sigma2"), 1.0);
  expect_covers(param(f, live + ".beta"), 0.02);
  expect_covers(param(f, live + ".sigma2_gm"), 2.0);
  if (::testing::Test::HasFailure()) dump(f);
}

// A GM that is white noise (βΔt = 1e3 > 50: φ = e^{−1000}) next to a WN: only σ²_WN + σ²_gm is
// identified. The fit moves the GM's variance into WN, so WN's interval is the noise density's,
// and holds the GM at a bound. Started there (use_start): the optimiser cannot move β (∂ν/∂β = 0).
TEST(GmwmDegenerate, WhiteNoiseGmIsCountedInWn) {
  const auto x = simulate("WN(sigma2=1)", 1 << 15, 1);
  Options opt = optimal();
  opt.use_start = true;
  const auto f =
      latent::gmwm::fit(x, Model::parse("WN(sigma2=0.4)+GM(beta=1000,sigma2_gm=0.6)"), opt, 1.0);
  EXPECT_EQ(f.status, Status::at_bound) << f.message;
  EXPECT_NE(f.message.find("GM: its WV differs from a white noise's"), std::string::npos)
      << f.message;
  EXPECT_NE(f.message.find("is counted in WN"), std::string::npos) << f.message;
  EXPECT_TRUE(param(f, "GM.beta").at_bound);
  EXPECT_LT(param(f, "GM.sigma2_gm").value, 1e-200);
  expect_covers(param(f, "WN.sigma2"), 1.0);
  // Its SE is the one of WN alone: relative √(2/N) at N = 2^15 (the Haar WV's level 1 carries
  // almost all the information), within 30 %.
  EXPECT_NEAR(param(f, "WN.sigma2").se, std::sqrt(2.0 / (1 << 15)),
              0.3 * std::sqrt(2.0 / (1 << 15)));
  // ν(θ̂) is that of the WN alone.
  EXPECT_LT((f.fitted_wv_components.col(1).array() / f.fitted_wv.array()).maxCoeff(), 1e-200);
  if (::testing::Test::HasFailure()) dump(f);
}

// WN+GM fitted to the noise-free WV of WN+RW: any finite β bends the GM's WV away from the RW
// line at the coarse scales, so the optimum is β → 0 (correlation time ≫ record).
TEST(GmwmDegenerate, GmMimickingRandomWalkIsAtBound) {
  const auto x = simulate("WN(sigma2=1)+RW(gamma2=1e-3)", 1 << 15, 1);
  auto wv = latent::variance::wavelet_variance(x);
  const std::vector<double> taus(wv.scales.data(), wv.scales.data() + wv.scales.size());
  wv.variance = Model::parse("WN(sigma2=1)+RW(gamma2=1e-3)").wavelet_variance(taus);
  const auto f = latent::gmwm::fit(wv, Model::parse("WN+GM"), optimal());
  EXPECT_EQ(f.status, Status::at_bound) << f.message;
  EXPECT_TRUE(param(f, "GM.beta").at_bound);
  EXPECT_NE(f.message.find("random constant"), std::string::npos) << f.message;
  expect_covers(param(f, "WN.sigma2"), 1.0);
  if (::testing::Test::HasFailure()) dump(f);
}

}  // namespace

TEST(GmwmDegenerate, NegligibleDriftIsAtBoundNotAHugeInterval) {
  // Example 6's model at N = 1e3 (a series where the drift collapses): the fitted
  // ω ≈ 3e-10 contributes < 1e-6 of ν̂ at every level and ∂ν/∂ω = ω τ²/8 ≈ 0 there, so a sandwich
  // interval for it is meaningless (it was ±3.9e3 with status ok). It must be reported at a bound
  // with a one-sided interval from 0, and the WN and AR1 intervals must stay finite.
  // The series of `latent simulate --seed 78` (column 0 draws from Rng(seed, 0)).
  const auto x =
      simulate("DR(omega=5e-5)+WN(sigma2=1)+AR1(phi=0.6,sigma2=0.1)", 1000, latent::Rng(78, 0)());
  Options opt;
  opt.weights = latent::gmwm::Weights::optimal;
  const auto f = latent::gmwm::fit(x, Model::parse("DR+WN+AR1"), opt, 1.0);
  // The precondition of the case (if the simulator's streams ever change, pick another seed).
  ASSERT_LT(std::abs(param(f, "DR.omega").value), 1e-8) << "drift did not collapse on this series";
  // at_bound, converged: on the log ω² scale the optimiser reaches ω ≈ 0 in a few steps (on the ω
  // scale it crept there until Ceres's iteration limit, status not_converged).
  EXPECT_EQ(f.status, Status::at_bound) << f.message;
  EXPECT_LT(f.diagnostics.iterations, 200) << f.diagnostics.termination;
  EXPECT_TRUE(param(f, "DR.omega").at_bound);
  EXPECT_NE(f.message.find("DR: negligible"), std::string::npos) << f.message;
  // One-sided interval from 0 (ω² scale, upper bound by test inversion), covering the truth.
  EXPECT_EQ(param(f, "DR.omega").ci_low, 0.0);
  EXPECT_TRUE(std::isfinite(param(f, "DR.omega").ci_high));
  EXPECT_GT(param(f, "DR.omega").ci_high, 5e-5);
  for (const char* n : {"WN.sigma2", "AR1.phi", "AR1.sigma2"}) {
    EXPECT_FALSE(param(f, n).at_bound) << n;
    EXPECT_TRUE(std::isfinite(param(f, n).ci_low) && std::isfinite(param(f, n).ci_high)) << n;
  }
  if (HasFailure()) dump(f);
}
