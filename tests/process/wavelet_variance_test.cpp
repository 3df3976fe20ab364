// Theoretical Haar WV and AV of every process: MATHS §10 values, gradients, identities.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/process/conversions.hpp"
#include "latent/process/model.hpp"
#include "process_test_util.hpp"

namespace latent::process {
namespace {

using testing::make;
using testing::rel_err;

const std::vector<double> kTaus10 = {2, 4, 8, 16, 32, 64, 128, 256};  // MATHS §10 scales

struct Case10 {
  std::string code;
  std::vector<double> values;
  std::vector<double> expected;  // MATHS §10
};

// MATHS §10 prints 11 significant digits (or exact decimals): rounding ≤ 5e-11 relative, so
// the brief's 1e-9 relative tolerance has margin for the rounding of the table only.
constexpr double kTol10 = 1e-9;

TEST(WaveletVariance, Maths10Values) {
  const std::vector<Case10> cases = {
      {"AR1",
       {0.63, 1.0},
       {3.0674846626e-01, 3.2875000000e-01, 3.4205908982e-01, 2.8358049685e-01, 1.8359609073e-01,
        1.0295705454e-01, 5.4272863390e-02, 2.7835016432e-02}},
      {"AR1",
       {0.999, 1e-4},
       {2.5012507585e-05, 3.7487499409e-05, 6.8618875405e-05, 1.3371125867e-04, 2.6427388786e-04,
        5.2149788391e-04, 1.0180854389e-03, 1.9421436849e-03}},
      {"RW",
       {0.37},
       {9.25e-02, 1.3875e-01, 2.54375e-01, 4.971875e-01, 9.8859375e-01, 1.974296875, 3.9471484375,
        7.8935742188}},
      {"QN",
       {0.42},
       {6.3e-01, 1.575e-01, 3.9375e-02, 9.84375e-03, 2.4609375e-03, 6.15234375e-04,
        1.5380859375e-04, 3.8452148438e-05}},
      {"DR", {-2.3}, {1.3225, 5.29, 21.16, 84.64, 338.56, 1354.24, 5416.96, 21667.84}},
      {"MA1",
       {0.3, 1.0},
       {3.95e-01, 3.10e-01, 1.83125e-01, 9.859375e-02, 5.10546875e-02, 2.5966796875e-02,
        1.3093261719e-02, 6.5740966797e-03}},
      {"ARMA11",
       {0.3, 0.1, 1.0},
       {3.6153846154e-01, 3.1150000000e-01, 2.2298453750e-01, 1.3268298882e-01, 7.1754457308e-02,
        3.7230706156e-02, 1.8953722457e-02, 9.5614535735e-03}},
  };
  for (const auto& c : cases) {
    auto p = make(c.code, c.values);
    for (std::size_t j = 0; j < kTaus10.size(); ++j) {
      // MATHS §10's AR1(0.999, 1e-4) entries at τ = 2, 4, 8 carry the cancellation error of the
      // naive closed form (5e-8, 1.6e-8, 7e-9 relative; see Ar1NearOneExactSmallScales for the
      // exact values): they are held to 1e-7, all other entries to 1e-9.
      const bool naive = c.values.size() == 2 && c.values[0] == 0.999 && kTaus10[j] <= 8;
      EXPECT_LT(rel_err(p->wavelet_variance(kTaus10[j]), c.expected[j]), naive ? 1e-7 : kTol10)
          << p->to_string() << " tau=" << kTaus10[j] << " got " << p->wavelet_variance(kTaus10[j]);
    }
  }
}

TEST(WaveletVariance, Ar1NearOneExactSmallScales) {
  // Exact by hand from γ(h) = σ²φ^h/(1 − φ²) and the generic formula of MATHS §1.1:
  //   τ = 2: ν = (γ0 − γ1)/2 = σ²/(2(1 + φ));  τ = 4: ν = σ²(2 + φ)/8.
  // Only a few roundings separate these from the closed form: 1e-14 relative.
  for (double phi : {0.999, 0.9999, 0.99999999, 0.6}) {
    auto p = make("AR1", {phi, 1e-4});
    EXPECT_LT(rel_err(p->wavelet_variance(2.0), 1e-4 / (2.0 * (1.0 + phi))), 1e-14) << phi;
    EXPECT_LT(rel_err(p->wavelet_variance(4.0), 1e-4 * (2.0 + phi) / 8.0), 1e-14) << phi;
  }
}

TEST(WaveletVariance, WhiteNoiseClosedForm) {
  auto p = make("WN", {0.3});
  // MATHS §1.1: σ²/τ; exact in floating point up to one rounding.
  for (double tau : kTaus10) EXPECT_DOUBLE_EQ(p->wavelet_variance(tau), 0.3 / tau);
}

TEST(AllanVariance, Ar1UnitMarginalVarianceMaths10) {
  // MATHS §10: AV of a unit-variance AR1(φ = 0.3), n = 2..256; unit marginal variance means
  // σ² = 1 − φ². Printed with 9 decimals: tolerance half a unit of the last digit + 1e-12.
  const std::vector<double> n = {2, 4, 8, 16, 32, 64, 128, 256};
  const std::vector<double> expected = {0.523250000, 0.350727081, 0.203446388, 0.108896684,
                                        0.056242028, 0.028569436, 0.014396823, 0.007226438};
  auto p = make("AR1", {0.3, 1.0 - 0.09});
  for (std::size_t j = 0; j < n.size(); ++j) {
    EXPECT_NEAR(p->allan_variance(n[j]), expected[j], 5e-10 + 1e-12) << "n=" << n[j];
  }
}

// Points where every process is checked: gradients, generic formula, AV identities.
struct Point {
  std::string code;
  std::vector<double> values;
  double rate = 1.0;
};

std::vector<Point> all_points() {
  return {
      {"WN", {0.3}},
      {"WN", {1e-8}},
      {"QN", {0.42}},
      {"RW", {0.37}},
      {"RW", {1e-12}},
      {"DR", {-2.3}},
      {"DR", {4e-6}},
      {"AR1", {0.63, 1.0}},
      {"AR1", {0.999, 1e-4}},
      {"AR1", {0.9999, 1e-6}},
      {"AR1", {0.5, 2.0}},   // boundary between the direct and the stable form
      {"AR1", {0.51, 2.0}},  // just inside the stable form
      {"AR1", {0.2, 0.5}},
      {"AR1", {1e-3, 1.0}},
      {"AR1", {-0.5, 2.0}},
      {"AR1", {-0.9, 1.0}},
      {"GM", {6.9314718055994530942, 0.1333333333}, 10.0},
      {"GM", {0.01, 1e-6}, 100.0},
      {"GM", {50.0, 3.0}, 10.0},
      {"MA1", {0.3, 1.0}},
      {"MA1", {-0.8, 0.2}},
      {"ARMA11", {0.3, 0.1, 1.0}},
      {"ARMA11", {0.9, -0.4, 0.5}},  // stable (decomposed) form
      {"ARMA11", {0.999, 0.2, 1e-3}},
      {"ARMA11", {-0.6, 0.5, 2.0}},
      {"ARMA11", {0.7, -0.7, 1.0}},  // θ = −φ: white noise
      {"RC", {0.5}},
      {"BI", {1e-3, 0.01}, 100.0},
      {"BI", {2.0, 1.0}, 10.0},
      {"PL", {-0.9, 1e-2}},
      {"PL", {-0.3, 1.0}},
      {"PL", {0.5, 2.0}},
      {"FL", {0.3}},
      {"MATERN", {1.0, 0.3, 1.0}},
      {"MATERN", {0.5, 0.01, 2.5}},
      {"MATERN", {2.0, 1.5, 0.7}},
  };
}

// PL, FL, MATERN: the WV is a lag sum over τ = 2m with m an integer (lag_sums.hpp).
bool lag_sum_process(const std::string& code) {
  return code == "PL" || code == "FL" || code == "MATERN";
}

const std::vector<double> kTausWide = {2,    4,     8,     16,     32,      64, 128, 256, 1024,
                                       4096, 16384, 65536, 262144, 1048576, 3,  6,   12.0};

TEST(WaveletVariance, GradientMatchesCentralDifferences) {
  // Central difference in the unconstrained coordinate u (step h = 1e-4): truncation error
  // h²/6·|ν'''(u)| ≈ 2e-9·|ν| (ν and its u-derivatives are of one order of magnitude here) and
  // rounding ≈ 1e-16·|ν|/h = 1e-12·|ν|. Tolerance 1e-6·(|∂ν/∂u| + |ν|) is well above both and
  // far below the size of any real error (a wrong term changes the gradient by O(|ν|)).
  for (const auto& pt : all_points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    for (double tau : kTausWide) {
      if ((pt.code == "AR1" || pt.code == "ARMA11") && pt.values[0] < 0 &&
          std::fmod(tau, 2.0) != 0) {
        continue;  // φ^{τ/2} is not real
      }
      if (lag_sum_process(pt.code) && std::fmod(tau, 2.0) != 0) {
        EXPECT_THROW(p->wavelet_variance(tau), InvalidArgument);
        continue;
      }
      std::vector<double> J(p->size());
      const double nu = p->wavelet_variance(tau, J);
      const Eigen::VectorXd d = p->d_values_d_unconstrained();
      for (std::size_t i = 0; i < p->size(); ++i) {
        const double fd = testing::central_difference_u(
            *p, i, 1e-4, [&](const Process& q) { return q.wavelet_variance(tau); });
        const double an = J[i] * d[static_cast<Eigen::Index>(i)];
        EXPECT_NEAR(an, fd, 1e-6 * (std::abs(an) + std::abs(nu)))
            << p->to_string() << " tau=" << tau << " param " << i;
      }
    }
  }
}

TEST(WaveletVariance, MatchesGenericAutocovarianceFormula) {
  // MATHS §1.1 generic formula from γ(h), summed in O(n); independent of the closed forms.
  // Tolerance 1e-9 relative: the sum has n ≤ 512 terms of magnitude ≤ 3γ(0)·n, cancelling to ν;
  // for these points (φ ≤ 0.999) the lost digits are < 6 (bound checked by the 0.999 case).
  for (const auto& pt : all_points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    if (!p->stationary()) continue;
    for (long n = 1; n <= 512; n *= 2) {
      auto gamma = [&](long h) { return p->autocovariance(h); };
      double s = static_cast<double>(n) * (gamma(0) - gamma(n));
      for (long i = 1; i < n; ++i) s += i * (2.0 * gamma(n - i) - gamma(i) - gamma(2 * n - i));
      const double generic = s / (2.0 * n * n);
      EXPECT_LT(rel_err(p->wavelet_variance(2.0 * n), generic), 1e-9)
          << p->to_string() << " n=" << n;
    }
  }
}

TEST(AllanVariance, EqualsTwiceWaveletVarianceAtDoubleScale) {
  // MATHS §1.2: AV(n) = 2ν²(2n) exactly; closed-form AVs (WN, QN, RW, DR) are independent code,
  // so agreement to 1e-13 relative (a few roundings) checks both.
  for (const auto& pt : all_points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    for (double n : {1.0, 2.0, 4.0, 8.0, 64.0, 1024.0, 65536.0}) {
      if (pt.code == "RC") continue;  // AV ≡ 0: relative error undefined, checked below
      std::vector<double> Ja(p->size()), Jw(p->size());
      const double av = p->allan_variance(n, Ja);
      const double wv = p->wavelet_variance(2.0 * n, Jw);
      EXPECT_LT(rel_err(av, 2.0 * wv), 1e-13) << p->to_string() << " n=" << n;
      for (std::size_t i = 0; i < p->size(); ++i) {
        EXPECT_NEAR(Ja[i], 2.0 * Jw[i], 1e-13 * std::abs(2.0 * Jw[i])) << p->to_string();
      }
    }
  }
}

TEST(AllanVariance, Ar1ClosedFormOfMaths12) {
  // MATHS §1.2 AR1 closed form [n − 3φ − nφ² + 4φ^{n+1} − φ^{2n+1}]σ²/[n²(1 − φ)²(1 − φ²)],
  // evaluated directly (fine for φ away from 1), vs 2ν²(2n).
  for (double phi : {0.63, 0.3, -0.5, 0.9, 0.05}) {
    auto p = make("AR1", {phi, 1.7});
    for (double n : {1.0, 2.0, 3.0, 8.0, 100.0}) {
      const double cf =
          (n - 3 * phi - n * phi * phi + 4 * std::pow(phi, n + 1) - std::pow(phi, 2 * n + 1)) *
          1.7 / (n * n * (1 - phi) * (1 - phi) * (1 - phi * phi));
      EXPECT_LT(rel_err(p->allan_variance(n), cf), 1e-12) << "phi=" << phi << " n=" << n;
    }
  }
}

TEST(WaveletVariance, Ar1NearUnitRootApproachesRandomWalk) {
  // As φ → 1 with σ² fixed, AR1 tends to RW(γ² = σ²) at fixed τ; the difference is O(τ(1 − φ)).
  // With 1 − φ = 1e-12 and τ ≤ 1024 the relative gap is < 1e-8 (a naive evaluation of the MATHS
  // form loses every digit here).
  auto ar = make("AR1", {1.0 - 1e-12, 0.25});
  auto rw = make("RW", {0.25});
  for (double tau : {2.0, 8.0, 64.0, 1024.0}) {
    EXPECT_LT(rel_err(ar->wavelet_variance(tau), rw->wavelet_variance(tau)), 1e-8) << tau;
  }
}

TEST(WaveletVariance, GaussMarkovAr1RoundTripMaths10) {
  // MATHS §10: AR1(0.5, 0.1) ↔ GM(β = 6.9314718 1/s, σ²_gm = 0.1333333) at f = 10 Hz, printed to
  // 8 and 7 significant digits: tolerances are half a unit of the last printed digit.
  const auto gm = gauss_markov_from_ar1({0.5, 0.1}, 10.0);
  EXPECT_NEAR(gm.beta, 6.9314718, 5e-8);
  EXPECT_NEAR(gm.sigma2_gm, 0.1333333, 5e-8);
  const auto back = ar1_from_gauss_markov(gm, 10.0);
  EXPECT_NEAR(back.phi, 0.5, 1e-15);
  EXPECT_NEAR(back.sigma2, 0.1, 1e-15);
  // The two process types agree on WV at every scale (a few roundings apart).
  auto a = make("AR1", {0.5, 0.1});
  auto g = make("GM", {gm.beta, gm.sigma2_gm}, 10.0);
  for (double tau : kTausWide)
    EXPECT_LT(rel_err(g->wavelet_variance(tau), a->wavelet_variance(tau)), 1e-13);
  EXPECT_THROW(gauss_markov_from_ar1({-0.5, 0.1}, 10.0), InvalidArgument);
  EXPECT_THROW(ar1_from_gauss_markov({0.0, 0.1}, 10.0), InvalidArgument);
}

TEST(WaveletVariance, BadScaleAndMissingValues) {
  auto p = make("WN", {1.0});
  EXPECT_THROW(p->wavelet_variance(0.5), InvalidArgument);
  EXPECT_THROW(p->wavelet_variance(std::nan("")), InvalidArgument);
  auto q = make_process("AR1");
  EXPECT_THROW(q->wavelet_variance(2.0), InvalidArgument);
  auto neg = make("AR1", {-0.5, 1.0});
  EXPECT_THROW(neg->wavelet_variance(3.0), InvalidArgument);  // φ^{1.5} is not real
  EXPECT_THROW(make("ARMA11", {-0.5, 0.1, 1.0})->wavelet_variance(3.0), InvalidArgument);
  EXPECT_THROW(p->wavelet_variance(1.0), InvalidArgument);  // Haar needs τ ≥ 2
  EXPECT_EQ(make("RC", {1.0})->allan_variance(4.0), 0.0);
  std::vector<double> wrong(3);
  EXPECT_THROW(p->wavelet_variance(2.0, wrong), InvalidArgument);
}

TEST(ModelWaveletVariance, SumOfComponentsAndJacobianLayout) {
  auto m = Model::parse("WN(0.3)+QN(0.42)+RW(0.37)+DR(-2.3)+AR1(0.63,1)+GM(0.5,2)");
  m.set_rate_hz(10.0);
  Eigen::MatrixXd J;
  const auto nu = m.wavelet_variance(kTausWide, &J);
  ASSERT_EQ(J.rows(), static_cast<Eigen::Index>(kTausWide.size()));
  ASSERT_EQ(J.cols(), 8);  // 1 + 1 + 1 + 1 + 2 + 2 parameters
  const auto comps = m.wavelet_variance_components(kTausWide);
  for (std::size_t t = 0; t < kTausWide.size(); ++t) {
    double s = 0.0;
    std::size_t off = 0;
    for (std::size_t k = 0; k < m.size(); ++k) {
      std::vector<double> g(m[k].size());
      const double v = m[k].wavelet_variance(kTausWide[t], g);
      EXPECT_EQ(comps(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(k)), v);
      for (std::size_t i = 0; i < g.size(); ++i) {
        EXPECT_EQ(J(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(off + i)), g[i]);
      }
      off += g.size();
      s += v;
    }
    EXPECT_LT(rel_err(nu[static_cast<Eigen::Index>(t)], s), 1e-15);
  }
  Eigen::MatrixXd Ja;
  std::vector<double> n = {1, 2, 4, 8, 16};
  std::vector<double> two_n = {2, 4, 8, 16, 32};
  const auto av = m.allan_variance(n, &Ja);
  const auto wv2 = m.wavelet_variance(two_n);
  for (Eigen::Index i = 0; i < av.size(); ++i) EXPECT_LT(rel_err(av[i], 2.0 * wv2[i]), 1e-13);
}

}  // namespace
}  // namespace latent::process
