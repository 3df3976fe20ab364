// RTKLIB readers (rtklib.hpp) on small files written here: the GPST calendar, time tags and their
// interpolation, .pos solutions and the raw IMU CSV, every field and every documented error with
// what its message names.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/nav/rtklib.hpp"
#include "testing/messages.hpp"
#include "testing/temp_dir.hpp"

namespace latent::nav {
namespace {

namespace fs = std::filesystem;
using latent::testing::message_of;
using latent::testing::TempDir;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path write(const TempDir& d, const std::string& name, const std::string& bytes) {
  const auto p = d / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// --- calendar --------------------------------------------------------------------------------

TEST(RtklibCalendar, DaysFromCivilAgreesWithChronoOnEveryDayFrom1899To2101) {
  using namespace std::chrono;
  for (int y = 1899; y <= 2101; ++y)
    for (unsigned m = 1; m <= 12; ++m) {
      const unsigned last =
          static_cast<unsigned>(year_month_day_last(year(y), month_day_last(month(m))).day());
      for (unsigned d = 1; d <= last; ++d) {
        const auto expected = sys_days(year(y) / month(m) / day(d)).time_since_epoch().count();
        ASSERT_EQ(days_from_civil(y, m, d), expected) << y << "-" << m << "-" << d;
      }
    }
}

TEST(RtklibCalendar, DaysFromCivilAcrossCenturiesAndBeforeYearOne) {
  using namespace std::chrono;
  for (int y : {-801, -400, -1, 0, 1, 100, 400, 1600, 1700, 2400, 9999})
    for (unsigned m : {1u, 2u, 3u, 12u}) {
      const auto expected = sys_days(year(y) / month(m) / day(1)).time_since_epoch().count();
      EXPECT_EQ(days_from_civil(y, m, 1), expected) << y << "-" << m;
    }
  EXPECT_EQ(days_from_civil(1970, 1, 1), 0);
  EXPECT_EQ(days_from_civil(1969, 12, 31), -1);
  // GPS epoch 1980-01-06: 315 964 800 s after 1970 (10 years, 2 leap days, 5 days).
  EXPECT_EQ(days_from_civil(1980, 1, 6) * 86400, 315964800);
}

// --- .pos ------------------------------------------------------------------------------------

const std::string pos_header =
    "% program   : RTKPOST ver.demo5 b34k\n"
    "% pos mode  : Kinematic\n"
    "%\n"
    "%  GPST            latitude(deg) longitude(deg) height(m) Q  ns   sdn(m)   sde(m)   sdu(m)  "
    " sdne(m)  sdeu(m)  sdun(m) age(s)  ratio  vn(m/s)  ve(m/s)  vu(m/s)  sdvn  sdve  sdvu  sdvne "
    " sdveu  sdvun\n";

// A data line: stamp, then the numeric fields as written.
std::string pos_line(const std::string& stamp, const std::vector<std::string>& fields) {
  std::string s = stamp;
  for (const auto& f : fields) s += "   " + f;
  return s + "\n";
}

std::vector<std::string> fields15() {
  return {"40.0966268", "-105.1474483", "1601.4740000", "1.0000000", "21.0000000",
          "0.0098995",  "0.0097000",    "0.0100000",    "0.0012000", "-0.0034000",
          "0.0056000",  "1.5000000",    "12.3000000"};
}

std::vector<std::string> fields24() {
  auto f = fields15();
  for (const char* v : {"0.0100000", "-0.0020000", "0.0090000", "0.0586899", "0.0576899",
                        "0.0566899", "0.0011000", "-0.0022000", "0.0033000"})
    f.push_back(v);
  return f;
}

TEST(RtklibPos, ReadsEveryFieldOfTheVelocityFormat) {
  TempDir d;
  auto second = fields24();
  second[0] = "-40.5";
  second[1] = "179.25";
  second[3] = "2.0000000";
  second[4] = "7.0000000";
  const auto p = write(d, "a.pos",
                       pos_header + pos_line("2025/07/08 19:34:18.499", fields24()) +
                           pos_line("2025/07/08 19:34:18.749", second));
  const auto s = read_rtklib_pos(p);
  ASSERT_EQ(s.size(), 2u);
  // 2025-07-08 = day 20 277 since 1970: 20277·86400 + 19·3600 + 34·60 + 18.499.
  EXPECT_NEAR(s[0].gpst_s, 1752003258.499, 1e-6);
  EXPECT_NEAR(s[1].gpst_s - s[0].gpst_s, 0.25, 1e-6);
  EXPECT_DOUBLE_EQ(s[0].lat_deg, 40.0966268);
  EXPECT_DOUBLE_EQ(s[0].lon_deg, -105.1474483);
  EXPECT_DOUBLE_EQ(s[0].height_m, 1601.474);
  EXPECT_EQ(s[0].q, 1);
  EXPECT_EQ(s[0].ns, 21);
  EXPECT_EQ(s[0].sd_neu, Eigen::Vector3d(0.0098995, 0.0097, 0.01));
  EXPECT_EQ(s[0].sd_cross_ne_eu_un, Eigen::Vector3d(0.0012, -0.0034, 0.0056));
  EXPECT_DOUBLE_EQ(s[0].age_s, 1.5);
  EXPECT_DOUBLE_EQ(s[0].ratio, 12.3);
  ASSERT_TRUE(s[0].velocity_neu && s[0].velocity_sd_neu && s[0].velocity_sd_cross_ne_eu_un);
  EXPECT_EQ(*s[0].velocity_neu, Eigen::Vector3d(0.01, -0.002, 0.009));
  EXPECT_EQ(*s[0].velocity_sd_neu, Eigen::Vector3d(0.0586899, 0.0576899, 0.0566899));
  EXPECT_EQ(*s[0].velocity_sd_cross_ne_eu_un, Eigen::Vector3d(0.0011, -0.0022, 0.0033));
  EXPECT_DOUBLE_EQ(s[1].lat_deg, -40.5);
  EXPECT_DOUBLE_EQ(s[1].lon_deg, 179.25);
  EXPECT_EQ(s[1].q, 2);
  EXPECT_EQ(s[1].ns, 7);
}

TEST(RtklibPos, FifteenFieldsHaveNoVelocityAndTwentyOneNoVelocityCrossTerms) {
  TempDir d;
  auto f21 = fields24();
  f21.resize(19);  // 2 stamp fields + 19
  const auto p = write(d, "b.pos",
                       pos_header + pos_line("1980/01/06 00:00:00.000", fields15()) +
                           pos_line("1980/01/06 00:00:01", f21));
  const auto s = read_rtklib_pos(p);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].gpst_s, 315964800.0);  // the GPS epoch
  EXPECT_DOUBLE_EQ(s[1].gpst_s, 315964801.0);
  EXPECT_FALSE(s[0].velocity_neu);
  EXPECT_FALSE(s[0].velocity_sd_neu);
  ASSERT_TRUE(s[1].velocity_neu && s[1].velocity_sd_neu);
  EXPECT_FALSE(s[1].velocity_sd_cross_ne_eu_un);
  EXPECT_EQ(*s[1].velocity_sd_neu, Eigen::Vector3d(0.0586899, 0.0576899, 0.0566899));
}

TEST(RtklibPos, AcceptsCrLfTabsBlankLinesAndLeapDays) {
  TempDir d;
  std::string a = pos_line("2024/02/29 23:59:59.750", fields15());
  std::string b = pos_line("2024/03/01 00:00:00.000", fields15());
  a.insert(a.size() - 1, "\r");
  b.insert(b.size() - 1, "\r");
  for (auto& c : b)
    if (c == ' ') c = '\t';
  const auto p = write(d, "c.pos", "%  GPST latitude(deg)\r\n" + a + "\r\n   \n" + b);
  const auto s = read_rtklib_pos(p);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[1].gpst_s - s[0].gpst_s, 0.25, 1e-6);
  EXPECT_DOUBLE_EQ(s[1].gpst_s, days_from_civil(2024, 3, 1) * 86400.0);
}

