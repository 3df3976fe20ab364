// Properties written once and run for every process type: increments, simulation moments,
// state-space blocks, transforms, engineering values, determinism.
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "latent/core/error.hpp"
#include "latent/process/bias_instability.hpp"
#include "latent/process/conversions.hpp"
#include "latent/process/model.hpp"
#include "process_test_util.hpp"

namespace latent::process {
namespace {

using testing::make;
using testing::rel_err;

struct Point {
  std::string code;
  std::vector<double> values;
  double rate = 1.0;
};

std::vector<Point> points() {
  return {
      {"WN", {0.3}},
      {"QN", {0.42}},
      {"RW", {0.37}},
      {"DR", {-2.3}},
      {"AR1", {0.63, 1.0}},
      {"AR1", {0.95, 1e-2}},
      {"AR1", {-0.5, 2.0}},
      {"GM", {6.9314718055994530942, 0.1333333333}, 10.0},
      {"GM", {0.5, 2.0}, 10.0},
      {"MA1", {0.3, 1.0}},
      {"MA1", {-0.8, 0.2}},
      {"ARMA11", {0.3, 0.1, 1.0}},
      {"ARMA11", {0.9, -0.4, 0.5}},
      {"ARMA11", {-0.6, 0.5, 2.0}},
      {"RC", {0.5}},
      {"BI", {0.1, 0.5}, 10.0},
      {"PL", {-0.9, 1e-2}},  // strong long memory: γ(h) ~ h^{−0.1}
      {"PL", {-0.4, 1.0}},
      {"PL", {0.0, 0.5}},  // white noise
      {"PL", {0.5, 2.0}},  // anti-persistent
      {"FL", {0.3}},
      {"MATERN", {1.0, 0.3, 1.0}},  // exponential: AR1 with φ = e^{−0.3}
      {"MATERN", {0.5, 0.05, 2.5}},
      {"MATERN", {2.0, 1.5, 0.7}},
  };
}

// PL, FL and MATERN have no finite state (their blocks throw, tested in StateSpace below).
bool has_state_space(const std::string& code) {
  return code != "PL" && code != "FL" && code != "MATERN";
}

TEST(Increments, HaarWvFromIncrementAutocovariance) {
  // Independent route to ν(τ) for every process, stationary or not: with τ = 2m, the Haar
  // coefficient is W = Σ_{k=0}^{2m−2} c_k ΔX_{t−k}/τ, c_k = min(k + 1, 2m − 1 − k), so
  // ν = [Σ_{k,l} c_k c_l γ_Δ(k − l) + (μ_Δ m²)²]/τ². Agreement to 1e-10 relative (O(m²) terms).
  for (const auto& pt : points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    for (long m = 1; m <= 32; m *= 2) {
      const long L = 2 * m - 1;
      double s = 0.0;
      for (long k = 0; k < L; ++k) {
        for (long l = 0; l < L; ++l) {
          const double ck = static_cast<double>(std::min(k + 1, 2 * m - 1 - k));
          const double cl = static_cast<double>(std::min(l + 1, 2 * m - 1 - l));
          s += ck * cl * p->increment_autocovariance(k - l);
        }
      }
      const double mean = p->increment_mean() * static_cast<double>(m * m);
      const double tau = 2.0 * static_cast<double>(m);
      const double nu = (s + mean * mean) / (tau * tau);
      const double expect = p->wavelet_variance(tau);
      if (expect == 0.0) {
        EXPECT_NEAR(nu, 0.0, 1e-15) << p->to_string();
      } else {
        EXPECT_LT(rel_err(nu, expect), 1e-10) << p->to_string() << " m=" << m;
      }
    }
  }
}

TEST(Increments, HaarWvFromSemivariogram) {
  // The Haar coefficient is aᵀX with a = ±1/τ on the two halves (Σa = 0), so
  // ν(τ) = −Σ_{i,l} a_i a_l g(|i − l|) = −2 Σ_{h=1}^{τ−1} g(h) r(h)/τ², r(h) = 2 max(m − h, 0) −
  // min(h, 2m − h) (the lag-h autocorrelation count of the ±1 filter). A drift's deterministic
  // increment is not a variance: its ν is only its mean part. 1e-9 relative (O(τ) sums of g).
  for (const auto& pt : points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    std::vector<double> g(70);
    p->semivariogram(g);
    EXPECT_EQ(g[0], 0.0) << p->to_string();
    for (long m = 1; m <= 32; m *= 2) {
      double s = 0.0;
      for (long h = 1; h < 2 * m; ++h) {
        const double r = static_cast<double>(2 * std::max(m - h, 0L) - std::min(h, 2 * m - h));
        s += g[static_cast<std::size_t>(h)] * r;
      }
      const double tau = 2.0 * static_cast<double>(m);
      const double mean = p->increment_mean() * static_cast<double>(m * m) / tau;
      const double nu = -2.0 * s / (tau * tau) + mean * mean;
      const double expect = p->wavelet_variance(tau);
      if (expect == 0.0) {
        EXPECT_NEAR(nu, 0.0, 1e-15) << p->to_string();
      } else {
        EXPECT_LT(rel_err(nu, expect), 1e-9) << p->to_string() << " m=" << m;
      }
    }
  }
}

TEST(Increments, VarianceOfLaggedDifferenceForStationary) {
  // Var(X_t − X_{t−h}) = Σ_{k,l<h} γ_Δ(k − l) must equal 2(γ(0) − γ(h)); 1e-11 relative.
  for (const auto& pt : points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    if (!p->stationary()) continue;
    for (long h = 1; h <= 20; ++h) {
      double s = 0.0;
      for (long k = 0; k < h; ++k) {
        for (long l = 0; l < h; ++l) s += p->increment_autocovariance(k - l);
      }
      const double expect = 2.0 * (p->autocovariance(0) - p->autocovariance(h));
      EXPECT_NEAR(s, expect, 1e-11 * std::abs(p->autocovariance(0))) << p->to_string();
    }
  }
}

TEST(Increments, NonStationaryProcesses) {
  auto rw = make("RW", {0.37});
  EXPECT_EQ(rw->increment_autocovariance(0), 0.37);
  EXPECT_EQ(rw->increment_autocovariance(1), 0.0);
  EXPECT_THROW(rw->autocovariance(0), InvalidArgument);
  auto dr = make("DR", {-2.3});
  EXPECT_EQ(dr->increment_mean(), -2.3);
  EXPECT_EQ(dr->increment_autocovariance(0), 0.0);
  EXPECT_FALSE(dr->stationary());
}

// Long-run sums of an autocovariance with the finite-sample weights 1 − |h|/n over |h| < H, for
// standard errors of sample moments: n·Var(mean) = Σ_{|h|<n} (1 − |h|/n) γ(h) exactly, and
// n·Var(γ̂(k)) ≤ 2 Σ_{|h|<n} (1 − |h|/n) γ(h)² for a Gaussian series with known mean (Bartlett;
// Cauchy–Schwarz on the γ(h + k)γ(h − k) term).
double sum_abs_acov(const std::function<double(long)>& g, long H, double n) {
  double s = std::abs(g(0));
  for (long h = 1; h < H; ++h) s += 2.0 * (1.0 - h / n) * std::abs(g(h));
  return s;
}
double sum_sq_acov(const std::function<double(long)>& g, long H, double n) {
  double s = g(0) * g(0);
  for (long h = 1; h < H; ++h) s += 2.0 * (1.0 - h / n) * g(h) * g(h);
  return s;
}

TEST(Simulation, IncrementMomentsMatchTheory) {
  // N = 2^18 samples per process. For the stationary Gaussian series ΔX (and X where
  // stationary): SE(mean)² ≤ Σ_h (1 − |h|/N)|γ(h)|/N, SE(γ̂(k))² ≤ (2/N)Σ_h (1 − |h|/N)γ(h)²
  // (Bartlett bound), sums over |h| ≤ 2000 where γ has decayed by then (every process except RC,
  // tested separately, and PL; MATERN's points have λ ≥ 0.05, γ(2000) < e^{−90}) and over every
  // lag |h| < N for the long-memory PL (at κ = −0.9, γ(h) ~ h^{−0.1}: a truncated sum would
  // understate the SE). Bounds are 5 SE: a
  // false failure has probability < 1e-5 per check (≈ 150 checks) for a Gaussian estimator (the
  // sample variance of PL at κ < −½ is not asymptotically normal, but its tails are still
  // exponential).
  const std::size_t N = 1u << 18;
  for (const auto& pt : points()) {
    if (pt.code == "RC") continue;
    auto p = make(pt.code, pt.values, pt.rate);
    std::vector<double> x(N, 0.0);
    Rng rng(20261214, 7);
    p->simulate_add(rng, x);
    auto check = [&](const std::vector<double>& s, double mu, const std::function<double(long)>& g,
                     const char* what) {
      const double n = static_cast<double>(s.size());
      const double mean = std::accumulate(s.begin(), s.end(), 0.0) / n;
      double c0 = 0.0, c1 = 0.0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        c0 += (s[i] - mu) * (s[i] - mu);
        if (i) c1 += (s[i] - mu) * (s[i - 1] - mu);
      }
      c0 /= n;
      c1 /= n - 1;
      const long H = pt.code == "PL" ? static_cast<long>(s.size()) : 2001;
      const double se_mean = std::sqrt(sum_abs_acov(g, H, n) / n);
      const double se_cov = std::sqrt(2.0 * sum_sq_acov(g, H, n) / n);
      EXPECT_NEAR(mean, mu, 5.0 * se_mean + 1e-12) << p->to_string() << " " << what << " mean";
      EXPECT_NEAR(c0, g(0), 5.0 * se_cov + 1e-12) << p->to_string() << " " << what << " var";
      EXPECT_NEAR(c1, g(1), 5.0 * se_cov + 1e-12) << p->to_string() << " " << what << " lag1";
    };
    std::vector<double> dx(N - 1);
    for (std::size_t i = 1; i < N; ++i) dx[i - 1] = x[i] - x[i - 1];
    std::function<double(long)> acov = [&](long h) { return p->autocovariance(h); };
    std::function<double(long)> dacov = [&](long h) { return p->increment_autocovariance(h); };
    std::vector<double> g_pl, d_pl;
    if (pt.code == "PL") {  // every lag < N: from the O(N) semivariogram, γ(h) = γ(0) − g(h)
      g_pl.resize(N + 1);
      p->semivariogram(g_pl);
      const double g0 = p->autocovariance(0);
      for (double& v : g_pl) v = g0 - v;
      d_pl.resize(N);
      for (std::size_t h = 0; h < N; ++h)
        d_pl[h] = 2.0 * g_pl[h] - g_pl[h == 0 ? 1 : h - 1] - g_pl[h + 1];
      acov = [&](long h) { return g_pl[static_cast<std::size_t>(h)]; };
      dacov = [&](long h) { return d_pl[static_cast<std::size_t>(h)]; };
    }
    check(dx, p->increment_mean(), dacov, "increments");
    if (p->stationary()) check(x, 0.0, acov, "levels");
  }
}

TEST(Simulation, ConventionsAtTheStart) {
  std::vector<double> x(5, 0.0);
  Rng r0(1);
  make("DR", {-2.3})->simulate_add(r0, x);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], -2.3 * static_cast<double>(i + 1));
  // RW: X_1 = e_1 ~ N(0, γ²): across 4000 seeds Var(X_1) has SE γ²√(2/3999); bound 5 SE.
  // AR1 stationary start: Var(X_1) = σ²/(1 − φ²), same bound.
  const int R = 4000;
  double s_rw = 0.0, s_ar = 0.0;
  auto rw = make("RW", {0.37});
  auto ar = make("AR1", {0.9, 1.0});
  for (int r = 0; r < R; ++r) {
    std::vector<double> a(2, 0.0), b(2, 0.0);
    Rng ra(99, static_cast<std::uint64_t>(r)), rb(98, static_cast<std::uint64_t>(r));
    rw->simulate_add(ra, a);
    ar->simulate_add(rb, b);
    s_rw += a[0] * a[0];
    s_ar += b[0] * b[0];
  }
  EXPECT_NEAR(s_rw / R, 0.37, 5.0 * 0.37 * std::sqrt(2.0 / (R - 1)));
  const double v_ar = 1.0 / (1.0 - 0.81);
  EXPECT_NEAR(s_ar / R, v_ar, 5.0 * v_ar * std::sqrt(2.0 / (R - 1)));
}

