// Issue 9 rows 13 and 17 (library part): size products in the readers are overflow-checked, and
// binary, UTF-16, CR-only and malformed .npy inputs get messages that say what they are.
#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/io/csv.hpp"
#include "latent/io/npy.hpp"
#include "latent/io/raw.hpp"
#include "latent/process/model.hpp"
#include "testing/temp_dir.hpp"

namespace lio = latent::io;
using latent::testing::message_of;

namespace {
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(HostileRaw, ColumnCountsWhoseRowSizeWrapsAreRejected) {
  // 16 zero bytes; columns × 8 wraps to 0 for 2^61 and 2^62 (the old code divided by it: SIGFPE),
  // and to 2^64 − 8 for 2^64 − 1.
  latent::testing::TempDir dir;
  const auto z = dir / "z.f64";
  latent::testing::write_bytes(z, std::string(16, '\0'));
  for (std::size_t columns :
       {std::size_t{1} << 61, std::size_t{1} << 62, std::numeric_limits<std::size_t>::max()}) {
    lio::RawOptions opt;
    opt.columns = columns;
    const std::string e = message_of<latent::InvalidArgument>([&] { lio::read_raw(z, opt); });
    EXPECT_TRUE(contains(e, "columns: " + std::to_string(columns))) << e;
    EXPECT_TRUE(contains(e, "at most")) << e;
  }
  // Large but representable: the file is shorter than one row.
  lio::RawOptions opt;
  opt.columns = 3;
  const std::string e = message_of<latent::IoError>([&] { lio::read_raw(z, opt); });
  EXPECT_TRUE(contains(e, "less than one row")) << e;
}

TEST(HostileNpy, NegativeDimensionIsNamed) {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (-5,), }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(dict.size() & 0xFF);
  bytes += static_cast<char>(dict.size() >> 8);
  bytes += dict + std::string(40, '\0');
  const std::string e = message_of<latent::IoError>([&] { lio::parse_npy(bytes, "n.npy"); });
  EXPECT_TRUE(contains(e, "negative dimension")) << e;
}

TEST(HostileCsv, BinaryInputIsReportedAsBinaryWithTheRawHint) {
  std::string bytes = "\x01\x02garbage";
  bytes += std::string(3, '\0');
  bytes += "\xff\xfe\x7f more";
  const std::string e = message_of<latent::IoError>([&] { lio::parse_csv(bytes, {}, "b.csv"); });
  EXPECT_TRUE(contains(e, "b.csv")) << e;
  EXPECT_TRUE(contains(e, "binary")) << e;
  EXPECT_TRUE(contains(e, "--format raw")) << e;
  EXPECT_FALSE(contains(e, "garbage")) << e;  // no raw bytes echoed as a column name
}

TEST(HostileCsv, Utf16IsReportedAsSuch) {
  const std::string ascii = "x,y\n1,2\n3,4\n";
  std::string le = "\xff\xfe", be = "\xfe\xff", le_no_bom;
  for (char c : ascii) {
    le += c;
    le += '\0';
    be += '\0';
    be += c;
    le_no_bom += c;
    le_no_bom += '\0';
  }
  for (const std::string* text : {&le, &be, &le_no_bom}) {
    const std::string e = message_of<latent::IoError>([&] { lio::parse_csv(*text, {}, "u.csv"); });
    EXPECT_TRUE(contains(e, "u.csv")) << e;
    EXPECT_TRUE(contains(e, "UTF-16")) << e;
  }
}

TEST(HostileCsv, CrOnlyLineEndingsAreRecognised) {
  const lio::Table t = lio::parse_csv("x,y\r1,2\r3,4\r5,6", {}, "cr.csv");
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.columns[0].name, "x");
  ASSERT_EQ(t.columns[0].values.size(), 3u);
  EXPECT_EQ(t.columns[1].values[2], 6.0);
  // CRLF files are unchanged.
  const lio::Table crlf = lio::parse_csv("x\r\n1\r\n2\r\n", {}, "crlf.csv");
  ASSERT_EQ(crlf.columns[0].values.size(), 2u);
}

TEST(HostileModelText, TooManyComponentsGivesTheReasonFirstAndStaysShort) {
  std::string text = "WN";
  for (int i = 1; i < 10000; ++i) text += "+WN";
  const std::string e =
      message_of<latent::InvalidArgument>([&] { latent::process::Model::parse(text); });
  const auto at = e.find("at most 256 components");
  ASSERT_NE(at, std::string::npos) << e.substr(0, 300);
  EXPECT_LT(at, 60u) << e.substr(0, 300);
  EXPECT_LT(e.size(), 300u);
}

TEST(MessageHelpers, TruncateLongTextForMessages) {
  EXPECT_EQ(latent::truncate_for_message("short"), "short");
  const std::string long_text(160000, 'a');
  const std::string t = latent::truncate_for_message(long_text);
  EXPECT_EQ(t.substr(0, 80), std::string(80, 'a'));
  EXPECT_TRUE(contains(t, "…"));
  EXPECT_TRUE(contains(t, "160000 bytes"));
  EXPECT_LT(t.size(), 110u);
  // Code points, not bytes: a multi-byte character is not cut in half.
  const std::string greek = std::string(79, 'a') + "σσσ";
  EXPECT_EQ(latent::truncate_for_message(greek).substr(0, 81), std::string(79, 'a') + "σ");
}
