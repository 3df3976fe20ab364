// GMWM with the long-memory processes (PL, FL, MATERN): their increment spectra in the analytic
// WV covariance (wv_covariance.cpp) against their autocovariances, and fits of simulated series
// that recover the truth within the fit's own standard errors.
#include <gtest/gtest.h>

#include "testing/gauss_legendre.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "gmwm_test_util.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/wv_covariance.hpp"
#include "latent/process/model.hpp"

namespace {

using latent::process::Model;
constexpr double kPi = std::numbers::pi;

using latent::testing::GaussLegendre;

// 2∫_0^{½} S_Δ(f) cos(2πfh) df on geometric panels toward 0 (S_Δ ~ f^{p}, p ≥ ½, at 0: the
// panels below 2^{−50} contribute < 2^{−75}).
double increment_acov_from_spectrum(const Model& m, long h) {
  static const GaussLegendre gl(20);
  double s = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double b = std::ldexp(1.0, -k - 1), a = b / 2;
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a) * (h + 1) * 8.0)));
    const double w = (b - a) / pieces;
    for (int q = 0; q < pieces; ++q) {
      for (std::size_t i = 0; i < gl.x.size(); ++i) {
        const double f = a + q * w + 0.5 * w * (gl.x[i] + 1.0);
        s += 0.5 * w * gl.w[i] * latent::gmwm::increment_spectrum(m, f) * std::cos(2 * kPi * f * h);
      }
    }
  }
  return 2.0 * s;
}

TEST(GmwmPowerLaw, IncrementSpectraInvertToIncrementAutocovariances) {
  // γ_Δ(h) = ∫ S_Δ(f) cos(2πfh) df. PL: σ²(4 sin²πf)^{1+κ/2}; FL: σ²(4 sin²πf)^{½}; MATERN: 4
  // sin²(πf) times its aliased continuous spectrum (64 terms + Euler–Maclaurin tails, error
  // ~1e-10 of the tail at K = 64). The quadrature is accurate to ~1e-13; tolerance 1e-9·γ_Δ(0).
  // MATERN at α = 0.55 has the slowest-decaying aliases (|k|^{−1.1}): the tails carry most of
  // the sum there.
  for (const char* text :
       {"PL(kappa=-0.8,sigma2=1)", "PL(kappa=0.5,sigma2=2)", "FL(sigma2=0.3)",
        "MATERN(sigma2=1,lambda=0.3,alpha=1)", "MATERN(sigma2=2,lambda=1.5,alpha=0.55)",
        "MATERN(sigma2=1,lambda=0.05,alpha=2.5)"}) {
    const auto m = Model::parse(text);
    const double d0 = m.increment_autocovariance(0);
    for (long h : {0L, 1L, 2L, 5L, 12L}) {
      EXPECT_NEAR(increment_acov_from_spectrum(m, h), m.increment_autocovariance(h), 1e-9 * d0)
          << text << " h=" << h;
    }
  }
}

TEST(GmwmPowerLaw, MaternAtAlphaOneHasTheAr1Spectrum) {
  // α = 1 is an AR1 with φ = e^{−λ}, σ²_AR = σ²(1 − φ²): the aliased sum (terms ~k^{−2}) must
  // equal the AR1's closed-form spectrum; 1e-10 relative (Euler–Maclaurin tail remainder).
  const double la = 0.4, s2 = 1.3, phi = std::exp(-la);
  const auto mat = Model::parse("MATERN(sigma2=1.3,lambda=0.4,alpha=1)");
  const auto ar = Model::parse("AR1(phi=" + std::to_string(phi) + ",sigma2=1)");
  auto ar1 = ar;
  Eigen::VectorXd v(2);
  v << phi, s2 * (1 - phi * phi);
  ar1.set_values(v);
  for (double f : {1e-4, 0.01, 0.1, 0.25, 0.4, 0.5}) {
    const double a = latent::gmwm::increment_spectrum(mat, f);
    const double b = latent::gmwm::increment_spectrum(ar1, f);
    EXPECT_NEAR(a / b, 1.0, 1e-10) << f;
  }
}

struct FitCase {
  const char* truth;
  const char* model;
  std::size_t n;
};

TEST(GmwmPowerLaw, FitRecoversTheTruthWithinFourStandardErrors) {
  // Three seeds per model. |θ̂ − θ₀| < 4 se with se the fit's asymptotic standard error: for an
  // asymptotically normal estimator a miss has probability 6e-5 per parameter (≈ 25 checks).
  const FitCase cases[] = {
      {"WN(sigma2=1)+PL(kappa=-0.6,sigma2=0.05)", "WN+PL", 1u << 15},
      {"WN(sigma2=1)+PL(kappa=0.4,sigma2=3)", "WN+PL", 1u << 15},
      {"WN(sigma2=1)+FL(sigma2=0.02)", "WN+FL", 1u << 15},
      {"WN(sigma2=0.5)+MATERN(sigma2=1,lambda=0.05,alpha=1.5)", "WN+MATERN", 1u << 15},
  };
  for (const auto& c : cases) {
    const auto truth = Model::parse(c.truth);
    for (std::uint64_t seed : {11u, 12u, 13u}) {
      const auto x = latent::testing::simulate(c.truth, c.n, seed);
      const auto f = latent::gmwm::fit(x, Model::parse(c.model), {}, 1.0);
      ASSERT_EQ(f.parameters.size(), static_cast<std::size_t>(truth.values().size())) << c.truth;
      for (std::size_t i = 0; i < f.parameters.size(); ++i) {
        const auto& p = f.parameters[i];
        const double t = truth.values()(static_cast<Eigen::Index>(i));
        ASSERT_TRUE(std::isfinite(p.se) && p.se > 0)
            << c.truth << " " << p.name << " " << f.message;
        EXPECT_LT(std::abs(p.value - t), 4 * p.se)
            << c.truth << " seed " << seed << " " << p.name << " = " << p.value << " se " << p.se;
      }
    }
  }
}

}  // namespace