TEST(Simulation, RandomConstantIsConstantWithTheRightVariance) {
  auto rc = make("RC", {0.5});
  const int R = 4000;
  double s = 0.0;
  for (int r = 0; r < R; ++r) {
    std::vector<double> x(16, 0.0);
    Rng rng(5, static_cast<std::uint64_t>(r));
    rc->simulate_add(rng, x);
    for (double v : x) ASSERT_EQ(v, x[0]);
    s += x[0] * x[0];
  }
  EXPECT_NEAR(s / R, 0.5, 5.0 * 0.5 * std::sqrt(2.0 / (R - 1)));  // 5 SE of a variance
}

TEST(Simulation, DeterministicAndThreadCountIndependent) {
  auto m = Model::parse("WN(1e-2)+RW(1e-6)+2*GM(0.1,1e-3)+AR1(0.5,1)+QN(1e-3)+BI(0.01,0.1)");
  m.set_rate_hz(100.0);
  const std::size_t N = 100000;  // above the parallel threshold
  std::vector<double> a(N), b(N), c(N);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  m.simulate(42, a);
  omp_set_num_threads(2);
  m.simulate(42, b);
  std::vector<std::vector<double>> comps;
  m.simulate(42, c, &comps);
  omp_set_num_threads(saved);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), N * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.data(), c.data(), N * sizeof(double)), 0);
  ASSERT_EQ(comps.size(), m.size());
  for (std::size_t i = 0; i < N; i += 997) {
    double s = 0.0;
    for (const auto& comp : comps) s += comp[i];
    EXPECT_EQ(s, a[i]);
  }
  std::vector<double> d(N);
  m.simulate(43, d);
  EXPECT_NE(std::memcmp(a.data(), d.data(), N * sizeof(double)), 0);
  // Component k comes from stream (seed, k): a one-component model reproduces it.
  auto wn = Model::parse("WN(1e-2)");
  std::vector<double> w(N);
  wn.simulate(42, w);
  EXPECT_EQ(std::memcmp(w.data(), comps[0].data(), N * sizeof(double)), 0);
}

