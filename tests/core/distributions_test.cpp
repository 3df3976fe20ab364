#include "latent/core/distributions.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/core/series.hpp"

namespace latent {
namespace {

TEST(Distributions, KnownQuantiles) {
  // Tabulated values (Abramowitz & Stegun 26.2, 26.4).
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(chi2_quantile(0.95, 1.0), 3.841458820694124, 1e-10);
  EXPECT_NEAR(chi2_quantile(0.025, 10.0), 3.246972780236841, 1e-10);
  EXPECT_NEAR(chi2_cdf(chi2_quantile(0.3, 2.5), 2.5), 0.3, 1e-12);
  EXPECT_NEAR(chi2_sf(chi2_quantile(0.999, 4.0), 4.0), 0.001, 1e-12);
}

TEST(Distributions, RejectsBadArguments) {
  EXPECT_THROW(normal_quantile(0.0), InvalidArgument);
  EXPECT_THROW(normal_quantile(1.0), InvalidArgument);
  EXPECT_THROW(chi2_quantile(0.5, 0.0), InvalidArgument);
}

TEST(Series, RateAndFiniteChecks) {
  EXPECT_THROW(require_valid_rate(0.0), InvalidArgument);
  EXPECT_THROW(require_valid_rate(-1.0), InvalidArgument);
  EXPECT_NO_THROW(require_valid_rate(100.0));
  std::vector<double> x = {1.0, 2.0, std::nan(""), 4.0};
  try {
    require_finite(x, "gyro_x");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 2 is NaN"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace latent
