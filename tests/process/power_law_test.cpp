// PL (power law), FL (flicker) and MATERN: autocovariance and Haar WV against independent
// computations (numerical integration of the PSD), limits (κ = 0 is WN, FL is PL at κ → −1),
// simulation moments, gradients, text forms and bad values.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "testing/gauss_legendre.hpp"

#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/process/model.hpp"
#include "process/circulant.hpp"
#include "process_test_util.hpp"

namespace latent::process {
namespace {

using testing::make;
using testing::rel_err;

constexpr double kPi = std::numbers::pi;

using latent::testing::GaussLegendre;

// ∫_0^{1/2} F(f) df for an F with an integrable power singularity F ~ c f^p (p > −1) at 0:
// geometric panels [2^{−k−2}, 2^{−k−1}] (each subdivided so that a cos(2π f h) or sin⁴(π f m)
// factor of frequency ≤ `freq` is resolved by 20 points), and the last piece [0, ε], ε = 2^{−62},
// from the leading term: ∫_0^ε c f^p df = c ε^{p+1}/(p + 1) (relative corrections O(ε²·freq²)).
template <class F>
double integrate_half(F&& f, double p, double c, double freq) {
  static const GaussLegendre gl(20);
  double s = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double b = std::ldexp(1.0, -k - 1), a = b / 2;
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a) * freq * 4.0)));
    const double w = (b - a) / pieces;
    for (int q = 0; q < pieces; ++q) {
      const double lo = a + q * w;
      for (std::size_t i = 0; i < gl.x.size(); ++i) {
        s += 0.5 * w * gl.w[i] * f(lo + 0.5 * w * (gl.x[i] + 1.0));
      }
    }
  }
  const double eps = std::ldexp(1.0, -61);
  return s + c * std::pow(eps, p + 1.0) / (p + 1.0);
}

// PL PSD σ²|2 sin πf|^κ (per cycle/sample on (−½, ½)).
double pl_psd(double kappa, double s2, double f) {
  return s2 * std::pow(2.0 * std::sin(kPi * f), kappa);
}

TEST(PowerLaw, AutocovarianceIsTheFourierIntegralOfThePsd) {
  // γ(h) = 2∫_0^{½} S(f) cos(2πfh) df; near 0, S ~ σ²(2πf)^κ. The quadrature (20-point panels
  // resolving the cosine, analytic leading term on [0, 2^{−61}]) is accurate to ~1e-13 relative;
  // tolerance 1e-10·γ(0) on every lag, and the recursion in semivariogram() (γ(0) − g(h)) is held
  // to the same.
  for (double kappa : {-0.95, -0.8, -0.4, 0.3, 0.5, 0.9}) {
    const double s2 = 1.7;
    auto p = make("PL", {kappa, s2});
    const double g0 = p->autocovariance(0);
    std::vector<double> g(51);
    p->semivariogram(g);
    for (long h : {0L, 1L, 2L, 3L, 7L, 20L, 50L}) {
      const double q =
          2.0 *
          integrate_half([&](double f) { return pl_psd(kappa, s2, f) * std::cos(2 * kPi * f * h); },
                         kappa, s2 * std::pow(2 * kPi, kappa), h + 1.0);
      EXPECT_NEAR(p->autocovariance(h), q, 1e-10 * g0) << "kappa=" << kappa << " h=" << h;
      EXPECT_NEAR(g0 - g[static_cast<std::size_t>(h)], q, 1e-10 * g0) << kappa << " h=" << h;
    }
    // Hosking's closed form at h = 0.
    EXPECT_LT(rel_err(g0, s2 * std::tgamma(1 + kappa) / std::pow(std::tgamma(1 + kappa / 2), 2)),
              1e-14);
  }
}