TEST(Simulation, MissingValuesThrow) {
  auto m = Model::parse("WN+RW");
  std::vector<double> x(10);
  EXPECT_THROW(m.simulate(1, x), InvalidArgument);
}

TEST(StateSpace, GaussMarkovDiscreteBlockIsMaths13) {
  // MATHS §1.3: Φ = e^{−βΔt}, Var(w) = σ²_gm(1 − e^{−2βΔt}); β = 0.5/s, σ²_gm = 2, f = 10 Hz.
  auto gm = make("GM", {0.5, 2.0}, 10.0);
  const auto b = gm->discrete_block();
  EXPECT_NEAR(b.Phi(0, 0), std::exp(-0.05), 1e-15);
  EXPECT_NEAR(b.Q(0, 0), 2.0 * (1.0 - std::exp(-0.1)), 1e-15);
  EXPECT_EQ(b.P0(0, 0), 2.0);
  const auto c = gm->continuous_block();
  EXPECT_EQ(c.F(0, 0), -0.5);
  EXPECT_EQ(c.Qc(0, 0), 2.0 * 0.5 * 2.0);  // q = 2βσ²_gm
}

TEST(StateSpace, StationaryP0AndAutocovarianceFromDiscreteBlock) {
  // For stationary processes P0 = ΦP0Φᵀ + Q, and γ(h) = HΦ^h P0 Hᵀ + R·[h = 0]. 1e-12 relative.
  for (const auto& pt : points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    if (!has_state_space(pt.code)) {
      EXPECT_THROW(p->discrete_block(), InvalidArgument) << pt.code;
      EXPECT_THROW(p->continuous_block(), InvalidArgument) << pt.code;
      continue;
    }
    const auto b = p->discrete_block();
    const auto n = b.Phi.rows();
    ASSERT_EQ(b.Phi.cols(), n);
    ASSERT_EQ(b.Q.rows(), n);
    ASSERT_EQ(b.H.cols(), n);
    ASSERT_EQ(b.P0.rows(), n);
    ASSERT_EQ(static_cast<Eigen::Index>(b.diffuse.size()), n);
    if (!p->stationary()) continue;
    const double scale = std::max(n ? b.P0.cwiseAbs().maxCoeff() : 0.0, b.R);
    if (n) {
      const Eigen::MatrixXd lyap = b.Phi * b.P0 * b.Phi.transpose() + b.Q;
      EXPECT_LT((lyap - b.P0).cwiseAbs().maxCoeff(), 1e-12 * scale) << p->to_string();
    }
    Eigen::MatrixXd Ph = Eigen::MatrixXd::Identity(n, n);
    for (int h = 0; h <= 5; ++h) {
      const double g = n ? (b.H * Ph * b.P0 * b.H.transpose())(0, 0) : 0.0;
      const double expect = p->autocovariance(h);
      EXPECT_NEAR(g + (h == 0 ? b.R : 0.0), expect, 1e-12 * scale) << p->to_string() << " h=" << h;
      if (n) Ph = b.Phi * Ph;
    }
  }
}

