// Total, modified/Hadamard total, Theo1, MTIE and TIE rms: identities with the Allan family,
// independent direct computations, and invariances of their definitions (NIST SP 1065). The
// Stable32 tables are checked in stable32_total_reference_test.cpp.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/variance/allan_variance.hpp"
#include "variance/allan_intervals.hpp"

namespace lv = latent::variance;

namespace {

std::vector<double> random_walk_phase(std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> z;
  std::vector<double> x(n);
  double y = 0;
  for (auto& v : x) {
    y += z(g);
    v = y + 3.0 * z(g);  // random-walk phase plus white phase
  }
  return x;
}

lv::AllanResult at(const std::vector<double>& x, lv::AllanType t, std::vector<std::int64_t> m,
                   bool intervals = false) {
  lv::AllanOptions o;
  o.type = t;
  o.taus.kind = lv::TauGridKind::explicit_m;
  o.taus.m = std::move(m);
  o.intervals = intervals;
  return lv::allan_variance_phase(x, 1.0, o);
}

}  // namespace

TEST(TotalVariance, AtOneSampleItIsTheOverlappingAllanVariance) {
  const auto x = random_walk_phase(500, 1);
  const auto tot = at(x, lv::AllanType::total, {1});
  const auto oa = at(x, lv::AllanType::overlapping, {1});
  EXPECT_NEAR(tot.variance[0] / oa.variance[0], 1.0, 1e-12);
  EXPECT_EQ(tot.n_terms[0], 498);
}

TEST(TotalVariance, EqualsTheSumOverAnExplicitlyReflectedSeries) {
  const auto x = random_walk_phase(301, 2);
  const auto n = static_cast<std::int64_t>(x.size());
  // x* of length 3N − 2 built as a vector: [2x₀ − x_{N−1} … 2x₀ − x₁, x, 2x_{N−1} − x_{N−2} …].
  std::vector<double> ext;
  for (std::int64_t j = n - 1; j >= 1; --j) ext.push_back(2 * x[0] - x[j]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::int64_t j = 1; j <= n - 1; ++j) ext.push_back(2 * x[n - 1] - x[n - 1 - j]);
  const std::int64_t off = n - 1;
  for (std::int64_t m : {1, 2, 7, 50, 150}) {
    double s = 0;
    for (std::int64_t i = 1; i <= n - 2; ++i) {
      const double v = ext[off + i - m] - 2 * ext[off + i] + ext[off + i + m];
      s += v * v;
    }
    const double direct = s / (2.0 * double(m * m) * double(n - 2));
    EXPECT_NEAR(at(x, lv::AllanType::total, {m}).variance[0] / direct, 1.0, 1e-12) << m;
  }
}

TEST(TotalVariance, LinearPhaseAndLinearFrequencyDriftGiveZero) {
  // A frequency offset (linear phase) vanishes from Totvar and Mod Totvar (the half-average
  // detrending and the reflections keep a line a line); a linear frequency drift (quadratic
  // phase) vanishes from Htotvar. Relative to the data's own scale, rounding only.
  std::vector<double> lin(400), quad(400);
  for (std::size_t i = 0; i < lin.size(); ++i) {
    lin[i] = 2.0 + 0.5 * double(i);
    quad[i] = 1e-3 * double(i) * double(i);
  }
  for (std::int64_t m : {1, 3, 10, 40}) {
    EXPECT_LT(at(lin, lv::AllanType::total, {m}).deviation[0], 1e-10) << m;
    EXPECT_LT(at(lin, lv::AllanType::modified_total, {m}).deviation[0], 1e-10) << m;
    EXPECT_LT(at(quad, lv::AllanType::hadamard_total, {m}).deviation[0], 1e-9) << m;
    // …while the Allan-type total of the drift does not vanish:
    EXPECT_GT(at(quad, lv::AllanType::modified_total, {m}).deviation[0], 1e-4) << m;
  }
}

TEST(TotalVariance, HadamardTotalAtOneIsTheOverlappingHadamardVariance) {
  const auto x = random_walk_phase(200, 3);
  const auto h = at(x, lv::AllanType::hadamard_total, {1});
  const auto oh = at(x, lv::AllanType::hadamard, {1});
  EXPECT_NEAR(h.variance[0] / oh.variance[0], 1.0, 1e-12);
  EXPECT_EQ(h.n_terms[0], oh.n_terms[0]);
}

TEST(TotalVariance, WhiteFmIntervalsUseHowesEdf) {
  // Totdev EDF for white FM: 1.50·N/m (SP 1065); the interval follows from it.
  std::mt19937_64 g(4);
  std::normal_distribution<double> z;
  std::vector<double> x(2001, 0.0);
  for (std::size_t i = 1; i < x.size(); ++i) x[i] = x[i - 1] + z(g);
  lv::AllanOptions o;
  o.type = lv::AllanType::total;
  o.taus.kind = lv::TauGridKind::explicit_m;
  o.taus.m = {4, 20};
  o.noise_alpha = 0;
  const auto r = lv::allan_variance_phase(x, 1.0, o);
  EXPECT_NEAR(r.edf[0], 1.5 * 2001 / 4, 1e-9);
  EXPECT_NEAR(r.edf[1], 1.5 * 2001 / 20, 1e-9);
  EXPECT_LT(r.dev_low[1], r.deviation[1]);
  EXPECT_GT(r.dev_high[1], r.deviation[1]);
}