TEST(PowerLaw, WaveletVarianceIsTheIntegralOfPsdTimesHaarGain) {
  // ν(τ) = 2∫_0^{½} S(f)·4 sin⁴(πfm)/(τ² sin²(πf)) df (Haar filter ±1/τ, τ = 2m); near 0 the
  // integrand is ~ S(f)·4(πfm)⁴/(τ²(πf)²), i.e. c f^{κ+2}. Same quadrature; 1e-10 relative.
  for (double kappa : {-0.9, -0.5, 0.0, 0.4, 0.8}) {
    const double s2 = 0.3;
    auto p = make("PL", {kappa, s2});
    for (long m : {1L, 2L, 4L, 16L, 64L}) {
      const double tau = 2.0 * m;
      const double c =
          s2 * std::pow(2 * kPi, kappa) * 4 * std::pow(kPi * m, 4) / (tau * tau * kPi * kPi);
      const double q =
          2.0 * integrate_half(
                    [&](double f) {
                      const double a = std::sin(kPi * f * m), b = std::sin(kPi * f);
                      return pl_psd(kappa, s2, f) * 4 * a * a * a * a / (tau * tau * b * b);
                    },
                    kappa + 2.0, c, 2.0 * m);
      EXPECT_LT(rel_err(p->wavelet_variance(tau), q), 1e-10) << "kappa=" << kappa << " m=" << m;
    }
  }
}

TEST(PowerLaw, KappaZeroIsWhiteNoise) {
  auto p = make("PL", {0.0, 0.7});
  auto wn = make("WN", {0.7});
  EXPECT_EQ(p->autocovariance(0), 0.7);
  for (long h = 1; h < 10; ++h) EXPECT_EQ(p->autocovariance(h), 0.0);
  for (double tau : {2.0, 4.0, 64.0, 4096.0}) {
    EXPECT_LT(rel_err(p->wavelet_variance(tau), wn->wavelet_variance(tau)), 1e-13) << tau;
  }
}

TEST(Flicker, IncrementsAreThePowerLawRecursionAtKappaPlusOne) {
  // γ_Δ(0) = 4σ²/π, γ_Δ(h) = γ_Δ(h − 1)(h − 3/2)/(h + 1/2), run as printed: 1e-14 relative.
  const double s2 = 0.3;
  auto fl = make("FL", {s2});
  double g = 4 * s2 / kPi;
  for (long h = 0; h < 200; ++h) {
    if (h) g *= (h - 1.5) / (h + 0.5);
    EXPECT_LT(rel_err(fl->increment_autocovariance(h), g), 1e-13) << h;
    EXPECT_EQ(fl->increment_autocovariance(-h), fl->increment_autocovariance(h));
  }
  EXPECT_FALSE(fl->stationary());
  EXPECT_THROW(fl->autocovariance(0), InvalidArgument);
  // Its semivariogram against the direct double sum ½Σ_{a,b=1..h} γ_Δ(a − b): 1e-12 relative.
  std::vector<double> sv(41);
  fl->semivariogram(sv);
  for (long h = 1; h <= 40; ++h) {
    double v = 0.0;
    for (long a = 0; a < h; ++a)
      for (long b = 0; b < h; ++b) v += fl->increment_autocovariance(a - b);
    EXPECT_LT(rel_err(sv[static_cast<std::size_t>(h)], 0.5 * v), 1e-12) << h;
  }
}

TEST(Flicker, IsThePowerLawLimitAtKappaMinusOne) {
  // PL at κ = −1 + ε: ΔX = (1 − B)^{1/2 + ε/2} e, whose γ_Δ and ν differ from FL's by O(ε) (the
  // κ-derivative is finite at −1 for the increments). Checked as a limit: the gap at ε = 1e-5 is
  // 10× smaller than at ε = 1e-4 (within 10 %, i.e. first order) and below 1e-3 relative there.
  // PL's levels have variance ~ 1/ε, so its increments lose ~5 digits to cancellation: no
  // smaller ε.
  const double s2 = 2.0;
  auto fl = make("FL", {s2});
  for (double tau : {2.0, 8.0, 64.0, 1024.0}) {
    const double f = fl->wavelet_variance(tau);
    const double d4 = make("PL", {-1 + 1e-4, s2})->wavelet_variance(tau) - f;
    const double d5 = make("PL", {-1 + 1e-5, s2})->wavelet_variance(tau) - f;
    EXPECT_LT(std::abs(d4 / f), 1e-3) << tau;
    EXPECT_NEAR(d4 / d5, 10.0, 1.0) << tau;
  }
  for (long h : {0L, 1L, 5L}) {
    const double f = fl->increment_autocovariance(h);
    const double d4 = make("PL", {-1 + 1e-4, s2})->increment_autocovariance(h) - f;
    const double d5 = make("PL", {-1 + 1e-5, s2})->increment_autocovariance(h) - f;
    EXPECT_LT(std::abs(d4 / f), 1e-3) << h;
    EXPECT_NEAR(d4 / d5, 10.0, 1.0) << h;
  }
}