TEST(StateSpace, NonStationaryBlocks) {
  // RW: Var(X_k) = kγ² from x_1 ~ N(0, γ²); DR: E X_k = ωk.
  auto rw = make("RW", {0.37})->discrete_block();
  double P = rw.P0(0, 0);
  for (int k = 2; k <= 5; ++k) P = rw.Phi(0, 0) * P * rw.Phi(0, 0) + rw.Q(0, 0);
  EXPECT_NEAR(P, 5 * 0.37, 1e-15);
  EXPECT_TRUE(rw.diffuse[0]);
  auto dr = make("DR", {-2.3})->discrete_block();
  Eigen::VectorXd x = dr.x0;
  for (int k = 1; k <= 5; ++k) {
    EXPECT_NEAR((dr.H * x)(0), -2.3 * k, 1e-13);
    x = dr.Phi * x;
  }
  auto wn = make("WN", {0.3}, 200.0);
  EXPECT_EQ(wn->discrete_block().R, 0.3);
  EXPECT_EQ(wn->discrete_block().Phi.rows(), 0);
  EXPECT_DOUBLE_EQ(wn->continuous_block().white_psd, 0.3 / 200.0);
  EXPECT_DOUBLE_EQ(make("RW", {0.37}, 200.0)->continuous_block().Qc(0, 0), 0.37 * 200.0);
}

