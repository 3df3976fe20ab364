// `latent regress` on generated GNSS files: outputs (table, --json, --csv, -o), trend units, steps
// from the header and the command line, several stations, --keep-going.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "json_rows.hpp"
#include "latent/process/model.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

constexpr double kTrendPerDay = 3e-3 / 365.25;  // 3 mm/yr

// A .mom of `days` daily values (every `gap`-th day missing): 3 mm/yr, 2 mm annual, a 4 mm step at
// MJD 55500 (written as a header offset), WN + AR1 noise.
void write_mom(const std::filesystem::path& p, int days, std::uint64_t seed, int gap = 0) {
  const auto m = process::Model::parse("WN(1e-6)+AR1(0.97,3e-8)");
  std::vector<double> e(static_cast<std::size_t>(days));
  m.simulate(seed, e);
  std::ofstream f(p);
  f << "# sampling period 1.000000\n# offset 55500.000000\n";
  const double t0 = 55000.5, tmid = t0 + (days - 1) / 2.0;
  for (int k = 0; k < days; ++k) {
    if (gap > 0 && k % gap == 1) continue;
    const double t = t0 + k;
    const double y = 0.02 + kTrendPerDay * (t - tmid) + 2e-3 * std::cos(2 * M_PI * t / 365.25) +
                     (t > 55500 ? 4e-3 : 0.0) + e[static_cast<std::size_t>(k)];
    char line[64];
    std::snprintf(line, sizeof line, "%.1f %.7f\n", t, y);
    f << line;
  }
}

class RegressCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    write_mom(dir_->path() / "a.mom", 2500, 1, 9);
    write_mom(dir_->path() / "b.mom", 2000, 2);
    std::ofstream(dir_->path() / "broken.mom") << "55000.5 0.1\n55001.5 oops\n";
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string q(const std::string& name) {
    return "'" + (dir_->path() / name).string() + "'";
  }
  static TempDir* dir_;
};
TempDir* RegressCli::dir_ = nullptr;

TEST_F(RegressCli, JsonHasCoefficientsNoiseAndSeries) {
  const auto r = run_cli("regress " + q("a.mom") + " --model WN+AR1 --json", dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["command"], "regress");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["n_grid"], 2500);
  EXPECT_EQ(j["n_observed"], 2500 - 278);
  EXPECT_NEAR(j["missing_fraction"].get<double>(), 278.0 / 2500, 1e-12);
  ASSERT_EQ(j["steps_mjd"].size(), 1u);  // the header offset
  const auto& trend = named(j["coefficients"], "trend");
  EXPECT_EQ(trend["unit"], "m/yr");
  // Within 4 standard errors of the truth; the white-noise error is smaller.
  EXPECT_LT(std::abs(trend["value"].get<double>() - 3e-3), 4 * trend["se"].get<double>());
  EXPECT_LT(trend["se_white_noise"].get<double>(), trend["se"].get<double>());
  const auto& step = named(j["coefficients"], "step_55500");
  EXPECT_LT(std::abs(step["value"].get<double>() - 4e-3), 4 * step["se"].get<double>());
  EXPECT_EQ(named(j["noise"], "WN.sigma2")["unit"], "m²");
  EXPECT_EQ(j["residual_wv"]["variance"].size(), j["residual_wv"]["fitted"].size());
  EXPECT_EQ(j["series"]["mjd"].size(), 2500u);
  EXPECT_TRUE(j["series"]["value"][1].is_null());  // a missing day
  EXPECT_THAT(j["noise_model"].get<std::string>(), HasSubstr("AR1(phi="));
}

TEST_F(RegressCli, CsvRowsAndTrendUnit) {
  auto r = run_cli("regress " + q("a.mom") + " --model WN+AR1 --csv", dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("name,value,se,lo,hi,unit\n")) << r.out;
  EXPECT_THAT(r.out, HasSubstr("\ntrend,"));
  EXPECT_THAT(r.out, HasSubstr(",m/yr\n"));
  EXPECT_THAT(r.out, HasSubstr("\nAR1.phi,"));
  r = run_cli("regress " + q("a.mom") + " --model WN+AR1 --csv --per day", dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(",m/day\n"));
  // -o by extension, and the table on the terminal shows mm/yr.
  r = run_cli("regress " + q("a.mom") + " --model WN+AR1 -o " + q("out.csv"), dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("mm/yr"));
  EXPECT_TRUE(read_file(dir_->path() / "out.csv").starts_with("name,value,se,lo,hi,unit\n"));
}

TEST_F(RegressCli, StepsFromTheCommandLineAndOls) {
  const auto r = run_cli("regress " + q("b.mom") +
                             " --model WN+AR1 --steps 2011-06-01,55900 --no-header-offsets "
                             "--seasonal 2 --method ols --json",
                         dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["steps_mjd"].size(), 2u);
  (void)named(j["coefficients"], "step_55713");  // 2011-06-01
  (void)named(j["coefficients"], "semiannual_cos");
  EXPECT_TRUE(j["noise"].empty());
  const auto& trend = named(j["coefficients"], "trend");
  EXPECT_DOUBLE_EQ(trend["se"].get<double>(), trend["se_white_noise"].get<double>());
}

TEST_F(RegressCli, SeveralStationsAndKeepGoing) {
  auto r = run_cli("regress " + q("a.mom") + " " + q("b.mom") + " --model WN+AR1 --csv -j 2",
                   dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("station,component,file,name,value,se,lo,hi,unit\n"));
  EXPECT_THAT(r.out, HasSubstr("\na,,"));
  EXPECT_THAT(r.out, HasSubstr("\nb,,"));
  // A bad file stops the run (exit 2, no output file) unless --keep-going.
  r = run_cli("regress " + q("a.mom") + " " + q("broken.mom") + " --model WN -o " + q("n.json"),
              dir_->path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("oops"));
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "n.json"));
  r = run_cli("regress " + q("a.mom") + " " + q("broken.mom") + " --model WN --keep-going --json",
              dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["stations"].size(), 2u);
  EXPECT_EQ(j["stations"][0]["status"], "ok");
  EXPECT_EQ(j["stations"][1]["status"], "error");
  EXPECT_THAT(j["stations"][1]["message"].get<std::string>(), HasSubstr("oops"));
}

}  // namespace
}  // namespace latent::testing
