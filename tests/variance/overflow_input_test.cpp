// Issue 9 row 12: values whose squares or differences overflow are bad input for the variance
// estimators, never a NaN result with status ok.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/screen.hpp"
#include "latent/variance/allan_variance.hpp"
#include "latent/variance/wavelet_variance.hpp"
#include "testing/messages.hpp"

namespace lv = latent::variance;

namespace {

std::vector<double> alternating(double a, std::size_t n = 1024) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = (i * 7 % 3 ? a : -a);
  return x;
}

template <typename F>
std::string error_of(F&& f) {
  return latent::testing::message_of<latent::InvalidArgument>(std::forward<F>(f));
}

void expect_overflow_message(const std::string& e) {
  EXPECT_NE(e.find("largest |value| 1e+308"), std::string::npos) << e;
  EXPECT_NE(e.find("limit"), std::string::npos) << e;
}

}  // namespace

TEST(OverflowInput, AllanRejectsValuesNearDblMax) {
  // Old code: dev nan with interval [0, 0].
  const auto x = alternating(1e308);
  expect_overflow_message(error_of([&] { lv::allan_variance(x, 1.0); }));
}

TEST(OverflowInput, WaveletVarianceRejectsValuesNearDblMax) {
  // Old code: status numerical_failure.
  const auto x = alternating(1e308);
  expect_overflow_message(error_of([&] { lv::wavelet_variance(x); }));
  lv::WaveletVarianceOptions robust;
  robust.robust = true;
  expect_overflow_message(error_of([&] { lv::wavelet_variance(x, robust); }));
}

TEST(OverflowInput, LargestAcceptedValuesGiveFiniteResults) {
  // At the limit every estimate is finite (the limit is what the estimators can carry).
  const auto x = alternating(latent::kMaxAbsSample);
  const auto wv = lv::wavelet_variance(x);
  EXPECT_EQ(wv.status, latent::Status::ok);
  EXPECT_TRUE(wv.variance.allFinite());
  lv::WaveletVarianceOptions robust;
  robust.robust = true;
  const auto rwv = lv::wavelet_variance(x, robust);
  EXPECT_TRUE(rwv.variance.allFinite());
  const auto av = lv::allan_variance(x, 1.0);
  EXPECT_TRUE(av.variance.allFinite());
}