// The message of reading a .pos whose data lines are `lines` (after the header).
template <typename E>
std::string pos_error(const std::string& lines) {
  TempDir d;
  const auto p = write(d, "bad.pos", pos_header + lines);
  return message_of<E>([&] { read_rtklib_pos(p); });
}

std::string with(std::size_t k, const std::string& value, std::vector<std::string> f = fields24()) {
  f[k] = value;
  return pos_line("2025/07/08 19:34:18.499", f);
}

const std::string good_first = pos_line("2025/07/08 19:34:18.249", fields24());

// 1-based column of numeric field k of a pos_line: the 23-character stamp, then 3 blanks before
// each field.
std::string column_of(const std::vector<std::string>& f, std::size_t k) {
  std::size_t c = 23;
  for (std::size_t j = 0; j < k; ++j) c += 3 + f[j].size();
  return std::to_string(c + 3 + 1);
}

std::vector<std::string> fields_with(std::size_t k, const std::string& value) {
  auto f = fields24();
  f[k] = value;
  return f;
}

TEST(RtklibPos, BadDatesAndTimesNameLineColumnAndText) {
  // Line numbers: the header has 4 lines, good_first is line 5, the bad line is line 6.
  for (const char* date : {"2025/13/08", "2025/02/29", "1900/02/29", "25/07/08", "2025-07-08",
                           "2025/07/00", "2025/7/x8"}) {
    const std::string bad = pos_line(std::string(date) + " 19:34:18.499", fields24());
    EXPECT_THAT(pos_error<IoError>(good_first + bad),
                AllOf(HasSubstr("bad.pos:6:1:"), HasSubstr(std::string("\"") + date + "\""),
                      HasSubstr("YYYY/MM/DD")))
        << date;
  }
  for (const char* time : {"24:00:00.000", "19:60:00.000", "19:34:60.000", "19:34", "19:34:1",
                           "19:34:18.4x9", "19:34:-1.00", "19:34:18e1"}) {
    const std::string bad = pos_line(std::string("2025/07/08 ") + time, fields24());
    EXPECT_THAT(pos_error<IoError>(good_first + bad),
                AllOf(HasSubstr("bad.pos:6:12:"), HasSubstr(std::string("\"") + time + "\""),
                      HasSubstr("HH:MM:SS")))
        << time;
  }
}

