// The Allan-slope method, the IEEE 952 read-offs and the linear AV fit on exact theoretical Allan
// deviations (where each must return the generating values) and on simulated series.
#include "latent/calibrate/allan_slope.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/process/model.hpp"
#include "latent/variance/allan_variance.hpp"
#include "testing/binomial.hpp"

namespace latent::calibrate {
namespace {

// σ(τ) of a sum of linear terms on the octave grid τ = 2^k/f, k = 0..K−1 (MATHS §3.4 forms).
AllanCurve theoretical(double Q, double N, double K, double R, double f = 100.0, int levels = 18) {
  AllanCurve c;
  for (int k = 0; k < levels; ++k) {
    const double t = std::exp2(k) / f;
    c.tau_s.push_back(t);
    c.adev.push_back(
        std::sqrt(3 * Q * Q / (t * t) + N * N / t + K * K * t / 3 + R * R * t * t / 2));
  }
  return c;
}

TEST(AllanSlope, ParsesRangesAndNamesWhatIsWrong) {
  const auto r = parse_slope_ranges(" WN:1-14, RW:18-22,BI:9");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].term, SlopeTerm::WN);
  EXPECT_EQ(r[0].first, 1);
  EXPECT_EQ(r[0].last, 14);
  EXPECT_EQ(r[1].term, SlopeTerm::RW);
  EXPECT_EQ(r[2].first, 9);
  EXPECT_EQ(r[2].last, 9);
  for (const char* bad : {"", "WN", "XX:1-3", "WN:3-1", "WN:0-3", "WN:a-3", "WN:1-3,WN:5-6",
                          "WN:1-3,", "WN:-1-3", "WN:1.5-3"}) {
    EXPECT_THROW(parse_slope_ranges(bad), InvalidArgument) << bad;
  }
  try {
    parse_slope_ranges("WN:3-1");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("first scale 3 > last scale 1"), std::string::npos)
        << e.what();
  }
}

TEST(AllanSlope, EachTermAloneIsRecoveredExactly) {
  const double Q = 2e-5, N = 3e-4, K = 4e-6, R = 5e-8;
  struct Case {
    SlopeTerm term;
    AllanCurve curve;
    double value;
  };
  for (const auto& c : {Case{SlopeTerm::QN, theoretical(Q, 0, 0, 0), Q},
                        Case{SlopeTerm::WN, theoretical(0, N, 0, 0), N},
                        Case{SlopeTerm::RW, theoretical(0, 0, K, 0), K},
                        Case{SlopeTerm::DR, theoretical(0, 0, 0, R), R}}) {
    const auto e = slope_estimate(std::span(&c.curve, 1), {c.term, 2, 12}, "rad/s");
    EXPECT_NEAR(e.value, c.value, 1e-12 * c.value) << to_string(c.term);
    EXPECT_TRUE(std::isnan(e.ci_low));  // no EDF: no interval
  }
  // The units are the GMWM's engineering units.
  const auto c = theoretical(0, N, 0, 0);
  EXPECT_EQ(slope_estimate(std::span(&c, 1), {SlopeTerm::WN, 1, 3}, "rad/s").unit, "rad/s/√Hz");
  EXPECT_EQ(slope_estimate(std::span(&c, 1), {SlopeTerm::RW, 1, 3}, "rad/s").unit, "rad/s·√Hz");
  EXPECT_THROW(slope_estimate(std::span(&c, 1), {SlopeTerm::WN, 1, 19}, "rad/s"), InvalidArgument);
}

TEST(AllanSlope, PoolingIsTheGeometricMeanOverAxesAndScales) {
  const AllanCurve a = theoretical(0, 1e-3, 0, 0), b = theoretical(0, 4e-3, 0, 0);
  const std::vector<AllanCurve> both = {a, b};
  const auto e = slope_estimate(both, {SlopeTerm::WN, 1, 5}, "");
  EXPECT_NEAR(e.value, 2e-3, 1e-15);
  EXPECT_EQ(e.axes, 2);
  EXPECT_EQ(e.points, 5);
}

