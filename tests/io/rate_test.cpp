#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/io/rate.hpp"

namespace latent::io {
namespace {

using ::testing::HasSubstr;

std::vector<double> uniform_times(std::size_t n, double dt, double t0 = 0.0) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + dt * static_cast<double>(i);
  return t;
}

TEST(InferRate, RegularSamples) {
  const RateInfo r = infer_rate(uniform_times(1000, 0.01, 12.5));
  // t0 + 0.01·i is rounded per sample: dt differs from 0.01 by a few ulps of t (≤ ~1e-14 relative).
  EXPECT_NEAR(r.rate_hz, 100.0, 1e-9);
  EXPECT_NEAR(r.median_dt_s, 0.01, 1e-14);
  EXPECT_LT(r.max_rel_jitter, 1e-9);
  EXPECT_EQ(r.gap_count, 0u);
  EXPECT_TRUE(r.monotonic);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(r.error.empty());
}

TEST(InferRate, GapsAreCountedAndExcludedFromTheRate) {
  std::vector<double> t = uniform_times(100, 0.01);
  // Remove samples 40..42 (one gap of 4·dt) and 70 (one gap of 2·dt).
  t.erase(t.begin() + 70);
  t.erase(t.begin() + 40, t.begin() + 43);
  const RateInfo r = infer_rate(t);
  EXPECT_EQ(r.gap_count, 2u);
  EXPECT_NEAR(r.largest_gap_s, 0.04, 1e-12);
  EXPECT_EQ(r.first_gap_index, 40u);  // between samples 39 and 40 of the shortened series
  EXPECT_NEAR(r.rate_hz, 100.0, 1e-9);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("2 gap(s)"));
  EXPECT_THAT(r.warnings[0], HasSubstr("about 3 missing samples"));
}

TEST(InferRate, JitterWarning) {
  std::vector<double> t = uniform_times(100, 0.01);
  t[50] += 0.0002;  // 2 % of dt
  const RateInfo r = infer_rate(t);
  EXPECT_NEAR(r.max_rel_jitter, 0.02, 1e-9);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("jitter"));
  t[50] -= 0.00015;  // now 0.5 % of dt: below the 1 % threshold
  EXPECT_TRUE(infer_rate(t).warnings.empty());
}

TEST(InferRate, QuantisedClockGivesTheMeanRate) {
  // A 99.8 Hz IMU stamped in whole milliseconds: steps of 10 and 11 ms; the median (10 ms) alone
  // would say 100 Hz.
  std::vector<double> t;
  for (int i = 0; i < 5000; ++i) t.push_back(std::floor(i * (1000.0 / 99.8)) * 1e-3);
  const RateInfo r = infer_rate(t);
  EXPECT_NEAR(r.median_dt_s, 0.010, 1e-12);
  // Mean over 4999 intervals of floor-rounded stamps: within 1 ms / (4999 · 10 ms) = 2e-5 relative.
  EXPECT_NEAR(r.rate_hz, 99.8, 99.8 * 2.1e-5);
  EXPECT_EQ(r.gap_count, 0u);  // 11 ms < 1.5 · 10 ms
}

TEST(InferRate, NonMonotonicIsReportedNotThrown) {
  const RateInfo r = infer_rate(std::vector<double>{0.0, 1.0, 0.5, 2.0});
  EXPECT_FALSE(r.monotonic);
  EXPECT_EQ(r.first_non_monotonic_index, 2u);
  EXPECT_THAT(r.error, HasSubstr("t[2] = 0.5 after t[1] = 1"));
  EXPECT_FALSE(infer_rate(std::vector<double>{0.0, 1.0, 1.0}).monotonic);  // repeated stamp
}

TEST(InferRate, BadInput) {
  EXPECT_THROW(infer_rate(std::vector<double>{1.0}), InvalidArgument);
  EXPECT_THROW(infer_rate(std::vector<double>{}), InvalidArgument);
  EXPECT_THROW(infer_rate(std::vector<double>{0.0, NAN, 2.0}), InvalidArgument);
  RateOptions o;
  o.gap_factor = 1.0;
  EXPECT_THROW(infer_rate(uniform_times(3, 1.0), o), InvalidArgument);
}

}  // namespace
}  // namespace latent::io