TEST(Matern, ExponentialAtAlphaOneAndVarianceAtZero) {
  // α = 1: ν = ½, x^{½}K_{½}(x) = √(π/2) e^{−x}, so γ(h) = σ² e^{−λ|h|} — AR1 with φ = e^{−λ} and
  // σ²_AR = σ²(1 − φ²); the WVs agree to 1e-12 relative (different code paths).
  const double s2 = 1.3, la = 0.2;
  auto m = make("MATERN", {s2, la, 1.0});
  const double phi = std::exp(-la);
  auto ar = make("AR1", {phi, s2 * (1 - phi * phi)});
  for (long h = 0; h < 30; ++h)
    EXPECT_LT(rel_err(m->autocovariance(h), s2 * std::exp(-la * h)), 1e-13) << h;
  for (double tau : {2.0, 8.0, 64.0, 1024.0, 65536.0})
    EXPECT_LT(rel_err(m->wavelet_variance(tau), ar->wavelet_variance(tau)), 1e-12) << tau;
  // α = 2: ν = 3/2, x^{3/2}K_{3/2}(x) = √(π/2)(1 + x)e^{−x}: γ = σ²(1 + λh)e^{−λh}.
  auto m2 = make("MATERN", {s2, la, 2.0});
  for (long h = 0; h < 30; ++h)
    EXPECT_LT(rel_err(m2->autocovariance(h), s2 * (1 + la * h) * std::exp(-la * h)), 1e-13) << h;
}

TEST(Matern, ContinuousInAlphaAcrossIntegerOrders) {
  // libstdc++'s std::cyl_bessel_k is off by ~1 % for x < 2 at orders within 1e-15 of an integer
  // (matern.cpp uses Boost's): γ must not jump between α = 2.5 (ν = 2) and the next double.
  auto a = make("MATERN", {1.0, 0.01, 2.5});
  auto b = make("MATERN", {1.0, 0.01, std::nextafter(2.5, 3.0)});
  for (long h : {1L, 10L, 100L})
    EXPECT_LT(rel_err(a->autocovariance(h), b->autocovariance(h)), 1e-13);
  EXPECT_LT(rel_err(a->wavelet_variance(262144), b->wavelet_variance(262144)), 1e-12);
}

// Replicate means of simulated series against the theory. R replicates of n samples; the
// statistics are averaged over replicates, and the bound is 5 standard errors of that average
// estimated from the replicates themselves (the replicates are iid, R = 400 makes the average
// close to normal): a false failure has probability ≈ 6e-7 per check (≈ 60 checks).
struct ReplicateStats {
  std::vector<double> sum, sum2;
  explicit ReplicateStats(std::size_t k) : sum(k, 0.0), sum2(k, 0.0) {}
  void add(std::size_t i, double v) {
    sum[i] += v;
    sum2[i] += v * v;
  }
  double mean(std::size_t i, int R) const { return sum[i] / R; }
  double se(std::size_t i, int R) const {
    const double m = mean(i, R);
    return std::sqrt(std::max(sum2[i] / R - m * m, 0.0) / (R - 1));
  }
};