TEST(StateSpace, ContinuousDiscretisesToDiscrete) {
  // For the diagonal first-order blocks (AR1 with φ > 0, GM, RW, BI): Φ = e^{FΔt} and
  // Q = Qc(1 − e^{2FΔt})/(−2F) (Qc Δt when F = 0), elementwise; 1e-12 relative.
  for (const auto& pt : std::vector<Point>{{"AR1", {0.63, 1.0}, 5.0},
                                           {"GM", {0.5, 2.0}, 10.0},
                                           {"RW", {0.37}, 4.0},
                                           {"BI", {0.1, 0.5}, 10.0}}) {
    auto p = make(pt.code, pt.values, pt.rate);
    const auto c = p->continuous_block();
    const auto d = p->discrete_block();
    const double dt = 1.0 / pt.rate;
    for (Eigen::Index k = 0; k < c.F.rows(); ++k) {
      const double F = c.F(k, k), q = c.Qc(k, k);
      EXPECT_NEAR(d.Phi(k, k), std::exp(F * dt), 1e-12) << pt.code;
      const double Qd = F == 0.0 ? q * dt : q * std::expm1(2.0 * F * dt) / (2.0 * F);
      EXPECT_NEAR(d.Q(k, k), Qd, 1e-12 * std::abs(Qd)) << pt.code;
    }
  }
  EXPECT_THROW(make("AR1", {-0.5, 1.0})->continuous_block(), InvalidArgument);
  EXPECT_THROW(make("MA1", {0.5, 1.0})->continuous_block(), InvalidArgument);
  EXPECT_THROW(make("QN", {0.5})->continuous_block(), InvalidArgument);
}