TEST(AllanSlope, OverlappingTermsBiasTheSlopeMethodButNotTheLinearFit) {
  const double N = 3e-4, K = 4e-5;
  const AllanCurve c = theoretical(0, N, K, 0);
  // The linear fit of the AV recovers both terms exactly (noise-free AV).
  const auto fit = av_linear_fit(c, "rad/s");
  ASSERT_EQ(fit.terms.size(), 2u);
  EXPECT_EQ(fit.terms[0].symbol, "N");
  EXPECT_NEAR(fit.terms[0].value, N, 1e-8 * N);
  EXPECT_EQ(fit.terms[1].symbol, "K");
  EXPECT_NEAR(fit.terms[1].value, K, 1e-8 * K);
  // The slope method over a range that reaches the RW region overestimates N.
  const auto e = slope_estimate(std::span(&c, 1), {SlopeTerm::WN, 1, 14}, "rad/s");
  EXPECT_GT(e.value, 1.05 * N);
  // The IEEE 952 read-offs bound each term from above and touch it where it dominates.
  const auto ro = ieee952_readoffs(c, "rad/s");
  ASSERT_EQ(ro.size(), 3u);
  EXPECT_EQ(ro[0].symbol, "N");
  EXPECT_GE(ro[0].value, N);
  EXPECT_LT(ro[0].value, 1.01 * N);
  EXPECT_EQ(ro[2].symbol, "K");
  EXPECT_GE(ro[2].value, K);
  EXPECT_LT(ro[2].value, 1.05 * K);
  EXPECT_EQ(ro[1].symbol, "B");
  double mn = 1e300;
  for (double s : c.adev) mn = std::min(mn, s);
  EXPECT_DOUBLE_EQ(ro[1].value, mn / 0.664);
}

TEST(AllanSlope, AutoRangesFindTheRegionsWhereOneSlopeDominates) {
  // The WN and RW Allan variances cross at τ = √3 N/K ≈ 13 s.
  const AllanCurve c = theoretical(0, 3e-4, 4e-5, 0, 100.0, 20);
  const auto r = auto_slope_ranges(c);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].term, SlopeTerm::WN);
  EXPECT_EQ(r[0].first, 1);
  EXPECT_EQ(r[1].term, SlopeTerm::RW);
  EXPECT_EQ(r[1].last, 20);
  // Every τ in the WN range is below the crossing, every τ in the RW range above it.
  const double crossing = std::sqrt(3.0) * 3e-4 / 4e-5;
  EXPECT_LT(c.tau_s[static_cast<std::size_t>(r[0].last - 1)], crossing);
  EXPECT_GT(c.tau_s[static_cast<std::size_t>(r[1].first - 1)], crossing);
}

// On simulated white noise the interval (conservative: scales fully correlated) covers the truth
// in R = 200 replicates at least as often as its nominal 95 %: the count is not below the lower
// end of the two-sided 99 % band of Binomial(200, 0.95).
TEST(AllanSlope, IntervalCoversWhiteNoiseAtLeastNominally) {
  const double sigma2 = 1e-4, f = 100.0, N = std::sqrt(sigma2 / f);
  process::Model m = process::Model::parse("WN(sigma2=1e-4)");
  m.set_rate_hz(f);
  int covered = 0;
  const int R = 200;
  std::vector<double> x(1 << 14);
  for (int r = 0; r < R; ++r) {
    m.simulate(static_cast<std::uint64_t>(1000 + r), x);
    variance::AllanOptions o;
    o.confidence = 0.95;
    const auto av = variance::allan_variance(x, f, o);
    AllanCurve c{std::vector<double>(av.tau_s.begin(), av.tau_s.end()),
                 std::vector<double>(av.deviation.begin(), av.deviation.end()),
                 std::vector<double>(av.edf.begin(), av.edf.end())};
    const auto e = slope_estimate(std::span(&c, 1), {SlopeTerm::WN, 1, 8}, "");
    ASSERT_LT(e.ci_low, e.value);
    ASSERT_GT(e.ci_high, e.value);
    covered += e.ci_low <= N && N <= e.ci_high;
  }
  const auto [lo, hi] = testing::binomial_band(R, 0.95, 0.005);
  EXPECT_GE(covered, lo) << covered << " of " << R << " (band " << lo << "–" << hi << ")";
}

}  // namespace
}  // namespace latent::calibrate
