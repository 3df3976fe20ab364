// `latent imu` end to end on the real recordings of ../shared/data (label "reference"): the
// ADIS16405 replicate 1 (gyros in deg/s, accelerometers in g) and the MTi-G gyro X (rad/s, with
// outliers). docs/validation.md ("latent imu on real recordings") shows their tables.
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
  // curve: they measure the same thing two ways and agree within 25 % (the read-off lines touch a
  // noisy curve; the model's B is read off the fitted AD). The datasheet's ARW is 2.0 deg/√h.
  int rows = 0;
  for (const auto& row : j["datasheet"]) {
    if (row["symbol"] != "N" && row["symbol"] != "B") continue;
    ASSERT_FALSE(row["gmwm"].is_null()) << row;
    const double g = row["gmwm"]["value"].get<double>(), a = row["allan"].get<double>();
    EXPECT_GT(g, 0.75 * a) << row;
    EXPECT_LT(g, 1.25 * a) << row;
    if (row["quantity"] == "angle_random_walk") {
      EXPECT_GT(g, 1.5) << row;
      EXPECT_LT(g, 3.0) << row;
    }
    ++rows;
  }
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