TEST(Transforms, RoundTripAndDerivative) {
  // u → v → u within 1e-14 relative; ∂v/∂u vs central difference (h = 1e-5: error ≈ h²|v'''|/6,
  // tolerance 1e-8·(|∂v/∂u| + |v|)).
  for (const auto& pt : points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    const Eigen::VectorXd v0 = p->values();
    const Eigen::VectorXd u = p->to_unconstrained();
    p->set_from_unconstrained(u);
    for (Eigen::Index i = 0; i < v0.size(); ++i) {
      EXPECT_LE(std::abs(p->values()[i] - v0[i]), 1e-14 * std::abs(v0[i])) << p->to_string();
    }
    const Eigen::VectorXd d = p->d_values_d_unconstrained();
    for (std::size_t i = 0; i < p->size(); ++i) {
      const double fd = testing::central_difference_u(
          *p, i, 1e-5, [&](const Process& q) { return q.values()[static_cast<Eigen::Index>(i)]; });
      const auto ii = static_cast<Eigen::Index>(i);
      EXPECT_NEAR(d[ii], fd, 1e-8 * (std::abs(d[ii]) + std::abs(v0[ii]))) << p->to_string();
    }
  }
  // Tightened domain: logit.
  auto ar = make("AR1", {0.3, 1.0});
  ar->set_domain(0, Domain::unit);
  EXPECT_NEAR(ar->to_unconstrained()[0], std::log(0.3 / 0.7), 1e-15);
  EXPECT_NEAR(ar->d_values_d_unconstrained()[0], 0.3 * 0.7, 1e-15);
  Eigen::VectorXd bad(2);
  bad << -0.3, 1.0;
  EXPECT_THROW(ar->set_values(bad), InvalidArgument);
  EXPECT_THROW(make("AR1", {-0.3, 1.0})->set_domain(0, Domain::unit), InvalidArgument);
  EXPECT_THROW(make("WN", {1.0})->set_domain(0, Domain::real), InvalidArgument);
}

TEST(Values, ValidationMessages) {
  auto p = make_process("AR1");
  Eigen::VectorXd v(2);
  v << 1.5, 1.0;
  try {
    p->set_values(v);
    FAIL();
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("AR1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("phi"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1.5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(-1, 1)"), std::string::npos) << msg;
  }
  v << 0.5, std::nan("");
  EXPECT_THROW(p->set_values(v), InvalidArgument);
  EXPECT_THROW(p->set_values(Eigen::VectorXd(3)), InvalidArgument);
  EXPECT_THROW(p->set_rate_hz(0.0), InvalidArgument);
  EXPECT_EQ(p->to_string(), "AR1");
}

