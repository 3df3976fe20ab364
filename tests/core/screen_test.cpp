// Issue 9 rows 11/12: the shared input screening (finite, not constant, magnitude).
#include "latent/core/screen.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/summary.hpp"

namespace {

std::string error_of(const std::vector<double>& x, const latent::ScreenOptions& o = {}) {
  try {
    latent::screen_series(x, "series 'x'", "fit", o);
  } catch (const latent::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(ScreenSeries, OverflowingMagnitudeIsNamedWithTheLimit) {
  const std::vector<double> x{1e308, -1e308, 1e308, -1e308};
  const std::string e = error_of(x);
  EXPECT_TRUE(contains(e, "fit: series 'x'")) << e;
  EXPECT_TRUE(contains(e, "largest |value| 1e+308 at index 0")) << e;
  EXPECT_TRUE(contains(e, "limit 3.12")) << e;  // 2^480 = 3.1217e144
  // At the limit is accepted; just above is not.
  EXPECT_EQ(error_of({latent::kMaxAbsSample, -latent::kMaxAbsSample}), "");
  EXPECT_NE(error_of({std::nextafter(latent::kMaxAbsSample, INFINITY), 0.0}), "");
}

TEST(ScreenSeries, NonFiniteAndMissing) {
  EXPECT_TRUE(contains(error_of({1, NAN, 2}), "series 'x'[1] = nan, expected a finite number"));
  latent::ScreenOptions o;
  o.allow_missing = true;
  EXPECT_EQ(error_of({1, NAN, 2}, o), "");
  EXPECT_TRUE(contains(error_of({1, INFINITY, 2}, o), "[1] = inf, expected a finite value or NaN"));
  o.min_observed = 3;
  EXPECT_TRUE(contains(error_of({1, NAN, 2}, o), "2 observed samples, expected at least 3"));
}

TEST(ScreenSeries, ConstantSeriesOnlyWhenAsked) {
  const std::vector<double> c(100, 1.5);
  EXPECT_EQ(error_of(c), "");
  latent::ScreenOptions o;
  o.reject_constant = true;
  const std::string e = error_of(c, o);
  EXPECT_TRUE(contains(e, "constant series")) << e;
  EXPECT_TRUE(contains(e, "1.5")) << e;
  o.allow_missing = true;
  EXPECT_TRUE(contains(error_of({NAN, 2, 2, NAN, 2}, o), "constant series"));
  EXPECT_EQ(error_of({NAN, 2, 2, NAN, 3}, o), "");
}

TEST(ScreenSeries, SummaryMeanHasNoOverflow) {
  const std::vector<double> x{3e144, 3e144, -1e144};
  const auto s = latent::screen_series(x, "x", "t");
  EXPECT_NEAR(s.mean / (5e144 / 3), 1.0, 1e-15);
  EXPECT_EQ(s.max_abs, 3e144);
  EXPECT_EQ(s.observed, 3u);
}

TEST(SummaryStatistics, ValuesNearDblMaxGiveFiniteMeanAndSd) {
  // Issue 9 row 12: `info` printed mean/sd nan for a column of ±1e308. Exact: mean 0, SD of
  // ±a (n = 4, two of each) = a·√(4/3).
  const std::vector<double> x{1e308, -1e308, 1e308, -1e308};
  const auto s = latent::summary_statistics(x);
  EXPECT_EQ(s.mean, 0.0);
  EXPECT_NEAR(s.sd / (1e308 * std::sqrt(4.0 / 3.0)), 1.0, 1e-15);
  EXPECT_EQ(s.count, 4u);
  EXPECT_EQ(s.min, -1e308);
  // Random-bytes-like content: finite values up to DBL_MAX and non-finite ones are counted.
  const std::vector<double> y{1.7e308, NAN, -1.7e308, INFINITY, 3.0};
  const auto t = latent::summary_statistics(y);
  EXPECT_EQ(t.non_finite, 2u);
  EXPECT_TRUE(std::isfinite(t.mean));
  EXPECT_NEAR(t.mean, 1.0, 1e-12);  // (1.7e308 − 1.7e308 + 3) / 3, exact after scaling
  // SD = √((2·1.7e308² + …)/2) ≈ 1.7e308 > DBL_MAX/√2 but < DBL_MAX: finite.
  EXPECT_TRUE(std::isfinite(t.sd));
  // Ordinary data are unchanged: 1, 2, 3 → mean 2, SD 1.
  const auto u = latent::summary_statistics(std::vector<double>{1, 2, 3});
  EXPECT_NEAR(u.mean, 2.0, 1e-15);
  EXPECT_NEAR(u.sd, 1.0, 1e-15);
}