TEST(RtklibPos, NonNumericAndNonFiniteFieldsNameTheField) {
  const std::vector<std::pair<std::size_t, const char*>> cases = {
      {0, "40.09x"}, {1, "-"}, {2, "nan"}, {5, "inf"}, {11, "1,5"}, {13, "0x10"}, {21, "+0.1"}};
  const char* names[] = {"latitude", "longitude", "height", "Q",     "ns",    "sdn",  "sde", "sdu",
                         "sdne",     "sdeu",      "sdun",   "age",   "ratio", "vn",   "ve",  "vu",
                         "sdvn",     "sdve",      "sdvu",   "sdvne", "sdveu", "sdvun"};
  for (const auto& [k, text] : cases) {
    const std::string bad = with(k, text);
    EXPECT_THAT(pos_error<IoError>(good_first + bad),
                AllOf(HasSubstr("bad.pos:6:" + column_of(fields_with(k, text), k) + ":"),
                      HasSubstr(std::string(names[k]) + " \"" + text + "\""),
                      HasSubstr("finite decimal number")))
        << text;
  }
}

TEST(RtklibPos, WrongFieldCountsAreNamed) {
  for (std::size_t keep : {0u, 1u, 12u, 14u, 18u}) {  // 2 + keep fields
    auto f = fields24();
    f.resize(keep);
    const std::string bad = pos_line("2025/07/08 19:34:18.499", f);
    EXPECT_THAT(pos_error<IoError>(good_first + bad),
                AllOf(HasSubstr("bad.pos:6:" + std::to_string(bad.size()) + ":"),
                      HasSubstr(std::to_string(keep + 2) + " fields, expected 15")))
        << keep;
  }
  auto f = fields24();
  f.push_back("9.9");
  const std::string bad = pos_line("2025/07/08 19:34:18.499", f);
  EXPECT_THAT(pos_error<IoError>(good_first + bad),
              AllOf(HasSubstr("bad.pos:6:" + column_of(f, 22) + ":"), HasSubstr("25 fields")));
}