// Mean of the squared Haar coefficients (±1/τ on the two halves) over every position: an unbiased
// estimator of ν(τ) for a series with stationary increments.
double haar_wv(const std::vector<double>& x, long m) {
  const long n = static_cast<long>(x.size()), tau = 2 * m;
  double s = 0.0;
  long count = 0;
  for (long t = 0; t + tau <= n; ++t) {
    double w = 0.0;
    for (long i = 0; i < m; ++i) w += x[t + m + i] - x[t + i];
    w /= static_cast<double>(tau);
    s += w * w;
    ++count;
  }
  return s / static_cast<double>(count);
}

TEST(Simulation, LongMemoryMomentsFromReplicates) {
  // Sample autocovariance (known mean 0, lags 0..n−1 including the far ones that a wrong
  // embedding would get wrong) and Haar WV at τ = 2..64 of R = 400 series of n = 256.
  const int R = 400;
  const std::size_t n = 256;
  const std::vector<long> lags = {0, 1, 2, 5, 20, 100, 255};
  const std::vector<long> ms = {1, 2, 4, 8, 16, 32};
  for (const char* text : {"PL(kappa=-0.8,sigma2=1)", "PL(kappa=0.5,sigma2=2)",
                           "MATERN(sigma2=1,lambda=0.1,alpha=2.5)", "FL(sigma2=1)"}) {
    SCOPED_TRACE(text);
    auto model = Model::parse(text);
    const auto& p = model[0];
    ReplicateStats acov(lags.size()), wv(ms.size());
    for (int r = 0; r < R; ++r) {
      std::vector<double> x(n, 0.0);
      Rng rng(20261225, static_cast<std::uint64_t>(r));
      p.simulate_add(rng, x);
      if (p.stationary()) {
        for (std::size_t k = 0; k < lags.size(); ++k) {
          double s = 0.0;
          for (std::size_t t = 0; t + lags[k] < n; ++t) s += x[t] * x[t + lags[k]];
          acov.add(k, s / static_cast<double>(n - lags[k]));
        }
      } else {
        EXPECT_EQ(x[0], 0.0);  // FL is cumulated from 0
        std::vector<double> dx(n - 1);
        for (std::size_t t = 1; t < n; ++t) dx[t - 1] = x[t] - x[t - 1];
        for (std::size_t k = 0; k < lags.size(); ++k) {
          if (lags[k] >= static_cast<long>(n) - 1) continue;
          double s = 0.0;
          for (std::size_t t = 0; t + lags[k] < dx.size(); ++t) s += dx[t] * dx[t + lags[k]];
          acov.add(k, s / static_cast<double>(dx.size() - lags[k]));
        }
      }
      for (std::size_t j = 0; j < ms.size(); ++j) wv.add(j, haar_wv(x, ms[j]));
    }
    for (std::size_t k = 0; k < lags.size(); ++k) {
      if (!p.stationary() && lags[k] >= static_cast<long>(n) - 1) continue;
      const double expect =
          p.stationary() ? p.autocovariance(lags[k]) : p.increment_autocovariance(lags[k]);
      EXPECT_NEAR(acov.mean(k, R), expect, 5 * acov.se(k, R)) << "lag " << lags[k];
    }
    for (std::size_t j = 0; j < ms.size(); ++j) {
      EXPECT_NEAR(wv.mean(j, R), p.wavelet_variance(2.0 * ms[j]), 5 * wv.se(j, R)) << "m " << ms[j];
    }
  }
}

TEST(Simulation, SmoothLongRangeMaternEmbeds) {
  // α = 9.9 with a range of 50 samples against n = 64: a circulant of size 128 is far from
  // non-negative definite (most negative eigenvalue −0.30 against ~1e-14 for rounding); the
  // embedding is sized until γ(M/2) is negligible. R = 200 replicates: E x_0² = σ² and
  // E x_0 x_63 = γ(63), each within 5 SE of the replicate mean (SE from the replicates).
  auto p = make("MATERN", {1.0, 0.02, 9.9});
  const int R = 200;
  ReplicateStats st(2);
  for (int r = 0; r < R; ++r) {
    std::vector<double> x(64, 0.0);
    Rng rng(4242, static_cast<std::uint64_t>(r));
    p->simulate_add(rng, x);
    st.add(0, x[0] * x[0]);
    st.add(1, x[0] * x[63]);
  }
  EXPECT_NEAR(st.mean(0, R), 1.0, 5 * st.se(0, R));
  EXPECT_NEAR(st.mean(1, R), p->autocovariance(63), 5 * st.se(1, R));
}

