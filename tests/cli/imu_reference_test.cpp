// `latent imu` end to end on the real recordings of ../shared/data (label "reference"): the
// ADIS16405 replicate 1 (gyros in deg/s, accelerometers in g) and the MTi-G gyro X (rad/s, with
// outliers). docs/validation.md ("latent imu on real recordings") shows their tables.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "testing/shared_data.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(ImuReference, Adis16405CalibratesSixAxesAndGmwmAgreesWithTheReadOffs) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  TempDir dir;
  const auto in = shared / "imu" / "adis16405" / "adis16405_imu1_100Hz.csv.gz";
  const auto r =
      run_cli("imu '" + in.string() + "' --rate 100 --gyro-unit deg/s --accel-unit g -q -o '" +
                  (dir / "calib").string() + "'",
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"summary.json", "summary.csv", "imu.yaml", "report.html", "gyro_models.txt",
                        "accel_models.txt", "model_gyro_x.txt"})
    EXPECT_TRUE(fs::is_regular_file(dir / "calib" / f)) << f;
  const json j = json::parse(read_file(dir / "calib" / "summary.json"));
  ASSERT_EQ(j["axes"].size(), 6u);
  // The GMWM's white-noise density and bias instability against the IEEE 952 read-offs of the same
  // curve: they measure the same thing two ways. B agrees within 25 % (the read-off lines touch a
  // noisy curve; the model's B is read off the fitted AD). For N, an axis whose selected model
  // does not follow the AD around 1 s (on this recording the fast GM of the decimation filter
  // fits the smallest scales, which weigh most, and overshoots the AD at 0.1–10 s by up to 20 %)
  // differs by more than 25 %, and then the summary and stderr say so, naming the axis. The
  // datasheet's ARW is 2.0 deg/√h.
  std::vector<std::string> warnings;
  for (const auto& w : j["warnings"]) warnings.push_back(w.get<std::string>());
  int rows = 0, warned = 0;
  for (const auto& row : j["datasheet"]) {
    if (row["symbol"] != "N" && row["symbol"] != "B") continue;
    ASSERT_FALSE(row["gmwm"].is_null()) << row;
    const double g = row["gmwm"]["value"].get<double>(), a = row["allan"].get<double>();
    const std::string column = row["column"].get<std::string>();
    const bool flagged = std::any_of(warnings.begin(), warnings.end(), [&](const std::string& w) {
      return w.rfind(column + ": the selected model's white-noise density", 0) == 0;
    });
    const bool inside = g > 0.75 * a && g < 1.25 * a;
    if (row["symbol"] == "B") {
      EXPECT_TRUE(inside) << row;
    } else {
      EXPECT_NE(inside, flagged) << row;  // warned exactly when outside
      if (flagged) {
        EXPECT_NE(r.err.find("warning: " + column + ": the selected model"), std::string::npos)
            << r.err;
      }
      warned += flagged;
      EXPECT_LT(g, 1.5 * a) << row;
    }
    if (row["quantity"] == "angle_random_walk") {
      EXPECT_GT(g, 1.5) << row;
      EXPECT_LT(g, 3.0) << row;
    }
    ++rows;
  }
  EXPECT_EQ(static_cast<std::size_t>(warned), warnings.size());
  EXPECT_EQ(rows, 12);
  const YAML::Node y = YAML::LoadFile((dir / "calib" / "imu.yaml").string());
  EXPECT_DOUBLE_EQ(y["update_rate"].as<double>(), 100.0);
  EXPECT_GT(y["gyroscope_noise_density"].as<double>(), 0.0);
  EXPECT_GT(y["accelerometer_noise_density"].as<double>(), 0.0);
}

TEST(ImuReference, MtigGyroAloneRunsRobustlyWithoutKalibr) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  TempDir dir;
  const auto in = shared / "imu" / "mtig_contaminated" / "mtig_cont_imu1_gyroX_100Hz.csv.gz";
  const auto r = run_cli("imu '" + in.string() + "' --rate 100 --gyro-unit rad/s --robust -o '" +
                             (dir / "calib").string() + "'",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no imu.yaml"), std::string::npos) << r.out;
  const json j = json::parse(read_file(dir / "calib" / "summary.json"));
  ASSERT_EQ(j["axes"].size(), 1u);
  EXPECT_EQ(
      j["axes"][0]["selection"]["fit"]["wv"]["estimator"].get<std::string>().rfind("robust", 0),
      0u);
  EXPECT_TRUE(fs::is_regular_file(dir / "calib" / "report.html"));
}

}  // namespace
}  // namespace latent::testing