TEST(RtklibPos, OutOfRangeValuesAreInvalidArguments) {
  const std::vector<std::tuple<std::size_t, const char*, const char*>> cases = {
      {0, "90.0000001", "latitude 90.0000001, expected a latitude in [-90, 90]"},
      {0, "-91", "latitude -91"},
      {1, "180.5", "longitude 180.5, expected a longitude in [-180, 180]"},
      {1, "-180.0000001", "longitude -180.0000001"},
      {3, "0.0000000", "Q 0.0000000, expected a solution quality 1..6"},
      {3, "7", "Q 7"},
      {3, "1.5", "Q 1.5"},
      {4, "2.5", "ns 2.5, expected a whole number of satellites"},
      {4, "-1", "ns -1"},
      {5, "-0.01", "sdn -0.01, expected a standard deviation"},
      {16, "-0.2", "sdvn -0.2"}};
  for (const auto& [k, text, msg] : cases) {
    const std::string bad = with(k, text);
    EXPECT_THAT(
        pos_error<InvalidArgument>(good_first + bad),
        AllOf(HasSubstr("bad.pos:6:" + column_of(fields_with(k, text), k) + ":"), HasSubstr(msg)))
        << text;
  }
  // The limits themselves are valid.
  TempDir d;
  auto f = fields15();
  f[0] = "-90";
  f[1] = "180";
  f[3] = "6";
  const auto p = write(d, "edge.pos", pos_line("2025/07/08 19:34:18.499", f));
  EXPECT_EQ(read_rtklib_pos(p).at(0).q, 6);
}

TEST(RtklibPos, TimeMustStrictlyIncrease) {
  const std::string same = pos_line("2025/07/08 19:34:18.249", fields24());
  EXPECT_THAT(pos_error<InvalidArgument>(good_first + same),
              AllOf(HasSubstr("bad.pos:6:1:"), HasSubstr("time 2025/07/08 19:34:18.249"),
                    HasSubstr("line 5: 2025/07/08 19:34:18.249"), HasSubstr("does not increase")));
  const std::string back = pos_line("2025/07/07 23:59:59.999", fields24());
  EXPECT_THAT(pos_error<InvalidArgument>(good_first + "% comment in between\n" + back),
              AllOf(HasSubstr("bad.pos:7:1:"), HasSubstr("time 2025/07/07 23:59:59.999"),
                    HasSubstr("1751932799.999"), HasSubstr("1752003258.249")));
}

TEST(RtklibPos, NoDataLineAndOtherOutputFormatsAreRejected) {
  EXPECT_THAT(pos_error<IoError>(""), HasSubstr("bad.pos: no data line"));
  EXPECT_THAT(pos_error<IoError>("% only comments\n\n  \n"), HasSubstr("no data line"));
  {
    TempDir d;
    const auto p = write(d, "empty.pos", "");
    EXPECT_THAT(message_of<IoError>([&] { read_rtklib_pos(p); }), HasSubstr("no data line"));
  }
  TempDir d;
  const auto utc = write(d, "utc.pos", "%  UTC  latitude(deg) longitude(deg)\n" + good_first);
  EXPECT_THAT(message_of<InvalidArgument>([&] { read_rtklib_pos(utc); }),
              AllOf(HasSubstr("utc.pos:1:4:"), HasSubstr("time system UTC, expected GPST")));
  const auto ecef =
      write(d, "ecef.pos", "%  GPST   x-ecef(m)  y-ecef(m)  z-ecef(m)\n" + good_first);
  EXPECT_THAT(message_of<InvalidArgument>([&] { read_rtklib_pos(ecef); }),
              AllOf(HasSubstr("ecef.pos:1:11:"), HasSubstr("\"x-ecef(m)\""),
                    HasSubstr("expected latitude(deg)")));
  // GPS week / time of week stamps fail on the date.
  const auto week = write(d, "week.pos", "2374 243258.499 " + good_first.substr(24));
  EXPECT_THAT(message_of<IoError>([&] { read_rtklib_pos(week); }),
              AllOf(HasSubstr("week.pos:1:1:"), HasSubstr("date \"2374\"")));
  EXPECT_THAT(message_of<IoError>([&] { read_rtklib_pos(d / "missing.pos"); }),
              HasSubstr("missing.pos"));
}

// --- time tag --------------------------------------------------------------------------------

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}

void put_f64(std::string& s, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, 8);
  for (int i = 0; i < 8; ++i) s += static_cast<char>((bits >> (8 * i)) & 0xff);
}

struct Record {
  std::uint32_t tick_ms, file_pos;
};

std::string tag_bytes(const std::string& header, std::uint32_t tick_f, std::uint32_t time,
                      double sec, const std::vector<Record>& records) {
  std::string s = header;
  s.resize(60, '\0');
  put_u32(s, tick_f);
  put_u32(s, time);
  put_f64(s, sec);
  for (const auto& r : records) {
    put_u32(s, r.tick_ms);
    put_u32(s, r.file_pos);
  }
  return s;
}

