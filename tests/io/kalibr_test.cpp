#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/io/kalibr.hpp"
#include "testing/temp_dir.hpp"

namespace latent::io {
namespace {

using ::latent::testing::list_dir;
using ::latent::testing::read_bytes;
using ::testing::HasSubstr;

KalibrImu example() {
  KalibrImu k;
  k.gyroscope_noise_density = 1.6968e-04;
  k.gyroscope_random_walk = 1.9393e-05;
  k.accelerometer_noise_density = 2.0e-3;
  k.accelerometer_random_walk = 3.0e-3;
  k.update_rate = 200.0;
  k.rostopic = "/imu0";
  return k;
}

TEST(Kalibr, WritesKeysValuesAndUnits) {
  latent::testing::TempDir dir;
  write_kalibr_imu_yaml(dir / "imu.yaml", example());
  const std::string text = read_bytes(dir / "imu.yaml");
  EXPECT_THAT(text, HasSubstr("rad / s / sqrt(Hz)"));
  EXPECT_THAT(text, HasSubstr("rad / s^2 / sqrt(Hz)"));
  EXPECT_THAT(text, HasSubstr("m / s^2 / sqrt(Hz)"));
  EXPECT_THAT(text, HasSubstr("m / s^3 / sqrt(Hz)"));
  const YAML::Node y = YAML::LoadFile((dir / "imu.yaml").string());
  // Values round-trip exactly (shortest representation).
  EXPECT_EQ(y["gyroscope_noise_density"].as<double>(), 1.6968e-04);
  EXPECT_EQ(y["gyroscope_random_walk"].as<double>(), 1.9393e-05);
  EXPECT_EQ(y["accelerometer_noise_density"].as<double>(), 2.0e-3);
  EXPECT_EQ(y["accelerometer_random_walk"].as<double>(), 3.0e-3);
  EXPECT_EQ(y["update_rate"].as<double>(), 200.0);
  EXPECT_EQ(y["rostopic"].as<std::string>(), "/imu0");
  // PyYAML (YAML 1.1, Kalibr) reads "1e-05" as a string: exponents carry a dot and a sign.
  EXPECT_THAT(text, HasSubstr("gyroscope_random_walk: 1.9393e-05"));
  EXPECT_THAT(text, HasSubstr("update_rate: 200.0"));
}

TEST(Kalibr, BadValuesThrowAndWriteNothing) {
  latent::testing::TempDir dir;
  KalibrImu k = example();
  k.gyroscope_noise_density = NAN;
  EXPECT_THROW(write_kalibr_imu_yaml(dir / "a.yaml", k), InvalidArgument);
  k = example();
  k.accelerometer_random_walk = -1.0;
  EXPECT_THROW(write_kalibr_imu_yaml(dir / "a.yaml", k), InvalidArgument);
  k = example();
  k.update_rate = 0.0;
  EXPECT_THROW(write_kalibr_imu_yaml(dir / "a.yaml", k), InvalidArgument);
  k = example();
  k.rostopic = "/imu0\nevil: 1";
  EXPECT_THROW(write_kalibr_imu_yaml(dir / "a.yaml", k), InvalidArgument);
  EXPECT_THROW(write_kalibr_imu_yaml(dir / "nodir" / "a.yaml", example()), IoError);
  EXPECT_TRUE(list_dir(dir.path()).empty());
}

}  // namespace
}  // namespace latent::io