TEST(Simulation, CirculantRefusesANonDefiniteSequence) {
  // γ = (1, 0.9, −0.9, 0, …) is no autocovariance (the 3×3 Toeplitz matrix is indefinite): no
  // embedding size helps, and the error names the process and the eigenvalue.
  std::vector<double> x(16, 0.0);
  Rng rng(1);
  try {
    detail::simulate_circulant_add(
        rng, x,
        [](std::span<double> c) {
          std::fill(c.begin(), c.end(), 0.0);
          c[0] = 1.0;
          c[1] = 0.9;
          c[2] = -0.9;
        },
        "TEST");
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("TEST"), std::string::npos) << msg;
    EXPECT_NE(msg.find("non-negative definite"), std::string::npos) << msg;
  }
  for (double v : x) EXPECT_EQ(v, 0.0);  // nothing added
}

TEST(Simulation, SeededAndReproducible) {
  for (const char* text : {"PL(-0.8,1e-6)", "FL(1e-3)", "MATERN(1,0.1,1.5)"}) {
    auto m = Model::parse(text);
    std::vector<double> a(1000), b(1000), c(1000);
    m.simulate(7, a);
    m.simulate(7, b);
    m.simulate(8, c);
    EXPECT_EQ(a, b) << text;
    EXPECT_NE(a, c) << text;
  }
  // Short series (1 and 2 samples) are fine.
  for (std::size_t n : {1u, 2u, 3u}) {
    std::vector<double> x(n, 0.0);
    Rng rng(1);
    make("PL", {-0.5, 1.0})->simulate_add(rng, x);
    make("FL", {1.0})->simulate_add(rng, x);
    EXPECT_TRUE(std::isfinite(x[0]));
  }
}

// ν(τ)/σ² of PL in 80-bit arithmetic from Hosking's recursion (lag_sums.hpp's stationary form),
// for finite differences whose rounding does not swamp the comparison.
long double pl_unit_wv_ld(long double k, long m) {
  long double g = std::exp(std::lgamma(1 + k) - 2 * std::lgamma(1 + k / 2));
  const long double g0 = g, tau = 2.0L * m;
  long double s = 0;
  for (long h = 1; h < 2 * m; ++h) {
    g *= (h - 1 - k / 2) / (h + k / 2);
    s += g * static_cast<long double>(h <= m ? 2 * m - 3 * h : -(2 * m - h));
  }
  return g0 / tau + 2 * s / (tau * tau);
}

TEST(Gradient, KappaAndSigma2MatchCentralDifferences) {
  // Analytic ∂ν/∂κ (product rule on the recursion, digamma at h = 0) against a
  // Richardson-extrapolated central difference (4D(h/2) − D(h))/3 of an 80-bit evaluation, with
  // h = 1e-3·(1 − |κ|): truncation O(h⁴·ν⁽⁵⁾) (ν's κ-derivatives grow like ψ⁽ⁿ⁾(1 + κ) ~
  // n!/(1 + κ)^{n+1} near −1, hence the step shrinking with 1 − |κ|) ≲ 1e-10 relative, rounding
  // ≈ 1e-18/h. (In double the O(τ) sum cancels by up to τ^{|κ|} and leaves ≈ 2e-11·ν: a
  // double-precision difference at τ = 65536 would be the less accurate side.) Tolerance
  // 1e-7·(|∂ν/∂κ| + |ν|). σ² enters linearly: ∂ν/∂σ² = ν/σ² to rounding.
  for (double kappa : {-0.97, -0.9, -0.5, -1e-3, 0.0, 0.3, 0.9, 0.97}) {
    const double s2 = 0.4;
    auto p = make("PL", {kappa, s2});
    for (long m : {1L, 2L, 8L, 128L, 2048L, 32768L}) {
      const double tau = 2.0 * m;
      std::vector<double> J(2);
      const double nu = p->wavelet_variance(tau, J);
      auto at = [&](long double d) { return s2 * pl_unit_wv_ld(kappa + d, m); };
      const long double h = 1e-3L * (1 - std::abs(kappa));
      const long double d1 = (at(h) - at(-h)) / (2 * h), d2 = (at(h / 2) - at(-h / 2)) / h;
      const double fd = static_cast<double>((4 * d2 - d1) / 3);
      EXPECT_NEAR(J[0], fd, 1e-7 * (std::abs(J[0]) + std::abs(nu)))
          << "kappa=" << kappa << " tau=" << tau;
      EXPECT_LT(rel_err(nu, static_cast<double>(at(0))), 1e-9) << kappa << " " << tau;
      EXPECT_LT(rel_err(J[1], nu / s2), 1e-14);
    }
  }
  // FL: linear in σ².
  auto fl = make("FL", {0.25});
  std::vector<double> J(1);
  const double nu = fl->wavelet_variance(64.0, J);
  EXPECT_LT(rel_err(J[0], nu / 0.25), 1e-14);
}