const std::vector<Record> records = {{131, 37},  {146, 99},  {146, 180},        {177, 236},
                                     {200, 236}, {250, 400}, {4000000000u, 500}};

TEST(RtklibTimeTag, RoundTripsTheHeaderAndRecords) {
  TempDir d;
  const auto p = write(
      d, "a.tag", tag_bytes("TIMETAG RTKLIB demo5  ", 1132621244u, 1752003261u, 0.854, records));
  const RtklibTimeTag tag = read_rtklib_time_tag(p);
  EXPECT_EQ(tag.header, "TIMETAG RTKLIB demo5");
  EXPECT_EQ(tag.tick_f, 1132621244u);
  EXPECT_DOUBLE_EQ(tag.start_gpst_s, 1752003261.854);
  ASSERT_EQ(tag.tick_ms.size(), records.size());
  ASSERT_EQ(tag.file_pos.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(tag.tick_ms[i], records[i].tick_ms);
    EXPECT_EQ(tag.file_pos[i], records[i].file_pos);
  }
}

TEST(RtklibTimeTag, TimeAtInterpolatesBetweenRecordsAndClampsOutside) {
  TempDir d;
  const double start = 1752003261.854;
  const auto tag =
      read_rtklib_time_tag(write(d, "a.tag", tag_bytes("TIMETAG", 0, 1752003261u, 0.854, records)));
  // At each record's file_pos: the first record that reached it (236 bytes: 177 ms, not 200).
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 37), start + 0.131);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 99), start + 0.146);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 180), start + 0.146);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 236), start + 0.177);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 400), start + 0.250);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 500), start + 4000000.0);
  // Between records, linearly: 68 is half-way from 37 to 99; 318 half-way from 236 (200 ms, the
  // last record at 236) to 400 (250 ms); 120 in the zero-duration chunk 99..180.
  EXPECT_NEAR(rtklib_time_at(tag, 68), start + 0.1385, 1e-6);
  EXPECT_NEAR(rtklib_time_at(tag, 318), start + 0.225, 1e-6);
  EXPECT_NEAR(rtklib_time_at(tag, 120), start + 0.146, 1e-6);
  EXPECT_NEAR(rtklib_time_at(tag, 450), start + 0.250 + 0.5 * (4000000.0 - 0.250), 1e-6);
  // Before the first record: its time; past the last: clamped.
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 0), start + 0.131);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 36), start + 0.131);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, 501), start + 4000000.0);
  EXPECT_DOUBLE_EQ(rtklib_time_at(tag, std::uint64_t{1} << 40), start + 4000000.0);
  double prev = -1;
  for (std::uint64_t b = 0; b <= 520; ++b) {
    const double t = rtklib_time_at(tag, b);
    EXPECT_GE(t, prev) << b;
    prev = t;
  }
}

TEST(RtklibTimeTag, ATagWithoutRecordsReadsButHasNoTimes) {
  TempDir d;
  const auto tag =
      read_rtklib_time_tag(write(d, "empty.tag", tag_bytes("TIMETAG RTKLIB EX", 5, 100, 0.5, {})));
  EXPECT_EQ(tag.header, "TIMETAG RTKLIB EX");
  EXPECT_DOUBLE_EQ(tag.start_gpst_s, 100.5);
  EXPECT_TRUE(tag.tick_ms.empty());
  EXPECT_THAT(message_of<InvalidArgument>([&] { rtklib_time_at(tag, 0); }),
              HasSubstr("0 file positions"));
}

template <typename E>
std::string tag_error(const std::string& bytes) {
  TempDir d;
  const auto p = write(d, "bad.tag", bytes);
  return message_of<E>([&] { read_rtklib_time_tag(p); });
}

