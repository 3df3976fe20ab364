// Reads the real ADIS16405 recording of ../shared/data (label "reference").
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "latent/io/csv.hpp"
#include "latent/io/series_reader.hpp"
#include "testing/shared_data.hpp"

namespace latent::io {
namespace {

using ::testing::ElementsAre;

TEST(AdisReference, ReadsOneMillionRowsOfSixNamedColumns) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto path = shared / "imu/adis16405/adis16405_imu1_100Hz.csv.gz";
  const Table t = read_table(path);
  // Row count, header and values from `zcat ... | head -3` and `| wc -l` (1 000 001 lines).
  ASSERT_EQ(t.rows(), 1000000u);
  EXPECT_THAT(t.names(),
              ElementsAre("gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"));
  // First row: -0.05,-0.3,0.7,-0.00666,0,-1.01565 (parsing is exact: compare doubles with ==).
  EXPECT_EQ(t.columns[0].values[0], -0.05);
  EXPECT_EQ(t.columns[1].values[0], -0.3);
  EXPECT_EQ(t.columns[2].values[0], 0.7);
  EXPECT_EQ(t.columns[3].values[0], -0.00666);
  EXPECT_EQ(t.columns[4].values[0], 0.0);
  EXPECT_EQ(t.columns[5].values[0], -1.01565);
  // Second row: 0.35,-0.3,0.45,-0.00999,0,-1.01898.
  EXPECT_EQ(t.columns[0].values[1], 0.35);
  EXPECT_EQ(t.columns[5].values[1], -1.01898);
  for (const auto& c : t.columns) {
    for (double v : c.values) ASSERT_TRUE(std::isfinite(v)) << c.name;
  }
}

TEST(AdisReference, ReadSeriesSelectsAxes) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  SeriesReadOptions opt;
  opt.rate_hz = 100.0;  // data/README.md: 100 Hz
  opt.csv.columns = "gyro_z,0";
  const auto s = read_series(shared / "imu/adis16405/adis16405_imu1_100Hz.csv.gz", opt);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "gyro_z");
  EXPECT_EQ(s[1].name, "gyro_x");
  EXPECT_EQ(s[0].size(), 1000000u);
  EXPECT_EQ(s[0].samples[0], 0.7);
  EXPECT_EQ(s[0].rate_hz, 100.0);
}

}  // namespace
}  // namespace latent::io