TEST(Theo1, CountsTermsAtEvenFactorsAndRefusesOddOnes) {
  const auto x = random_walk_phase(101, 5);
  const auto r = at(x, lv::AllanType::theo1, {10, 100});
  EXPECT_EQ(r.n_terms[0], (101 - 10) * 5);
  EXPECT_EQ(r.n_terms[1], (101 - 100) * 50);
  EXPECT_DOUBLE_EQ(r.tau_s[0], 7.5);
  EXPECT_THROW(at(x, lv::AllanType::theo1, {11}), latent::InvalidArgument);
  lv::AllanOptions o;
  o.type = lv::AllanType::theo1;
  o.intervals = false;
  const auto oct = lv::allan_variance_phase(x, 1.0, o);  // octave grid: 16, 32, 64
  EXPECT_EQ(oct.m, (std::vector<std::int64_t>{16, 32, 64}));
}

TEST(TimeIntervalError, MtieEqualsTheBruteForceMaximum) {
  const auto x = random_walk_phase(300, 6);
  const auto n = static_cast<std::int64_t>(x.size());
  for (std::int64_t m : {1, 2, 5, 17, 100, 299}) {
    double best = 0;
    for (std::int64_t i = 0; i + m < n; ++i) {
      const auto [lo, hi] = std::minmax_element(x.begin() + i, x.begin() + i + m + 1);
      best = std::max(best, *hi - *lo);
    }
    const auto r = at(x, lv::AllanType::mtie, {m});
    EXPECT_DOUBLE_EQ(r.deviation[0], best) << m;
    EXPECT_EQ(r.n_terms[0], n - m);
  }
}

TEST(TimeIntervalError, TieRmsIsTheRmsOfLaggedDifferences) {
  const auto x = random_walk_phase(250, 7);
  for (std::int64_t m : {1, 9, 249}) {
    double s = 0;
    for (std::size_t i = 0; i + m < x.size(); ++i) s += std::pow(x[i + m] - x[i], 2);
    const auto r = at(x, lv::AllanType::tie_rms, {m});
    EXPECT_NEAR(r.deviation[0], std::sqrt(s / double(x.size() - m)), 1e-12 * r.deviation[0]);
  }
}

TEST(TimeIntervalError, FrequencyDataIsRefused) {
  const std::vector<double> y(100, 1.0);
  for (auto t : {lv::AllanType::mtie, lv::AllanType::tie_rms}) {
    lv::AllanOptions o;
    o.type = t;
    try {
      (void)lv::allan_variance(y, 1.0, o);
      ADD_FAILURE() << "accepted frequency data";
    } catch (const latent::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("phase"), std::string::npos) << e.what();
    }
  }
}

// The octave sweep of rate data (pairwise cluster sums, no phase array) decides α exactly as the
// per-τ identification on the integrated phase, for the noises it must tell apart: white FM,
// random-walk FM, white PM (differenced white noise) and a mix, at every octave down to the
// few-point B1/R(n) sizes.
TEST(NoiseIdentification, OctaveSweepOfRateDataEqualsThePerTauMethodOnThePhase) {
  std::mt19937_64 g(8);
  std::normal_distribution<double> z;
  const std::size_t n = 1 << 15;
  std::vector<std::vector<double>> series(4, std::vector<double>(n));
  double rw = 0, last = z(g);
  for (std::size_t i = 0; i < n; ++i) {
    const double e = z(g);
    rw += e;
    series[0][i] = z(g);              // white FM
    series[1][i] = rw;                // random-walk FM
    series[2][i] = e - last;          // white PM as rate data
    series[3][i] = z(g) + 0.02 * rw;  // white FM → random walk FM across the octaves
    last = e;
  }
  std::vector<std::int64_t> ms;
  for (std::int64_t m = 1; m <= std::int64_t(n) / 4; m *= 2) ms.push_back(m);
  for (std::size_t s = 0; s < series.size(); ++s) {
    const auto& y = series[s];
    std::vector<double> x(y.size() + 1);
    latent::variance::detail::integrate_frequency(y, 1.0, x.data());
    const auto sweep =
        latent::variance::detail::identify_noise_octaves(y, 1.0, ms, lv::AllanType::overlapping);
    ASSERT_EQ(sweep.size(), ms.size());
    // …and they are told apart where each dominates (m = 1: rate data white FM 0, RW FM −2,
    // white PM 2; the mix is white FM at m = 1 and random walk FM at m = 512, 64 cluster means).
    const int expected_first[] = {0, -2, 2, 0};
    EXPECT_EQ(sweep.front(), expected_first[s]) << "series " << s;
    if (s == 3) {
      EXPECT_EQ(sweep[9], -2);
    }
    for (std::size_t i = 0; i < ms.size(); ++i)
      EXPECT_EQ(sweep[i], latent::variance::detail::identify_noise(x, false, ms[i],
                                                                   lv::AllanType::overlapping))
          << "series " << s << " m " << ms[i];
  }
  // A size asked twice gets its α twice (and the sweep does not run past the list).
  const std::vector<std::int64_t> twice = {1, 4, 4, 8};
  const auto a = latent::variance::detail::identify_noise_octaves(series[3], 1.0, twice,
                                                                  lv::AllanType::overlapping);
  ASSERT_EQ(a.size(), twice.size());
  EXPECT_EQ(a[1], a[2]);
  lv::AllanOptions o;
  o.taus.kind = lv::TauGridKind::explicit_m;
  o.taus.m = twice;
  const auto r = lv::allan_variance(series[3], 1.0, o);
  ASSERT_EQ(r.alpha.size(), twice.size());
  EXPECT_EQ(r.alpha[1], r.alpha[2]);
  EXPECT_EQ(r.dev_low[1], r.dev_low[2]);
}
