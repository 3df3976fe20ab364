// `latent regress` on the GNSS series of ../shared/data/gnss (label "reference"), against the
// published GMWMX and Hector MLE results for DOBS (../shared/data/README.md).
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "json_rows.hpp"
#include "testing/shared_data.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

using nlohmann::json;

json regress_json(const std::string& args, const TempDir& dir) {
  const auto r = run_cli("regress " + args + " --json -q", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return json::object();
  return json::parse(r.out);
}

TEST(RegressReference, DobsAgainstPublishedGmwmxAndHector) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  TempDir dir;
  const json j = regress_json(
      "'" + (shared / "gnss/dobs_gmwmx_example.mom").string() + "' --model WN+PL --per day", dir);
  ASSERT_FALSE(j.empty());
  EXPECT_EQ(j["n_observed"], 5559);
  EXPECT_EQ(j["steps_mjd"].size(), 2u);  // the file's two offsets
  const auto& trend = named(j["coefficients"], "trend");
  // The GMWMX trend is the OLS trend: the published 8.351512e-06 m/day (printed to 7 digits).
  EXPECT_NEAR(trend["value"].get<double>(), 8.351512e-06, 1e-12);
  // Within one of its standard errors of Hector's MLE trend 8.451006e-06 (the criterion).
  EXPECT_LT(std::abs(trend["value"].get<double>() - 8.451006e-06), trend["se"].get<double>());
  // The noise: the published GMWMX has d = 0.4999 at its bound, WN σ² 7.916985e-07 and PL σ²
  // 2.525867e-07. Ours reaches κ = −1 (d = 0.5, the same bound) with the variances within 2 % and
  // 4 %: the criteria differ (the exact expected WV of the projected residuals, here; an
  // interpolated one and Ω from the WV's interval widths, there).
  EXPECT_EQ(j["status"], "at_bound");
  EXPECT_LT(named(j["noise"], "PL.kappa")["value"].get<double>(), -0.999);
  EXPECT_NEAR(named(j["noise"], "WN.sigma2")["value"].get<double>(), 7.916985e-07,
              0.02 * 7.916985e-07);
  EXPECT_NEAR(named(j["noise"], "PL.sigma2")["value"].get<double>(), 2.525867e-07,
              0.04 * 2.525867e-07);
  // Coloured noise: the honest trend error is several times the white-noise one.
  EXPECT_GT(trend["se"].get<double>(), 5 * trend["se_white_noise"].get<double>());
}

TEST(RegressReference, DobsMleAgreesWithHectorToItsPrintedPrecision) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  TempDir dir;
  const json j = regress_json("'" + (shared / "gnss/dobs_gmwmx_example.mom").string() +
                                  "' --model WN+PL --method mle --per day",
                              dir);
  ASSERT_FALSE(j.empty());
  EXPECT_EQ(j["status"], "ok");
  // Hector's MLE (../shared/data/README.md): trend 8.451006e-06 m/day, WN σ² 7.779727e-07, PL σ²
  // 2.700504e-07, d 0.485497, printed to 7 significant digits (d to 6 decimals). Ours agrees to
  // 6 digits (measured: 8.4509955e-06, 7.779686e-07, 2.700488e-07, 0.4854966): relative
  // differences of 1.2e-6, 5e-6, 6e-6 and 1e-6. On our likelihood Hector's point is 8.6e-8 below
  // our maximum in −2 log L (RegressMleReference.DobsHectorPointIsOnTheSameFlatMaximum): the same
  // flat top, where two optimisers stopped. Bounds: 3e-6 relative for the trend, 1.5e-5 for the
  // variances.
  EXPECT_NEAR(named(j["coefficients"], "trend")["value"].get<double>(), 8.451006e-06,
              3e-6 * 8.451006e-06);
  EXPECT_NEAR(named(j["noise"], "WN.sigma2")["value"].get<double>(), 7.779727e-07,
              1.5e-5 * 7.779727e-07);
  EXPECT_NEAR(named(j["noise"], "PL.sigma2")["value"].get<double>(), 2.700504e-07,
              1.5e-5 * 2.700504e-07);
  EXPECT_NEAR(-0.5 * named(j["noise"], "PL.kappa")["value"].get<double>(), 0.485497, 3e-6);
}

TEST(RegressReference, ColaLhasP156) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  TempDir dir;
  const std::string g = (shared / "gnss").string();
  // COLA: the .mom and the CSV hold the same series; with the .mom's four offsets as --steps the
  // two fits are identical.
  const json mom = regress_json("'" + g + "/cola_PBO_dE.mom' --model WN+FL", dir);
  const json csv = regress_json("'" + g +
                                    "/cola_PBO_dE.csv' --model WN+FL --steps "
                                    "52799,52887.791667,53662,54119.734028",
                                dir);
  ASSERT_FALSE(mom.empty());
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(mom["n_observed"], 7047);
  EXPECT_NEAR(named(mom["coefficients"], "trend")["value"].get<double>(),
              named(csv["coefficients"], "trend")["value"].get<double>(), 1e-12);
  EXPECT_NEAR(named(mom["coefficients"], "trend")["se"].get<double>(),
              named(csv["coefficients"], "trend")["se"].get<double>(), 1e-12);
  // LHAS (.tenv3 with gaps) and P156 (.pos): every component fits.
  for (const char* c : {"north", "east", "up"}) {
    const json t =
        regress_json("'" + g + "/LHAS_NGL_example.tenv3' --model WN+FL --component " + c, dir);
    ASSERT_FALSE(t.empty());
    EXPECT_GT(t["missing_fraction"].get<double>(), 0.0);
    EXPECT_NE(t["status"], "not_converged");
    const json p =
        regress_json("'" + g + "/P156_PBO_example.pos' --model WN+FL --component " + c, dir);
    ASSERT_FALSE(p.empty());
    EXPECT_NE(p["status"], "not_converged");
  }
}

}  // namespace
}  // namespace latent::testing