TEST(Gradient, MaternLambdaAnalyticAndAlphaMatchDifferences) {
  // ∂ν/∂λ is analytic (d/dx[x^ν K_ν] = −x^ν K_{ν−1}), ∂ν/∂α a Richardson difference inside.
  // Reference: Richardson central differences in double with h = 1e-3 of the parameter
  // (truncation O(h⁴) ≈ 1e-12; rounding ≈ 1e-13·ν/h ≤ 1e-9·ν at these λ where nothing cancels
  // much). Tolerance 1e-7·(|∂ν| + |ν|/p), p the parameter. σ² is linear.
  for (const auto& v : std::vector<std::vector<double>>{
           {1.0, 0.3, 1.0}, {0.5, 0.05, 2.5}, {2.0, 1.5, 0.7}, {1.0, 0.2, 2.0}, {1.0, 0.1, 6.0}}) {
    auto p = make("MATERN", v);
    for (double tau : {2.0, 8.0, 64.0, 1024.0}) {
      std::vector<double> J(3);
      const double nu = p->wavelet_variance(tau, J);
      EXPECT_LT(rel_err(J[0], nu / v[0]), 1e-14);
      for (int i : {1, 2}) {
        auto at = [&](double d) {
          auto w = v;
          w[static_cast<std::size_t>(i)] += d;
          return make("MATERN", w)->wavelet_variance(tau);
        };
        const double h = 1e-3 * v[static_cast<std::size_t>(i)];
        const double d1 = (at(h) - at(-h)) / (2 * h), d2 = (at(h / 2) - at(-h / 2)) / h;
        const double fd = (4 * d2 - d1) / 3;
        EXPECT_NEAR(J[static_cast<std::size_t>(i)], fd,
                    1e-7 * (std::abs(fd) + nu / v[static_cast<std::size_t>(i)]))
            << p->to_string() << " tau=" << tau << " param " << i;
      }
    }
  }
}

TEST(Engineering, PowerLawFlickerMatern) {
  auto pl = make("PL", {-0.6, 2.0});
  const auto e = pl->engineering("m");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].name, "stationary_sigma");
  EXPECT_LT(rel_err(e[0].value, std::sqrt(pl->autocovariance(0))), 1e-15);
  EXPECT_EQ(e[0].unit, "m");
  EXPECT_EQ(e[1].name, "spectral_index");
  EXPECT_EQ(e[1].value, 0.6);
  const auto f = make("FL", {4.0})->engineering("m");
  EXPECT_EQ(f[0].value, 2.0);
  const auto m = make("MATERN", {9.0, 0.25, 1.5})->engineering("m");
  EXPECT_EQ(m[0].value, 3.0);
  EXPECT_EQ(m[1].name, "range");
  EXPECT_EQ(m[1].value, 4.0);
}

