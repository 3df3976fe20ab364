#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/io/csv.hpp"
#include "testing/temp_dir.hpp"

namespace latent::io {
namespace {

using ::latent::testing::list_dir;
using ::latent::testing::read_bytes;
using ::testing::ElementsAre;

TEST(CsvWriter, HeaderWithUnitsAndShortestValues) {
  latent::testing::TempDir dir;
  Table t;
  t.time = Column{"time", "s", {0.0, 0.01}};
  t.add_column("gyro_x", {0.1, -2.5e-7}, "rad/s");
  t.add_column("n", {1.0, std::numeric_limits<double>::quiet_NaN()});
  write_csv(dir / "o.csv", t);
  EXPECT_EQ(read_bytes(dir / "o.csv"), "time[s],gyro_x[rad/s],n\n0,0.1,1\n0.01,-2.5e-07,nan\n");
}

TEST(CsvWriter, RoundTripIsBitExact) {
  latent::testing::TempDir dir;
  Rng rng(20240607);  // fixed seed
  Table t;
  std::vector<double> a(1000), b(1000);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = rng.normal() * std::pow(10.0, static_cast<double>(static_cast<int>(i % 40) - 20));
    b[i] = rng.uniform();
  }
  a[3] = std::numeric_limits<double>::denorm_min();
  a[4] = std::numeric_limits<double>::max();
  a[5] = -0.0;
  t.add_column("a", a, "deg/s");
  t.add_column("b", b);
  for (const char* name : {"r.csv", "r.tsv"}) {
    CsvWriteOptions w;
    w.delimiter = std::string_view(name).ends_with(".tsv") ? '\t' : ',';
    write_csv(dir / name, t, w);
    const Table back = read_table(dir / name);
    ASSERT_EQ(back.rows(), 1000u);
    EXPECT_THAT(back.names(), ElementsAre("a", "b"));
    EXPECT_EQ(back.columns[0].unit, "deg/s");
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(back.columns[0].values[i], a[i]) << i;
      ASSERT_EQ(back.columns[1].values[i], b[i]) << i;
    }
    EXPECT_TRUE(std::signbit(back.columns[0].values[5]));
  }
}

TEST(CsvWriter, GzipRoundTrip) {
  latent::testing::TempDir dir;
  Table t;
  t.add_column("x", {1.5, 2.25, -3.125});
  write_csv(dir / "x.csv", t);
  latent::testing::write_gzip(dir / "x.csv.gz", read_bytes(dir / "x.csv"));
  EXPECT_THAT(read_table(dir / "x.csv.gz").columns[0].values, ElementsAre(1.5, 2.25, -3.125));
}

TEST(CsvWriter, QuotesAwkwardNames) {
  latent::testing::TempDir dir;
  Table t;
  t.add_column("a,b", {1.0});
  t.add_column("say \"x\" #1", {2.0});
  write_csv(dir / "q.csv", t);
  const Table back = read_table(dir / "q.csv");
  EXPECT_THAT(back.names(), ElementsAre("a,b", "say \"x\" #1"));
}

TEST(CsvWriter, BadInputLeavesNoFile) {
  latent::testing::TempDir dir;
  Table empty;
  EXPECT_THROW(write_csv(dir / "e.csv", empty), InvalidArgument);
  Table ragged;
  ragged.columns.push_back(Column{"a", "", {1.0, 2.0}});
  ragged.columns.push_back(Column{"b", "", {1.0}});
  EXPECT_THROW(write_csv(dir / "r.csv", ragged), InvalidArgument);
  EXPECT_THROW(write_csv(dir / "missing" / "r.csv", empty), InvalidArgument);
  Table ok;
  ok.add_column("a", {1.0});
  EXPECT_THROW(write_csv(dir / "missing" / "r.csv", ok), IoError);
  EXPECT_TRUE(list_dir(dir.path()).empty());
}

TEST(Table, AddColumnChecksLength) {
  Table t;
  t.add_column("a", {1.0, 2.0});
  EXPECT_THROW(t.add_column("b", {1.0}), InvalidArgument);
  EXPECT_THROW(t.index_of("zz"), InvalidArgument);
  EXPECT_EQ(t.index_of("a"), 0u);
}

TEST(Table, ParseColumnHeader) {
  EXPECT_EQ(parse_column_header("gyro_x[deg/s]").unit, "deg/s");
  EXPECT_EQ(parse_column_header("gyro_x[deg/s]").name, "gyro_x");
  EXPECT_EQ(parse_column_header(" acc (m/s^2) ").name, "acc");
  EXPECT_EQ(parse_column_header(" acc (m/s^2) ").unit, "m/s^2");
  EXPECT_EQ(parse_column_header("f(x)").name, "f");   // brackets at the end are a unit
  EXPECT_EQ(parse_column_header("[s]").name, "[s]");  // no name before: all name
  EXPECT_EQ(parse_column_header("plain").unit, "");
}

}  // namespace
}  // namespace latent::io