TEST(Engineering, ValuesUnitsAndGradients) {
  const double f = 200.0;
  auto wn = make("WN", {4e-6}, f);
  const auto e = wn->engineering("deg/s");
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].name, "noise_density");
  EXPECT_EQ(e[0].unit, "deg/s/√Hz");
  EXPECT_NEAR(e[0].value, std::sqrt(4e-6 / f), 1e-18);  // MATHS §1.4 σ/√f
  const auto k = make("RW", {1e-10}, f)->engineering("deg/s")[0];
  EXPECT_NEAR(k.value, std::sqrt(1e-10 * f), 1e-18);  // γ√f
  EXPECT_EQ(k.unit, "deg/s·√Hz");
  const auto q = make("QN", {1e-8}, f)->engineering("rad")[0];
  EXPECT_NEAR(q.value, 1e-4 / f, 1e-18);  // Q·Δt
  EXPECT_EQ(q.unit, "rad·s");
  const auto r = make("DR", {-1e-7}, f)->engineering("m/s^2")[0];
  EXPECT_DOUBLE_EQ(r.value, -1e-7 * f);  // ω·f
  EXPECT_EQ(r.unit, "m/s^2/s");
  // AR1 → GM equivalent (MATHS §1.4): β = −ln φ·f.
  const auto ar = make("AR1", {0.5, 0.1}, 10.0)->engineering("");
  bool found = false;
  for (const auto& v : ar) {
    if (v.name == "beta") {
      EXPECT_NEAR(v.value, 6.9314718, 5e-8);  // MATHS §10, 8 significant digits
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // Gradients of every engineering value vs central differences in u (as for WV; h = 1e-5).
  for (const auto& pt : points()) {
    auto p = make(pt.code, pt.values, pt.rate);
    const auto ev = p->engineering("x");
    const Eigen::VectorXd d = p->d_values_d_unconstrained();
    for (std::size_t j = 0; j < ev.size(); ++j) {
      ASSERT_EQ(ev[j].gradient.size(), static_cast<Eigen::Index>(p->size())) << ev[j].name;
      for (std::size_t i = 0; i < p->size(); ++i) {
        const double fd = testing::central_difference_u(
            *p, i, 1e-5, [&](const Process& q) { return q.engineering("x")[j].value; });
        const double an =
            ev[j].gradient[static_cast<Eigen::Index>(i)] * d[static_cast<Eigen::Index>(i)];
        EXPECT_NEAR(an, fd, 1e-7 * (std::abs(an) + std::abs(ev[j].value)))
            << p->to_string() << " " << ev[j].name << " param " << i;
      }
    }
  }
}

TEST(BiasInstability, AllanPlateauInsideTheBand) {
  // Construction in bias_instability.hpp: for 0.1 ≤ 2π f_c τ_s ≤ 50 the AV stays within ±2 % of
  // B²·2ln2/π (measured: +1.2 % … −1.6 % at f = 100 Hz, f_c = 0.1 Hz; the bound leaves room for
  // the band-edge roll-off, not for a wrong weight, which would shift the whole plateau).
  const double B = 0.01, fc = 0.1, f = 100.0;
  auto bi = make("BI", {B, fc}, f);
  const double plateau = bias_instability_allan_plateau(B);
  // The published constant, not the formula again: IEEE Std 952 gives the flicker floor of the
  // Allan deviation as B·√(2 ln 2/π) ≈ 0.6643 B (4 digits: ±5e-5).
  EXPECT_NEAR(std::sqrt(plateau) / B, 0.6643, 5e-5);
  double admax = 0.0;
  for (double x = 0.1; x <= 50.0; x *= 1.25) {
    const double n = std::round(x / (2 * M_PI * fc) * f);
    const double av = bi->allan_variance(n);
    EXPECT_NEAR(av / plateau, 1.0, 0.02) << "2 pi fc tau_s=" << 2 * M_PI * fc * n / f;
    admax = std::max(admax, std::sqrt(av));
  }
  // Allan deviation at the plateau ≈ 0.664 B (MATHS §1.2, IEEE 952): within 1 % (√ of 2 %).
  EXPECT_NEAR(admax / B, 0.6643, 0.6643 * 0.01);
  EXPECT_EQ(bias_instability_components(B, fc).size(), 19u);
  // At f = 100 Hz, β_k = 2π·0.1·10^{(k−9)/3} ≤ 100π keeps k ≤ 17: 18 components.
  EXPECT_EQ(bias_instability_components(B, fc, f).size(), 18u);
  EXPECT_THROW(bias_instability_components(-1.0, fc), InvalidArgument);
}

// white_equivalent: a GM or AR1 faster than one sample (φ < e⁻¹) has the long-run variance
// σ²(1+φ)/(1−φ) (GM) or σ²/(1−φ)² (AR1), which equals Σ_h γ(h) of its autocovariance; its gradient
// matches central differences; slower components, φ = e⁻¹ exactly, and other codes give nullopt.
TEST(WhiteEquivalent, LongRunVarianceOfComponentsFasterThanOneSample) {
  for (const char* text :
       {"GM(beta=318,sigma2_gm=5.8e-5)", "AR1(phi=-0.3,sigma2=2e-6)", "AR1(phi=0.2,sigma2=1e-4)"}) {
    SCOPED_TRACE(text);
    auto m = Model::parse(text);
    m.set_rate_hz(100);
    const auto w = white_equivalent(m[0]);
    ASSERT_TRUE(w.has_value());
    double sum = m.autocovariance(0);
    for (std::int64_t h = 1; h < 200; ++h) sum += 2.0 * m.autocovariance(h);
    EXPECT_NEAR(w->variance / sum, 1.0, 1e-12);
    for (int k = 0; k < 2; ++k) {
      const Eigen::VectorXd v = m.values();
      const double step = 1e-6 * std::abs(v(k));
      Eigen::VectorXd up = v, down = v;
      up(k) += step;
      down(k) -= step;
      auto mu = m, md = m;
      mu.set_values(up);
      md.set_values(down);
      const double d =
          (white_equivalent(mu[0])->variance - white_equivalent(md[0])->variance) / (2 * step);
      EXPECT_NEAR(w->gradient(k) / d, 1.0, 1e-6) << k;
    }
  }
  for (const char* text : {"GM(beta=50,sigma2_gm=1e-4)", "GM(beta=100,sigma2_gm=1e-4)",
                           "AR1(phi=0.9,sigma2=1e-4)", "WN(sigma2=1e-4)", "RW(gamma2=1e-9)"}) {
    auto m = Model::parse(text);
    m.set_rate_hz(100);
    EXPECT_FALSE(white_equivalent(m[0]).has_value()) << text;
  }
}

}  // namespace
}  // namespace latent::process
