#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/io/npy.hpp"
#include "latent/io/series_reader.hpp"
#include "testing/temp_dir.hpp"

namespace latent::io {
namespace {

using ::latent::testing::message_of;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(ReadSeries, GivenRateAndUnitsFromHeader) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "imu.csv", "gyro_x[deg/s],accel_x[g]\n1,2\n3,4\n");
  SeriesReadOptions opt;
  opt.rate_hz = 100.0;
  const auto s = read_series(dir / "imu.csv", opt);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "gyro_x");
  EXPECT_EQ(s[0].unit, "deg/s");
  EXPECT_EQ(s[1].unit, "g");
  EXPECT_EQ(s[0].rate_hz, 100.0);
  EXPECT_THAT(s[1].samples, ElementsAre(2.0, 4.0));
  opt.unit = "rad/s";
  opt.csv.columns = "gyro_x";
  const auto o = read_series(dir / "imu.csv", opt);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].unit, "rad/s");
}

TEST(ReadSeries, RateInferredFromTimeColumnInMilliseconds) {
  latent::testing::TempDir dir;
  std::string text = "t[ms],x\n";
  for (int i = 0; i < 50; ++i)
    text += std::to_string(1000 + 10 * i) + "," + std::to_string(i) + "\n";
  latent::testing::write_bytes(dir / "a.csv", text);
  SeriesReadOptions opt;
  opt.csv.time_column = "t";
  const SeriesFile f = load_series(dir / "a.csv", opt);
  ASSERT_EQ(f.series.size(), 1u);
  EXPECT_EQ(f.series[0].name, "x");
  // 10 ms steps, exactly representable sums of integers × 1e-3: 100 Hz to rounding (1e-9 relative).
  EXPECT_NEAR(f.series[0].rate_hz, 100.0, 100.0 * 1e-9);
  ASSERT_TRUE(f.rate.has_value());
  EXPECT_TRUE(f.warnings.empty());
  EXPECT_EQ(f.rows, 50u);
}

TEST(ReadSeries, GivenRateDifferentFromTimeColumnWarns) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "a.csv", "t,x\n0,1\n0.1,2\n0.2,3\n");
  SeriesReadOptions opt;
  opt.csv.time_column = "0";
  opt.rate_hz = 100.0;
  const SeriesFile f = load_series(dir / "a.csv", opt);
  EXPECT_EQ(f.series[0].rate_hz, 100.0);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_THAT(f.warnings[0], HasSubstr("differs"));
}

TEST(ReadSeries, NonMonotonicTimeIsAnError) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "a.csv", "t,x\n0,1\n0.1,2\n0.1,3\n0.3,4\n");
  SeriesReadOptions opt;
  opt.csv.time_column = "t";
  EXPECT_THAT(message_of<IoError>([&] { load_series(dir / "a.csv", opt); }),
              HasSubstr("not strictly increasing: t[2]"));
}

TEST(ReadSeries, NeedsARateOrATimeColumn) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "a.csv", "x\n1\n");
  EXPECT_THAT(message_of<InvalidArgument>([&] { read_series(dir / "a.csv"); }),
              HasSubstr("rate_hz: not given and no time column"));
  SeriesReadOptions opt;
  opt.rate_hz = -1.0;
  EXPECT_THROW(read_series(dir / "a.csv", opt), InvalidArgument);
  opt.rate_hz = 0.0;
  opt.csv.time_column = "x";
  // One sample: no Δt to infer a rate from.
  EXPECT_THAT(message_of<IoError>([&] { read_series(dir / "a.csv", opt); }),
              HasSubstr("at least 2 time stamps"));
}

TEST(ReadSeries, UnknownTimeUnitNeedsAScale) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "a.csv", "t[fortnights],x\n0,1\n1,2\n");
  SeriesReadOptions opt;
  opt.csv.time_column = "t";
  EXPECT_THAT(message_of<InvalidArgument>([&] { read_series(dir / "a.csv", opt); }),
              HasSubstr("fortnights"));
  opt.time_scale_s = 1209600.0;
  EXPECT_NEAR(read_series(dir / "a.csv", opt)[0].rate_hz, 1.0 / 1209600.0, 1e-20);
}

TEST(ReadSeries, FormatByExtensionAndMagic) {
  latent::testing::TempDir dir;
  write_npy(dir / "a.npy", std::vector<double>{1.0, 2.0, 3.0});
  std::filesystem::copy_file(dir / "a.npy", dir / "a.data");  // unknown extension: magic bytes
  SeriesReadOptions opt;
  opt.rate_hz = 10.0;
  for (const char* name : {"a.npy", "a.data"}) {
    const SeriesFile f = load_series(dir / name, opt);
    EXPECT_EQ(f.format, FileFormat::npy) << name;
    EXPECT_THAT(f.series[0].samples, ElementsAre(1.0, 2.0, 3.0)) << name;
  }
  const float f32[4] = {1.0f, 2.0f, 3.0f, 4.0f};
  latent::testing::write_bytes(dir / "b.f32",
                               std::string_view(reinterpret_cast<const char*>(f32), sizeof f32));
  opt.raw_columns = 2;
  const SeriesFile r = load_series(dir / "b.f32", opt);
  EXPECT_EQ(r.format, FileFormat::raw);
  ASSERT_EQ(r.series.size(), 2u);
  EXPECT_THAT(r.series[1].samples, ElementsAre(2.0, 4.0));
  opt.csv.columns = "1";
  EXPECT_EQ(read_series(dir / "b.f32", opt).size(), 1u);
  latent::testing::write_gzip(dir / "c.txt.gz", "1 2\n3 4\n");
  opt.raw_columns = 1;
  opt.csv.columns = "";
  const SeriesFile c = load_series(dir / "c.txt.gz", opt);
  EXPECT_EQ(c.format, FileFormat::csv);
  EXPECT_THAT(c.series[1].samples, ElementsAre(2.0, 4.0));
  EXPECT_EQ(format_from_extension("x.TSV.GZ"), FileFormat::csv);
  EXPECT_EQ(format_from_extension("x.f64"), FileFormat::raw);
  EXPECT_EQ(format_from_extension("x.json"), FileFormat::detect);
}

TEST(ReadSeries, NaNKeptUnlessRequireFinite) {
  latent::testing::TempDir dir;
  latent::testing::write_bytes(dir / "a.csv", "x\n1\nnan\n3\n");
  SeriesReadOptions opt;
  opt.rate_hz = 1.0;
  EXPECT_TRUE(std::isnan(read_series(dir / "a.csv", opt)[0].samples[1]));
  opt.csv.require_finite = true;
  EXPECT_THAT(message_of<IoError>([&] { read_series(dir / "a.csv", opt); }),
              HasSubstr(":3: column 'x' (field 1): value \"nan\" is not finite"));
}

}  // namespace
}  // namespace latent::io