TEST(ModelText, ParseAndRoundTrip) {
  const auto m = Model::parse(
      "WN(1e-4)+PL(kappa=-0.8,sigma2=1e-6)+FL(sigma2=2e-3)+MATERN(sigma2=1,lambda=0.1,alpha=1.5)");
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[1].code(), "PL");
  EXPECT_EQ(m[1].values()[0], -0.8);
  EXPECT_EQ(m[3].values()[2], 1.5);
  const auto back = Model::parse(m.to_string());
  EXPECT_EQ(back.to_string(), m.to_string());
  for (Eigen::Index i = 0; i < m.values().size(); ++i) EXPECT_EQ(back.values()[i], m.values()[i]);
  // Positional values follow parameter_info(): PL(kappa, sigma2), MATERN(sigma2, lambda, alpha).
  const auto pos = Model::parse("PL(0.25,3)+MATERN(2,0.5,4)");
  EXPECT_EQ(pos[0].values()[0], 0.25);
  EXPECT_EQ(pos[1].values()[1], 0.5);
  EXPECT_EQ(Model::parse("pl+fl+matern").to_string(), "PL+FL+MATERN");
}

TEST(ModelText, BadValuesNameProcessParameterAndDomain) {
  struct Bad {
    const char* text;
    const char* process;
    const char* parameter;
    const char* domain;
  };
  for (const Bad& b : {Bad{"PL(kappa=1,sigma2=1)", "PL", "kappa", "(-1, 1)"},
                       Bad{"PL(kappa=-1,sigma2=1)", "PL", "kappa", "(-1, 1)"},
                       Bad{"PL(kappa=0.2,sigma2=-1)", "PL", "sigma2", "(0, inf)"},
                       Bad{"FL(sigma2=-1e-3)", "FL", "sigma2", "(0, inf)"},
                       Bad{"MATERN(sigma2=1,lambda=0.1,alpha=0.4)", "MATERN", "alpha", "(0.5, 10)"},
                       Bad{"MATERN(sigma2=1,lambda=0.1,alpha=10)", "MATERN", "alpha", "(0.5, 10)"},
                       Bad{"MATERN(sigma2=1,lambda=0,alpha=2)", "MATERN", "lambda", "(0, inf)"}}) {
    try {
      Model::parse(b.text);
      ADD_FAILURE() << b.text << " parsed";
    } catch (const InvalidArgument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(b.process), std::string::npos) << msg;
      EXPECT_NE(msg.find(b.parameter), std::string::npos) << msg;
      EXPECT_NE(msg.find(b.domain), std::string::npos) << msg;
    }
  }
  // Same through set_values.
  auto p = make_process("MATERN");
  Eigen::VectorXd v(3);
  v << 1.0, 0.1, 0.4;
  EXPECT_THROW(p->set_values(v), InvalidArgument);
}

TEST(StateSpace, NoFiniteStateIsAClearError) {
  for (const char* text : {"PL(-0.5,1)", "FL(1)", "MATERN(1,0.1,1.5)"}) {
    auto m = Model::parse(text);
    try {
      (void)m[0].discrete_block();
      ADD_FAILURE() << text;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("no finite-dimensional state-space form"),
                std::string::npos)
          << e.what();
    }
    EXPECT_THROW((void)m[0].continuous_block(), InvalidArgument) << text;
  }
}

TEST(WaveletVariance, LagSumProcessesNeedEvenIntegerScales) {
  for (const char* code : {"PL", "FL", "MATERN"}) {
    auto m = Model::parse(std::string(code) == "PL"   ? "PL(-0.5,1)"
                          : std::string(code) == "FL" ? "FL(1)"
                                                      : "MATERN(1,0.1,1.5)");
    EXPECT_THROW((void)m[0].wavelet_variance(3.0), InvalidArgument) << code;
    EXPECT_THROW((void)m[0].wavelet_variance(5.5), InvalidArgument) << code;
    EXPECT_NO_THROW((void)m[0].allan_variance(3.0)) << code;  // τ = 6
  }
}

}  // namespace
}  // namespace latent::process