TEST(RtklibTimeTag, MalformedFilesAreIoErrors) {
  const std::string good = tag_bytes("TIMETAG RTKLIB demo5", 1, 2, 0.5, records);
  EXPECT_THAT(tag_error<IoError>(good.substr(0, 75)),
              AllOf(HasSubstr("bad.tag: 75 bytes, expected at least 76")));
  EXPECT_THAT(tag_error<IoError>(""), HasSubstr("0 bytes"));
  EXPECT_THAT(tag_error<IoError>(tag_bytes("TIMETAX RTKLIB", 1, 2, 0.5, records)),
              AllOf(HasSubstr("header \"TIMETAX RTKLIB\""), HasSubstr("\"TIMETAG\"")));
  EXPECT_THAT(tag_error<IoError>(tag_bytes("", 1, 2, 0.5, records)), HasSubstr("header \"\""));
  // 76 + 7·8 = 132 bytes of records, then 3 more.
  EXPECT_THAT(tag_error<IoError>(good + "abc"),
              AllOf(HasSubstr("partial record of 3 bytes at byte offset 132")));
  EXPECT_THAT(tag_error<IoError>(good.substr(0, 76 + 8 + 5)),
              HasSubstr("partial record of 5 bytes at byte offset 84"));
}

TEST(RtklibTimeTag, NonFiniteStartAndDecreasingRecordsAreInvalidArguments) {
  EXPECT_THAT(tag_error<InvalidArgument>(tag_bytes("TIMETAG", 1, 2, std::nan(""), records)),
              AllOf(HasSubstr("bad.tag: byte offset 68: sec = nan"), HasSubstr("finite")));
  EXPECT_THAT(tag_error<InvalidArgument>(tag_bytes("TIMETAG", 1, 2, INFINITY, records)),
              HasSubstr("sec = inf"));
  auto back = records;
  back[3].file_pos = 179;  // below record 2's 180
  EXPECT_THAT(tag_error<InvalidArgument>(tag_bytes("TIMETAG", 1, 2, 0.5, back)),
              AllOf(HasSubstr("record 3 (byte offset 100): file_pos 179 is below record 2's 180"),
                    HasSubstr("non-decreasing")));
  auto early = records;
  early[5].tick_ms = 199;  // below record 4's 200
  EXPECT_THAT(tag_error<InvalidArgument>(tag_bytes("TIMETAG", 1, 2, 0.5, early)),
              HasSubstr("record 5 (byte offset 116): tick_ms 199 is below record 4's 200"));
}

// --- raw IMU CSV -----------------------------------------------------------------------------

const char* imu_header_line = "acc_x, acc_y, acc_z, gyro_x, gyro_y, gyro_z, tick\n";

TEST(RtklibImuCsv, ReadsEveryFieldAndTheLineOffsets) {
  TempDir d;
  const std::vector<std::string> lines = {imu_header_line,
                                          "0.119,0.027,1.013,-0.671,3.082,0.198,261906\n",
                                          " -0.116 , 0.031,0.985, -0.359,0.946,\t0.168 ,261916\n",
                                          "1e-3,-2.5E1,1.009,0.999,-3.815,0.191,261926\n"};
  std::string text;
  for (const auto& l : lines) text += l;
  const auto log = read_rtklib_imu_csv(write(d, "imu.csv", text));
  ASSERT_EQ(log.tick_ms.size(), 3u);
  ASSERT_EQ(log.accel_g.size(), 3u);
  ASSERT_EQ(log.gyro_deg_s.size(), 3u);
  ASSERT_EQ(log.byte_offset.size(), 3u);
  ASSERT_EQ(log.crlf_offset.size(), 3u);
  EXPECT_EQ(log.dropped_first, 0u);
  EXPECT_EQ(log.dropped_last, 0u);
  EXPECT_EQ(log.accel_g[0], Eigen::Vector3d(0.119, 0.027, 1.013));
  EXPECT_EQ(log.gyro_deg_s[0], Eigen::Vector3d(-0.671, 3.082, 0.198));
  EXPECT_EQ(log.accel_g[1], Eigen::Vector3d(-0.116, 0.031, 0.985));
  EXPECT_EQ(log.gyro_deg_s[1], Eigen::Vector3d(-0.359, 0.946, 0.168));
  EXPECT_EQ(log.accel_g[2], Eigen::Vector3d(0.001, -25.0, 1.009));
  EXPECT_EQ(log.tick_ms, (std::vector<std::int64_t>{261906, 261916, 261926}));
  std::uint64_t at = lines[0].size();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(log.byte_offset[i], at) << i;
    EXPECT_EQ(text.substr(log.byte_offset[i], lines[i + 1].size()), lines[i + 1]);
    // Had the file CR LF line ends: one more byte per earlier line (header included).
    EXPECT_EQ(log.crlf_offset[i], at + i + 1) << i;
    at += lines[i + 1].size();
  }
}

