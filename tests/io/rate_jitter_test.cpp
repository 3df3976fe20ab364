// Issue 9 row 7: the rate from a jittered time column, jitter vs real gaps, duplicated stamps.
#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "latent/core/random.hpp"
#include "latent/io/rate.hpp"

namespace latent::io {
namespace {

using ::testing::HasSubstr;

// t_i = dt·i + U(−w, w), fixed seed.
std::vector<double> jittered(std::size_t n, double dt, double w, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i)
    t[i] = dt * static_cast<double>(i) + w * (2.0 * rng.uniform() - 1.0);
  return t;
}

TEST(RateJitter, UniformJitterOf40PercentGivesTheNominalRateAndNoGaps) {
  // The reproducer: t_i = 0.01·i ± U(4 ms) gave 105.005 Hz and 147 "gaps" (Δt up to 18 ms
  // crossed the old fixed 15 ms threshold and were dropped from the mean). Δt − 10 ms is
  // triangular on ±8 ms: never a gap. The span rate errs by at most (2 · 4 ms) / span.
  for (std::size_t n : {2000u, 20000u}) {
    const auto t = jittered(n, 0.01, 0.004, 42 + n);
    const RateInfo r = infer_rate(t);
    const double span = 0.01 * static_cast<double>(n - 1);
    EXPECT_NEAR(r.rate_hz, 100.0, 100.0 * 0.008 / span) << n;
    EXPECT_EQ(r.gap_count, 0u) << n;
    EXPECT_EQ(r.missing_samples, 0u) << n;
    // The median Δt is within a few jitter-SDs/√N of 10 ms: the check on the rate agrees.
    EXPECT_NEAR(r.median_rate_hz, 100.0, 1.0) << n;
    // RMS of a triangular(±8 ms) Δt error: 8/√6 = 3.27 ms; N ≥ 2000 keeps it within 10 %.
    EXPECT_NEAR(r.jitter_rms_s, 0.008 / std::sqrt(6.0), 0.1 * 0.008 / std::sqrt(6.0)) << n;
    EXPECT_GT(r.max_rel_jitter, 0.5);  // reported as jitter, not as gaps
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_THAT(r.warnings[0], HasSubstr("jitter"));
    for (const auto& w : r.warnings) EXPECT_THAT(w, ::testing::Not(HasSubstr("gap(s)")));
  }
}

TEST(RateJitter, DroppedSamplesAreGapsWithTheirMissingCount) {
  // ±0.5 ms jitter (Δt within 9..11 ms); drop sample 500 (one missing) and 1200..1202 (three).
  auto t = jittered(3000, 0.01, 0.0005, 7);
  t.erase(t.begin() + 1200, t.begin() + 1203);
  t.erase(t.begin() + 500);
  const RateInfo r = infer_rate(t);
  EXPECT_EQ(r.gap_count, 2u);
  EXPECT_EQ(r.missing_samples, 4u);
  EXPECT_EQ(r.first_gap_index, 500u);
  EXPECT_NEAR(r.largest_gap_s, 0.04, 0.001);
  // The missing samples are counted back into the span: 2999 periods over 29.99 s ± 1 ms.
  EXPECT_NEAR(r.rate_hz, 100.0, 100.0 * 0.001 / 29.99);
  bool gap_warning = false;
  for (const auto& w : r.warnings)
    if (w.find("2 gap(s)") != std::string::npos) {
      gap_warning = true;
      EXPECT_THAT(w, HasSubstr("4 missing sample(s)"));
    }
  EXPECT_TRUE(gap_warning);
}

TEST(RateJitter, DuplicatedStampsAreNamedAsSuch) {
  std::vector<double> t = jittered(100, 0.01, 0.0, 1);
  t[30] = t[29];
  t[60] = t[59];
  const RateInfo r = infer_rate(t);
  EXPECT_FALSE(r.monotonic);
  EXPECT_EQ(r.duplicate_count, 2u);
  EXPECT_EQ(r.backward_count, 0u);
  EXPECT_EQ(r.first_non_monotonic_index, 30u);
  EXPECT_THAT(r.error, HasSubstr("t[30] = 0.29 repeats t[29] (a duplicated time stamp)"));
  EXPECT_THAT(r.error, HasSubstr("2 duplicated"));
  t[60] = t[59] - 0.001;
  const RateInfo b = infer_rate(t);
  EXPECT_EQ(b.backward_count, 1u);
}

}  // namespace
}  // namespace latent::io
