// Issue 9 rows 11 and 12 for the likelihood estimators: an unmodelled mean, a constant series and
// overflowing values.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/series.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/em.hpp"
#include "latent/statespace/mle.hpp"
#include "testing/messages.hpp"

namespace ss = latent::statespace;
using latent::process::Model;

namespace {

constexpr double kSigma2 = 1e-4;
constexpr std::size_t kN = 20000;

// The w.csv (WN σ² = 1e-4, N = 20000) plus 0.5.
std::vector<double> offset_white_noise() {
  std::vector<double> y(kN);
  Model::parse("WN(sigma2=1e-4)").simulate(9, y);
  for (double& v : y) v += 0.5;
  return y;
}

latent::SeriesView view(const std::vector<double>& y) {
  latent::SeriesView s;
  s.samples = y;
  s.rate_hz = 1.0;
  s.name = "x";
  return s;
}

template <typename F>
std::string error_of(F&& f) {
  return latent::testing::message_of<latent::InvalidArgument>(std::forward<F>(f));
}

// σ̂² of WN after removing the sample mean has SD σ²√(2/N) (χ²_{N−1}/N); the removed mean has SD
// σ/√N. Bounds: 5 SDs.
void expect_wn_fit(const Model& m, bool removed, double mean) {
  EXPECT_NEAR(m.values()[0], kSigma2, 5 * kSigma2 * std::sqrt(2.0 / kN));
  EXPECT_TRUE(removed);
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(kSigma2 / kN));
}

}  // namespace

TEST(LikelihoodMean, MleRemovesAnUnmodelledMeanAndSaysSo) {
  // Old code: σ̂² = 0.2502 (the mean read as noise), status ok.
  const auto y = offset_white_noise();
  const auto r = ss::fit_mle(view(y), Model::parse("WN"));
  ASSERT_EQ(r.status, latent::Status::ok) << r.message;
  expect_wn_fit(r.model, r.mean_removed, r.removed_mean);
  EXPECT_NE(r.message.find("mean"), std::string::npos) << r.message;
}

TEST(LikelihoodMean, EmRemovesAnUnmodelledMeanAndSaysSo) {
  const auto y = offset_white_noise();
  const auto r = ss::fit_em(view(y), Model::parse("WN"));
  ASSERT_EQ(r.status, latent::Status::ok) << r.message;
  expect_wn_fit(r.model, r.mean_removed, r.removed_mean);
  EXPECT_NE(r.message.find("mean"), std::string::npos) << r.message;
}

TEST(LikelihoodMean, ALevelCarryingModelKeepsTheMean) {
  // RW's diffuse state absorbs a constant: nothing is removed.
  std::vector<double> y(2000);
  Model::parse("RW(gamma2=1e-6)+WN(sigma2=1e-4)").simulate(3, y);
  for (double& v : y) v += 0.5;
  const auto r = ss::fit_mle(view(y), Model::parse("RW+WN"));
  EXPECT_FALSE(r.mean_removed);
  EXPECT_EQ(r.removed_mean, 0.0);
}

TEST(LikelihoodInput, ConstantSeriesIsBadInput) {
  // Old code: EM reported WN(2.25) with status ok on the constant 1.5.
  const std::vector<double> c(500, 1.5);
  for (const std::string& e : {error_of([&] { ss::fit_em(view(c), Model::parse("WN")); }),
                               error_of([&] { ss::fit_mle(view(c), Model::parse("WN")); })}) {
    EXPECT_NE(e.find("constant series"), std::string::npos) << e;
    EXPECT_NE(e.find("series 'x'"), std::string::npos) << e;
  }
}

TEST(LikelihoodInput, OverflowingValuesAreBadInput) {
  std::vector<double> big(200);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = (i % 3 ? 1e308 : -1e308);
  for (const std::string& e : {error_of([&] { ss::fit_em(view(big), Model::parse("WN")); }),
                               error_of([&] { ss::fit_mle(view(big), Model::parse("WN")); })}) {
    EXPECT_NE(e.find("largest |value| 1e+308"), std::string::npos) << e;
    EXPECT_NE(e.find("limit"), std::string::npos) << e;
  }
}