TEST(RtklibImuCsv, CrLfFilesKeepTheirOffsets) {
  TempDir d;
  const std::string a = "0.1,0.2,0.3,0.4,0.5,0.6,10\r\n", b = "0.1,0.2,0.3,0.4,0.5,0.6,20\r\n";
  const auto log = read_rtklib_imu_csv(write(d, "crlf.csv", a + "\r\n" + b));
  ASSERT_EQ(log.tick_ms.size(), 2u);
  EXPECT_EQ(log.byte_offset, (std::vector<std::uint64_t>{0, a.size() + 2}));
  EXPECT_EQ(log.crlf_offset, log.byte_offset);
  EXPECT_EQ(log.gyro_deg_s[1], Eigen::Vector3d(0.4, 0.5, 0.6));
}

TEST(RtklibImuCsv, DropsATruncatedFirstAndLastLine) {
  TempDir d;
  const std::string first = "0.007,1.011,0.038,-0.160,0.160,3326339\n";  // 6 fields
  const std::string mid1 = "-0.017,-0.007,1.011,0.038,-0.160,0.160,3326345\n";
  const std::string mid2 = "-0.017,-0.007,1.012,0.114,-0.122,0.153,3326351\n";
  const std::string last = "0.012,-0.042,1.009,0.015,-0.084,";  // cut, no line end
  const auto log = read_rtklib_imu_csv(write(d, "walk.csv", first + mid1 + mid2 + last));
  EXPECT_EQ(log.dropped_first, 1u);
  EXPECT_EQ(log.dropped_last, 1u);
  ASSERT_EQ(log.tick_ms, (std::vector<std::int64_t>{3326345, 3326351}));
  EXPECT_EQ(log.byte_offset,
            (std::vector<std::uint64_t>{first.size(), first.size() + mid1.size()}));
  EXPECT_EQ(log.crlf_offset[0], first.size() + 1);
  EXPECT_EQ(log.accel_g[1], Eigen::Vector3d(-0.017, -0.007, 1.012));

  // Cut inside a number, after the header, with blank lines at the end.
  const auto log2 =
      read_rtklib_imu_csv(write(d, "cut.csv",
                                std::string(imu_header_line) + "-,0.1,0.2,0.3,0.4,0.5,1\n" + mid1 +
                                    mid2 + "0.1,0.2,0.3,0.4,0.5,0.6,33x\n\n  \n"));
  EXPECT_EQ(log2.dropped_first, 1u);
  EXPECT_EQ(log2.dropped_last, 1u);
  EXPECT_EQ(log2.tick_ms.size(), 2u);

  // A last line without line end whose tick was cut (3326351 → 33263) is dropped too...
  const auto log3 =
      read_rtklib_imu_csv(write(d, "tick.csv", mid1 + mid2 + "0.1,0.2,0.3,0.4,0.5,0.6,33263"));
  EXPECT_EQ(log3.dropped_first, 0u);
  EXPECT_EQ(log3.dropped_last, 1u);
  EXPECT_EQ(log3.tick_ms.size(), 2u);
  // ... but with its line end it was written whole: an error.
  const auto p4 = write(d, "tick4.csv", mid1 + mid2 + "0.1,0.2,0.3,0.4,0.5,0.6,33263\n");
  EXPECT_THAT(message_of<InvalidArgument>([&] { read_rtklib_imu_csv(p4); }),
              AllOf(HasSubstr("tick4.csv:3:25:"), HasSubstr("tick 33263 ms does not increase"),
                    HasSubstr("line 2: 3326351 ms")));
}

template <typename E>
std::string imu_error(const std::string& text) {
  TempDir d;
  const auto p = write(d, "bad.csv", text);
  return message_of<E>([&] { read_rtklib_imu_csv(p); });
}

const std::string imu_a = "0.1,0.2,0.3,0.4,0.5,0.6,100\n";
const std::string imu_b = "0.1,0.2,0.3,0.4,0.5,0.6,110\n";
const std::string imu_c = "0.1,0.2,0.3,0.4,0.5,0.6,120\n";

