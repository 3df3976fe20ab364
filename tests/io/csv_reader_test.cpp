#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"
#include "testing/temp_dir.hpp"

namespace latent::io {
namespace {

using ::latent::testing::message_of;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

Table parse(std::string_view text, CsvOptions opt = {}) { return parse_csv(text, opt, "mem.csv"); }

TEST(CsvReader, HeaderAndValues) {
  const Table t = parse("a,b,c\n1,2,3\n4.5,-6e-3,+7\n");
  ASSERT_EQ(t.cols(), 3u);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_THAT(t.names(), ElementsAre("a", "b", "c"));
  EXPECT_THAT(t.columns[0].values, ElementsAre(1.0, 4.5));
  EXPECT_THAT(t.columns[1].values, ElementsAre(2.0, -6e-3));
  EXPECT_THAT(t.columns[2].values, ElementsAre(3.0, 7.0));
  EXPECT_EQ(t.source, "mem.csv");
}

TEST(CsvReader, ParsesExactlyLikeStrtodInCLocale) {
  // Correct rounding: these decimal strings are the shortest forms of neighbouring doubles.
  const Table t =
      parse("x\n0.1\n0.30000000000000004\n2.2250738585072014e-308\n1.7976931348623157e308\n");
  EXPECT_EQ(t.columns[0].values[0], 0.1);
  EXPECT_EQ(t.columns[0].values[1], 0.1 + 0.2);
  EXPECT_EQ(t.columns[0].values[2], 2.2250738585072014e-308);
  EXPECT_EQ(t.columns[0].values[3], 1.7976931348623157e308);
}

TEST(CsvReader, NoHeaderDetectedWhenFirstLineIsNumeric) {
  const Table t = parse("1,2\n3,4\n");
  EXPECT_THAT(t.names(), ElementsAre("0", "1"));
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_THAT(t.columns[1].values, ElementsAre(2.0, 4.0));
}

TEST(CsvReader, HeaderModeForced) {
  CsvOptions opt;
  opt.header = HeaderMode::present;
  const Table t = parse("1,2\n3,4\n", opt);
  EXPECT_THAT(t.names(), ElementsAre("1", "2"));
  EXPECT_EQ(t.rows(), 1u);
  opt.header = HeaderMode::absent;
  const std::string msg = message_of<IoError>([&] { parse("a,b\n1,2\n", opt); });
  EXPECT_THAT(msg, HasSubstr("mem.csv:1:"));
  EXPECT_THAT(msg, HasSubstr("column '0' (field 1)"));
}

TEST(CsvReader, UnitsInHeader) {
  const Table t = parse("time (s),gyro_x[deg/s], gyro_y [rad/s],plain\n0,1,2,3\n");
  EXPECT_THAT(t.names(), ElementsAre("time", "gyro_x", "gyro_y", "plain"));
  EXPECT_EQ(t.columns[0].unit, "s");
  EXPECT_EQ(t.columns[1].unit, "deg/s");
  EXPECT_EQ(t.columns[2].unit, "rad/s");
  EXPECT_EQ(t.columns[3].unit, "");
}

TEST(CsvReader, QuotedHeaderFields) {
  const Table t = parse("\"gyro_x\",\"a,b\",\"say \"\"hi\"\"\"\n1,2,3\n");
  EXPECT_THAT(t.names(), ElementsAre("gyro_x", "a,b", "say \"hi\""));
  EXPECT_THAT(t.columns[2].values, ElementsAre(3.0));
}

TEST(CsvReader, QuotedNumbersAndEmptyQuoted) {
  const Table t = parse("a,b\n\"1.5\",\"\"\n");
  EXPECT_EQ(t.columns[0].values[0], 1.5);
  EXPECT_TRUE(std::isnan(t.columns[1].values[0]));
}

TEST(CsvReader, DelimiterDetection) {
  EXPECT_EQ(parse("a;b\n1;2\n").cols(), 2u);
  EXPECT_EQ(parse("a\tb\n1\t2\n").cols(), 2u);
  // No tab, ';' or ',' on the first line: runs of blanks separate the fields.
  const Table ws = parse("  a   b  c\n 1  2 3  \n4 5\t6\n");
  ASSERT_EQ(ws.cols(), 3u);
  EXPECT_THAT(ws.columns[2].values, ElementsAre(3.0, 6.0));
  // Mixed tabs and blanks need the delimiter stated (a tab on the first line means TSV).
  CsvOptions opt;
  opt.delimiter = ' ';
  EXPECT_EQ(parse("a  b\tc\n1 2\t3\n", opt).cols(), 3u);
  const Table semi = parse("a;b\n1;2\n");
  EXPECT_THAT(semi.columns[1].values, ElementsAre(2.0));
}

TEST(CsvReader, DecimalCommaWithSemicolonFailsLoudly) {
  // ';' wins over ',' so that "1,5" is reported as not a number instead of being split.
  const std::string msg = message_of<IoError>([] { parse("a;b\n1,5;2,5\n"); });
  EXPECT_THAT(msg, HasSubstr("mem.csv:2: column 'a' (field 1): cannot parse \"1,5\""));
}

TEST(CsvReader, ExplicitDelimiter) {
  CsvOptions opt;
  opt.delimiter = '|';
  const Table t = parse("a|b\n1|2\n", opt);
  EXPECT_THAT(t.columns[1].values, ElementsAre(2.0));
  opt.delimiter = 'x';
  EXPECT_THROW(parse("a\n1\n", opt), InvalidArgument);
}

TEST(CsvReader, CommentsBlankLinesCrlfBom) {
  const std::string text =
      "\xEF\xBB\xBF# recorded 2024-01-01\r\n"
      "\r\n"
      "a,b  # the header\r\n"
      "   \r\n"
      "1,2\r\n"
      "# a comment between rows\r\n"
      "3,4 # trailing comment\r\n"
      "5,6";  // no final newline
  const Table t = parse(text);
  EXPECT_THAT(t.names(), ElementsAre("a", "b"));
  EXPECT_THAT(t.columns[0].values, ElementsAre(1.0, 3.0, 5.0));
  EXPECT_THAT(t.columns[1].values, ElementsAre(2.0, 4.0, 6.0));
}

TEST(CsvReader, SkipLines) {
  CsvOptions opt;
  opt.skip_lines = 2;
  const Table t = parse("Device: ADIS16405\nRate: 100 Hz\nx\n1\n", opt);
  EXPECT_THAT(t.names(), ElementsAre("x"));
  EXPECT_THAT(t.columns[0].values, ElementsAre(1.0));
}

TEST(CsvReader, EmptyFileIsAnError) {
  EXPECT_THAT(message_of<IoError>([] { parse(""); }), HasSubstr("mem.csv: no data"));
  EXPECT_THAT(message_of<IoError>([] { parse("# only\n\n  \n"); }), HasSubstr("no data"));
}

TEST(CsvReader, HeaderOnlyIsAnError) {
  EXPECT_THAT(message_of<IoError>([] { parse("a,b\n"); }),
              HasSubstr("mem.csv: header on line 1 but no data rows"));
}

TEST(CsvReader, OneSample) {
  const Table t = parse("a\n42\n");
  EXPECT_EQ(t.rows(), 1u);
  EXPECT_EQ(t.columns[0].values[0], 42.0);
}

TEST(CsvReader, TextInNumericColumnNamesLineColumnAndText) {
  const std::string msg = message_of<IoError>([] { parse("# c\ngyro_x,gyro_y\n1,2\n3,abc\n"); });
  EXPECT_THAT(msg, HasSubstr("mem.csv:4:"));
  EXPECT_THAT(msg, HasSubstr("column 'gyro_y' (field 2)"));
  EXPECT_THAT(msg, HasSubstr("\"abc\""));
  EXPECT_THAT(msg, HasSubstr("expected a decimal number"));
  // Number followed by garbage in the same field.
  EXPECT_THAT(message_of<IoError>([] { parse("a\n1.5x\n"); }), HasSubstr("\"1.5x\""));
  EXPECT_THAT(message_of<IoError>([] { parse("a b\n1 2e\n"); }), HasSubstr("\"2e\""));
}

TEST(CsvReader, TextInUnselectedColumnIsIgnored) {
  CsvOptions opt;
  opt.columns = "x";
  const Table t = parse("x,status\n1,ok\n2,\"lost, retry\"\n", opt);
  EXPECT_THAT(t.columns[0].values, ElementsAre(1.0, 2.0));
}

TEST(CsvReader, NaNAndEmptyKeptByDefault) {
  const Table t = parse("a,b\n1,2\nnan,\nNaN,NA\n-inf,inf\n");
  const auto& a = t.columns[0].values;
  const auto& b = t.columns[1].values;
  ASSERT_EQ(a.size(), 4u);
  EXPECT_TRUE(std::isnan(a[1]));
  EXPECT_TRUE(std::isnan(b[1]));
  EXPECT_TRUE(std::isnan(a[2]));
  EXPECT_TRUE(std::isnan(b[2]));
  EXPECT_EQ(a[3], -INFINITY);
  EXPECT_EQ(b[3], INFINITY);
}

TEST(CsvReader, RequireFiniteNamesLineColumnAndValue) {
  CsvOptions opt;
  opt.require_finite = true;
  const std::string msg = message_of<IoError>([&] { parse("a,b\n1,2\n3,NaN\n", opt); });
  EXPECT_THAT(msg, HasSubstr("mem.csv:3: column 'b' (field 2): value \"NaN\" is not finite"));
  EXPECT_THAT(message_of<IoError>([&] { parse("a,b\n1,\n", opt); }),
              HasSubstr("mem.csv:2: column 'b' (field 2)"));
  // Only selected columns are checked.
  opt.columns = "a";
  EXPECT_EQ(parse("a,b\n1,nan\n", opt).rows(), 1u);
}

TEST(CsvReader, RaggedRowsAreErrors) {
  const std::string fewer = message_of<IoError>([] { parse("a,b,c\n1,2,3\n4,5\n"); });
  EXPECT_THAT(fewer, HasSubstr("mem.csv:3: 2 fields, expected 3 (as in the header on line 1"));
  const std::string more = message_of<IoError>([] { parse("1,2\n3,4,5\n"); });
  EXPECT_THAT(more,
              HasSubstr("mem.csv:2: 3 fields, expected 2 (as in the first data row on line 1"));
  EXPECT_THAT(message_of<IoError>([] { parse("a,b\n1,2,\n"); }), HasSubstr("3 fields, expected 2"));
}

TEST(CsvReader, TrailingEmptyFieldMatchingHeaderIsNaN) {
  const Table t = parse("a,b\n1,\n");
  EXPECT_TRUE(std::isnan(t.columns[1].values[0]));
}

TEST(CsvReader, ColumnSelectionByNameAndIndex) {
  CsvOptions opt;
  opt.columns = "c, a";
  Table t = parse("a,b,c\n1,2,3\n", opt);
  EXPECT_THAT(t.names(), ElementsAre("c", "a"));
  EXPECT_THAT(t.columns[0].values, ElementsAre(3.0));
  opt.columns = "0,2";
  t = parse("a,b,c\n1,2,3\n", opt);
  EXPECT_THAT(t.names(), ElementsAre("a", "c"));
  opt.columns = "b,b";
  t = parse("a,b,c\n1,2,3\n", opt);
  EXPECT_THAT(t.names(), ElementsAre("b", "b"));
  EXPECT_THAT(t.columns[1].values, ElementsAre(2.0));
}

TEST(CsvReader, UnknownColumnListsAvailable) {
  CsvOptions opt;
  opt.columns = "gyro_x,gyro_w";
  const std::string msg = message_of<InvalidArgument>([&] { parse("gyro_x,gyro_y\n1,2\n", opt); });
  EXPECT_THAT(msg, HasSubstr("unknown column 'gyro_w'"));
  EXPECT_THAT(msg, HasSubstr("mem.csv"));
  EXPECT_THAT(msg, HasSubstr("available columns: gyro_x, gyro_y"));
  opt.columns = "5";
  EXPECT_THAT(message_of<InvalidArgument>([&] { parse("a,b\n1,2\n", opt); }),
              HasSubstr("column index 5 out of range"));
}

TEST(CsvReader, TimeColumnIsKeptApart) {
  CsvOptions opt;
  opt.time_column = "t";
  Table t = parse("t[ms],x,y\n0,1,2\n10,3,4\n", opt);
  EXPECT_TRUE(t.has_time());
  EXPECT_EQ(t.time.name, "t");
  EXPECT_EQ(t.time.unit, "ms");
  EXPECT_THAT(t.time.values, ElementsAre(0.0, 10.0));
  EXPECT_THAT(t.names(), ElementsAre("x", "y"));
  opt.columns = "t,y";  // the time column may also be selected as data
  t = parse("t,x,y\n0,1,2\n10,3,4\n", opt);
  EXPECT_THAT(t.names(), ElementsAre("t", "y"));
  EXPECT_THAT(t.columns[0].values, ElementsAre(0.0, 10.0));
  EXPECT_THAT(t.time.values, ElementsAre(0.0, 10.0));
  opt.time_column = "when";
  EXPECT_THAT(message_of<InvalidArgument>([&] { parse("t,x\n0,1\n", opt); }),
              HasSubstr("time_column: unknown column 'when'"));
}

TEST(CsvReader, AmbiguousNameMustBeSelectedByIndex) {
  CsvOptions opt;
  opt.columns = "x";
  EXPECT_THAT(message_of<InvalidArgument>([&] { parse("x,x\n1,2\n", opt); }),
              HasSubstr("ambiguous"));
  opt.columns = "1";
  EXPECT_THAT(parse("x,x\n1,2\n", opt).columns[0].values, ElementsAre(2.0));
}

TEST(ReadTable, PlainAndGzipFiles) {
  latent::testing::TempDir dir;
  const std::string text = "a,b\n1,2\n3,4\n";
  latent::testing::write_bytes(dir / "x.csv", text);
  latent::testing::write_gzip(dir / "x.csv.gz", text);
  latent::testing::write_gzip(dir / "hidden.csv", text);  // gzip detected by magic, not extension
  for (const char* name : {"x.csv", "x.csv.gz", "hidden.csv"}) {
    const Table t = read_table(dir / name);
    EXPECT_THAT(t.columns[1].values, ElementsAre(2.0, 4.0)) << name;
    EXPECT_EQ(t.source, (dir / name).string());
  }
}

TEST(ReadTable, ErrorsNameTheFile) {
  latent::testing::TempDir dir;
  EXPECT_THAT(message_of<IoError>([&] { read_table(dir / "missing.csv"); }),
              HasSubstr("missing.csv"));
  latent::testing::write_bytes(dir / "bad.csv", "a\n1\nzz\n");
  EXPECT_THAT(message_of<IoError>([&] { read_table(dir / "bad.csv"); }),
              HasSubstr((dir / "bad.csv").string() + ":3:"));
  // A truncated gzip stream is reported, not silently cut.
  std::string gz_text;
  for (int i = 0; i < 20000; ++i) gz_text += std::to_string(i) + "\n";
  latent::testing::write_gzip(dir / "t.csv.gz", "x\n" + gz_text);
  std::string bytes = latent::testing::read_bytes(dir / "t.csv.gz");
  latent::testing::write_bytes(dir / "t.csv.gz", bytes.substr(0, bytes.size() / 2));
  EXPECT_THAT(message_of<IoError>([&] { read_table(dir / "t.csv.gz"); }),
              HasSubstr("cannot decompress"));
}

}  // namespace
}  // namespace latent::io