TEST(RtklibImuCsv, FaultsInsideTheFileNameLineAndColumn) {
  EXPECT_THAT(imu_error<IoError>(imu_a + "0.1,0.2,0.3,0.4,0.5,111\n" + imu_c),
              AllOf(HasSubstr("bad.csv:2:24:"), HasSubstr("6 fields, expected 7"),
                    HasSubstr("only the first or the last data line may be truncated")));
  EXPECT_THAT(imu_error<IoError>(imu_a + "0.1,0.2,0.3, 0.4x,0.5,0.6,111\n" + imu_c),
              AllOf(HasSubstr("bad.csv:2:14:"), HasSubstr("gyro_x \"0.4x\"")));
  EXPECT_THAT(imu_error<IoError>(imu_a + "0.1,nan,0.3,0.4,0.5,0.6,111\n" + imu_c),
              AllOf(HasSubstr("bad.csv:2:5:"), HasSubstr("acc_y \"nan\"")));
  EXPECT_THAT(imu_error<IoError>(imu_a + "0.1,0.2,0.3,0.4,0.5,0.6,111.5\n" + imu_c),
              AllOf(HasSubstr("bad.csv:2:25:"), HasSubstr("tick \"111.5\""),
                    HasSubstr("whole number of milliseconds")));
  EXPECT_THAT(imu_error<IoError>(imu_a + "0.1,0.2,0.3,0.4,0.5,0.6,-111\n" + imu_c),
              HasSubstr("tick \"-111\""));
  EXPECT_THAT(imu_error<IoError>(imu_a + "\n" + "0.1,0.2,0.3,0.4,0.5,0.6,\n" + imu_c),
              AllOf(HasSubstr("bad.csv:3:25:"), HasSubstr("tick \"\"")));
  // More than 7 fields cannot come from a truncation: an error even on the first line.
  EXPECT_THAT(imu_error<IoError>("0.1,0.2,0.3,0.4,0.5,0.6,90,7\n" + imu_a + imu_b),
              AllOf(HasSubstr("bad.csv:1:28:"), HasSubstr("more than 7 fields")));
  // Once the first line is dropped, the second is an ordinary line.
  EXPECT_THAT(imu_error<IoError>("0.5,0.6,90\n0.1,0.2\n" + imu_a + imu_b),
              AllOf(HasSubstr("bad.csv:2:8:"), HasSubstr("2 fields")));
}

TEST(RtklibImuCsv, TicksMustStrictlyIncrease) {
  EXPECT_THAT(imu_error<InvalidArgument>(imu_a + imu_b + imu_b + imu_c),
              AllOf(HasSubstr("bad.csv:3:25:"), HasSubstr("tick 110 ms does not increase"),
                    HasSubstr("line 2: 110 ms")));
  EXPECT_THAT(
      imu_error<InvalidArgument>(imu_b + "\n" + imu_a),
      AllOf(HasSubstr("bad.csv:3:25:"), HasSubstr("tick 100 ms"), HasSubstr("line 1: 110 ms")));
}

TEST(RtklibImuCsv, HeadersAndEmptyFiles) {
  EXPECT_THAT(imu_error<IoError>("acc_x,acc_y,acc_z,gyro_y,gyro_x,gyro_z,tick\n" + imu_a + imu_b),
              AllOf(HasSubstr("bad.csv:1:19:"), HasSubstr("header column 4 is \"gyro_y\"")));
  EXPECT_THAT(imu_error<IoError>(""), HasSubstr("bad.csv: no IMU sample (0 truncated"));
  EXPECT_THAT(imu_error<IoError>(imu_header_line), HasSubstr("no IMU sample"));
  EXPECT_THAT(imu_error<IoError>(std::string(imu_header_line) + "0.1,0.2,0.3\n"),
              HasSubstr("no IMU sample (1 truncated line(s) dropped)"));
  TempDir d;
  const auto one = read_rtklib_imu_csv(write(d, "one.csv",
                                             "acc_x,acc_y,acc_z,gyro_x,gyro_y,"
                                             "gyro_z,tick\r\n" +
                                                 imu_a));
  EXPECT_EQ(one.tick_ms, (std::vector<std::int64_t>{100}));
  EXPECT_EQ(one.byte_offset, (std::vector<std::uint64_t>{45}));
  EXPECT_EQ(one.crlf_offset, (std::vector<std::uint64_t>{45}));
  EXPECT_THAT(message_of<IoError>([&] { read_rtklib_imu_csv(d / "missing.csv"); }),
              HasSubstr("missing.csv"));
}

}  // namespace
}  // namespace latent::nav
