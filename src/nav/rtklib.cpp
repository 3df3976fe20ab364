#include "latent/nav/rtklib.hpp"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string_view>

#include <fmt/format.h>

#include "io/file_bytes.hpp"
#include "latent/core/error.hpp"

namespace latent::nav {
namespace {

using io::detail::quote_text;

// --- lines and fields ------------------------------------------------------------------------

struct Line {
  std::string_view text;     // without the line end
  std::size_t number = 0;    // 1-based
  std::uint64_t offset = 0;  // of its first byte
  std::uint64_t crlf_offset = 0;
  bool terminated = false;  // followed by '\n'
};

class Lines {
 public:
  explicit Lines(std::string_view all) : all_(all) {}
  bool next(Line& out) {
    if (pos_ >= all_.size()) return false;
    const void* nl = std::memchr(all_.data() + pos_, '\n', all_.size() - pos_);
    const std::size_t end =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - all_.data()) : all_.size();
    out.text = all_.substr(pos_, end - pos_);
    const bool cr = !out.text.empty() && out.text.back() == '\r';
    if (cr) out.text.remove_suffix(1);
    out.number = ++number_;
    out.offset = pos_;
    out.crlf_offset = pos_ + bare_lf_;
    out.terminated = nl != nullptr;
    if (out.terminated && !cr) ++bare_lf_;
    pos_ = end + 1;
    return true;
  }

 private:
  std::string_view all_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
  std::uint64_t bare_lf_ = 0;
};

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool blank_line(std::string_view s) { return trim(s).empty(); }

struct Field {
  std::string_view text;
  std::size_t column = 0;  // 1-based byte column in the line
};

// A whole-field finite decimal number (no leading '+', no nan/inf).
std::optional<double> parse_real(std::string_view s) {
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = fast_float::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// A whole field of decimal digits (at most 18, so that it fits any int64 use here).
std::optional<std::int64_t> parse_digits(std::string_view s, std::size_t max_digits = 18) {
  if (s.empty() || s.size() > max_digits) return std::nullopt;
  for (char c : s)
    if (c < '0' || c > '9') return std::nullopt;
  std::int64_t v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

template <typename E>
[[noreturn]] void fail(const std::string& source, const Line& line, std::size_t column,
                       const std::string& what) {
  throw E(fmt::format("{}:{}:{}: {}", source, line.number, column, what));
}

// --- calendar --------------------------------------------------------------------------------

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  return a / b - ((a % b != 0) && ((a < 0) != (b < 0)));
}

bool leap_year(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

unsigned days_in_month(std::int64_t y, unsigned m) {
  static constexpr std::array<unsigned, 12> days = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap_year(y) ? 29u : days[m - 1];
}

// "YYYY/MM/DD" → days since 1970-01-01; nullopt unless a valid date (month and day 1 or 2 digits).
std::optional<std::int64_t> parse_date(std::string_view s) {
  const std::size_t a = s.find('/');
  const std::size_t b = a == std::string_view::npos ? a : s.find('/', a + 1);
  if (a != 4 || b == std::string_view::npos) return std::nullopt;
  const auto y = parse_digits(s.substr(0, 4));
  const auto m = parse_digits(s.substr(5, b - 5), 2);
  const auto d = parse_digits(s.substr(b + 1), 2);
  if (!y || !m || !d || *m < 1 || *m > 12) return std::nullopt;
  const auto month = static_cast<unsigned>(*m);
  if (*d < 1 || *d > days_in_month(*y, month)) return std::nullopt;
  return days_from_civil(*y, month, static_cast<unsigned>(*d));
}

// "HH:MM:SS[.sss]" → seconds of the day; nullopt unless 0 ≤ HH < 24, 0 ≤ MM < 60, 0 ≤ SS < 60.
std::optional<double> parse_time_of_day(std::string_view s) {
  const std::size_t a = s.find(':');
  const std::size_t b = a == std::string_view::npos ? a : s.find(':', a + 1);
  if (b == std::string_view::npos) return std::nullopt;
  const auto h = parse_digits(s.substr(0, a), 2);
  const auto m = parse_digits(s.substr(a + 1, b - a - 1), 2);
  const std::string_view sec = s.substr(b + 1);
  if (!h || !m || *h > 23 || *m > 59 || sec.size() < 2 || sec[0] < '0' || sec[0] > '9' ||
      sec[1] < '0' || sec[1] > '9')
    return std::nullopt;
  double v = 0.0;
  const auto r = fast_float::from_chars(sec.data(), sec.data() + sec.size(), v,
                                        fast_float::chars_format::fixed);
  if (r.ec != std::errc() || r.ptr != sec.data() + sec.size() || !(v < 60.0)) return std::nullopt;
  return static_cast<double>(*h * 3600 + *m * 60) + v;
}

// --- little-endian binary --------------------------------------------------------------------

std::uint32_t load_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

double load_f64(const unsigned char* p) {
  const std::uint64_t bits =
      static_cast<std::uint64_t>(load_u32(p)) | (static_cast<std::uint64_t>(load_u32(p + 4)) << 32);
  return std::bit_cast<double>(bits);
}

constexpr std::size_t tag_header_bytes = 60;
constexpr std::size_t tag_prefix_bytes = tag_header_bytes + 4 + 4 + 8;  // 76
constexpr std::size_t tag_record_bytes = 8;

}  // namespace

std::int64_t days_from_civil(std::int64_t year, unsigned month, unsigned day) {
  // Leap days in years 1..y−1 of the proleptic Gregorian calendar (floor division: y may be ≤ 0).
  const auto leap_days_before = [](std::int64_t y) {
    return floor_div(y - 1, 4) - floor_div(y - 1, 100) + floor_div(y - 1, 400);
  };
  static constexpr std::array<unsigned, 12> before_month = {0,   31,  59,  90,  120, 151,
                                                            181, 212, 243, 273, 304, 334};
  const std::int64_t days_before_year =
      365 * (year - 1970) + leap_days_before(year) - leap_days_before(1970);
  const std::int64_t in_year =
      before_month[month - 1] + (month > 2 && leap_year(year) ? 1 : 0) + (day - 1);
  return days_before_year + in_year;
}

// --- time tag --------------------------------------------------------------------------------

RtklibTimeTag read_rtklib_time_tag(const std::filesystem::path& path) {
  const io::detail::Bytes bytes = io::detail::read_file_bytes(path);
  const std::string source = path.string();
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t size = bytes.size();
  if (size < tag_prefix_bytes)
    throw IoError(fmt::format(
        "{}: {} bytes, expected at least {} (60-byte header, uint32 tick_f, uint32 time, float64 "
        "sec) for an RTKLIB time tag",
        source, size, tag_prefix_bytes));
  RtklibTimeTag tag;
  std::string_view header(bytes.data(), tag_header_bytes);
  header = header.substr(0, std::min(header.find('\0'), header.size()));
  while (!header.empty() &&
         (is_blank(header.back()) || header.back() == '\r' || header.back() == '\n'))
    header.remove_suffix(1);
  if (!header.starts_with("TIMETAG"))
    throw IoError(
        fmt::format("{}: header {} does not start with \"TIMETAG\"; expected an RTKLIB "
                    "time tag (*.tag)",
                    source, quote_text(header)));
  tag.header = std::string(header);
  tag.tick_f = load_u32(p + 60);
  const std::uint32_t time = load_u32(p + 64);
  const double sec = load_f64(p + 68);
  if (!std::isfinite(sec))
    throw InvalidArgument(fmt::format(
        "{}: byte offset 68: sec = {}, expected a finite fraction of a second (start = time + sec)",
        source, sec));
  tag.start_gpst_s = static_cast<double>(time) + sec;
  const std::size_t body = size - tag_prefix_bytes;
  if (body % tag_record_bytes != 0)
    throw IoError(fmt::format(
        "{}: trailing partial record of {} bytes at byte offset {} (records are 8 bytes: uint32 "
        "tick_ms, uint32 file_pos)",
        source, body % tag_record_bytes, size - body % tag_record_bytes));
  const std::size_t n = body / tag_record_bytes;
  tag.tick_ms.resize(n);
  tag.file_pos.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* r = p + tag_prefix_bytes + i * tag_record_bytes;
    tag.tick_ms[i] = load_u32(r);
    tag.file_pos[i] = load_u32(r + 4);
    if (i == 0) continue;
    const auto check = [&](const char* name, std::uint32_t now, std::uint32_t before) {
      if (now < before)
        throw InvalidArgument(fmt::format(
            "{}: record {} (byte offset {}): {} {} is below record {}'s {}; expected "
            "non-decreasing values",
            source, i, tag_prefix_bytes + i * tag_record_bytes, name, now, i - 1, before));
    };
    check("tick_ms", tag.tick_ms[i], tag.tick_ms[i - 1]);
    check("file_pos", tag.file_pos[i], tag.file_pos[i - 1]);
  }
  return tag;
}

double rtklib_time_at(const RtklibTimeTag& tag, std::uint64_t byte_offset) {
  if (tag.file_pos.empty() || tag.file_pos.size() != tag.tick_ms.size())
    throw InvalidArgument(
        fmt::format("time tag with {} file positions and {} ticks; expected as many, at least one",
                    tag.file_pos.size(), tag.tick_ms.size()));
  const auto ms = [&](std::size_t k) { return static_cast<double>(tag.tick_ms[k]); };
  // First record whose file_pos ≥ byte_offset: the file had reached the offset by then.
  const auto it = std::lower_bound(tag.file_pos.begin(), tag.file_pos.end(), byte_offset,
                                   [](std::uint32_t pos, std::uint64_t b) { return pos < b; });
  const auto k = static_cast<std::size_t>(it - tag.file_pos.begin());
  double t_ms = 0.0;
  if (k == 0) {
    t_ms = ms(0);
  } else if (k == tag.file_pos.size()) {
    t_ms = ms(k - 1);  // clamped: beyond what the tag saw written
  } else {
    // file_pos[k−1] < byte_offset ≤ file_pos[k]: the span is never empty.
    const double p0 = tag.file_pos[k - 1], p1 = tag.file_pos[k];
    const double f = (static_cast<double>(byte_offset) - p0) / (p1 - p0);
    t_ms = ms(k - 1) + f * (ms(k) - ms(k - 1));
  }
  return tag.start_gpst_s + t_ms * 1e-3;
}

// --- position solutions ----------------------------------------------------------------------

namespace {

constexpr std::size_t pos_max_fields = 24;

// Checks RTKLIB's column header "%  GPST  latitude(deg) longitude(deg) height(m) …".
void check_pos_header(const std::string& source, const Line& line) {
  std::string_view rest = line.text.substr(1);
  std::array<Field, 2> tok;
  std::size_t n = 0;
  for (std::size_t i = 0; i < rest.size() && n < tok.size();) {
    if (is_blank(rest[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < rest.size() && !is_blank(rest[j])) ++j;
    tok[n++] = {rest.substr(i, j - i), i + 2};
    i = j;
  }
  if (n == 0) return;
  const std::string_view system = tok[0].text;
  if (system != "GPST" && system != "UTC" && system != "JST") return;  // another comment
  if (system != "GPST")
    fail<InvalidArgument>(source, line, tok[0].column,
                          fmt::format("time system {}, expected GPST (RTKLIB solution option "
                                      "\"time format\" in GPST)",
                                      system));
  if (n < 2 || tok[1].text != "latitude(deg)")
    fail<InvalidArgument>(
        source, line, n < 2 ? line.text.size() + 1 : tok[1].column,
        fmt::format("position columns start {}, expected latitude(deg) longitude(deg) height(m) "
                    "(RTKLIB solution format \"lat/lon/height\" in degrees)",
                    quote_text(n < 2 ? std::string_view{} : tok[1].text)));
}

struct PosLine {
  RtklibSolution solution;
  std::string_view stamp;  // "date time" as written
};

PosLine parse_pos_line(const std::string& source, const Line& line) {
  std::array<Field, pos_max_fields> f;
  std::size_t n = 0;
  std::size_t extra_column = 0;
  const std::string_view s = line.text;
  for (std::size_t i = 0; i < s.size();) {
    if (is_blank(s[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && !is_blank(s[j])) ++j;
    if (n < f.size())
      f[n] = {s.substr(i, j - i), i + 1};
    else if (extra_column == 0)
      extra_column = i + 1;
    ++n;
    i = j;
  }
  if (n != 15 && (n < 21 || n > 24))
    fail<IoError>(source, line, n > 24 ? extra_column : s.size() + 1,
                  fmt::format("{} fields, expected 15 (date time lat lon height Q ns sdn sde sdu "
                              "sdne sdeu sdun age ratio) or 21 to 24 (followed by vn ve vu sdvn "
                              "sdve sdvu [sdvne sdveu sdvun])",
                              n));
  RtklibSolution r;
  const auto day = parse_date(f[0].text);
  if (!day)
    fail<IoError>(source, line, f[0].column,
                  fmt::format("date {}: expected YYYY/MM/DD (a valid GPST calendar date)",
                              quote_text(f[0].text)));
  const auto sod = parse_time_of_day(f[1].text);
  if (!sod)
    fail<IoError>(source, line, f[1].column,
                  fmt::format("time {}: expected HH:MM:SS.sss (00 ≤ HH < 24, MM < 60, SS < 60)",
                              quote_text(f[1].text)));
  r.gpst_s = static_cast<double>(*day * 86400) + *sod;
  static constexpr std::array<const char*, pos_max_fields> names = {
      "date", "time", "latitude", "longitude", "height", "Q",     "ns",    "sdn",
      "sde",  "sdu",  "sdne",     "sdeu",      "sdun",   "age",   "ratio", "vn",
      "ve",   "vu",   "sdvn",     "sdve",      "sdvu",   "sdvne", "sdveu", "sdvun"};
  std::array<double, pos_max_fields> v{};
  for (std::size_t k = 2; k < std::min(n, pos_max_fields); ++k) {
    const auto x = parse_real(f[k].text);
    if (!x)
      fail<IoError>(
          source, line, f[k].column,
          fmt::format("{} {}: expected a finite decimal number", names[k], quote_text(f[k].text)));
    v[k] = *x;
  }
  const auto bad = [&](std::size_t k, const char* expected) {
    fail<InvalidArgument>(source, line, f[k].column,
                          fmt::format("{} {}, expected {}", names[k], f[k].text, expected));
  };
  if (!(v[2] >= -90 && v[2] <= 90)) bad(2, "a latitude in [-90, 90] degrees");
  if (!(v[3] >= -180 && v[3] <= 180)) bad(3, "a longitude in [-180, 180] degrees");
  if (!(v[5] >= 1 && v[5] <= 6 && v[5] == std::floor(v[5])))
    bad(5, "a solution quality 1..6 (1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP)");
  if (!(v[6] >= 0 && v[6] <= 255 && v[6] == std::floor(v[6])))
    bad(6, "a whole number of satellites 0..255");
  for (std::size_t k : {7u, 8u, 9u})
    if (v[k] < 0) bad(k, "a standard deviation ≥ 0");
  r.lat_deg = v[2];
  r.lon_deg = v[3];
  r.height_m = v[4];
  r.q = static_cast<int>(v[5]);
  r.ns = static_cast<int>(v[6]);
  r.sd_neu = {v[7], v[8], v[9]};
  r.sd_cross_ne_eu_un = {v[10], v[11], v[12]};
  r.age_s = v[13];
  r.ratio = v[14];
  if (n >= 21) {
    for (std::size_t k : {18u, 19u, 20u})
      if (v[k] < 0) bad(k, "a standard deviation ≥ 0");
    r.velocity_neu = Eigen::Vector3d(v[15], v[16], v[17]);
    r.velocity_sd_neu = Eigen::Vector3d(v[18], v[19], v[20]);
    if (n == 24) r.velocity_sd_cross_ne_eu_un = Eigen::Vector3d(v[21], v[22], v[23]);
  }
  const std::size_t stamp_end = f[1].column - 1 + f[1].text.size();
  return {r, s.substr(f[0].column - 1, stamp_end - (f[0].column - 1))};
}

}  // namespace

std::vector<RtklibSolution> read_rtklib_pos(const std::filesystem::path& path) {
  const io::detail::Bytes bytes = io::detail::read_file_bytes(path);
  const std::string source = path.string();
  std::vector<RtklibSolution> out;
  Lines lines(bytes.view());
  Line line;
  std::string_view previous_stamp;
  std::size_t previous_line = 0;
  while (lines.next(line)) {
    const std::string_view t = trim(line.text);
    if (t.empty()) continue;
    if (t.front() == '%') {
      check_pos_header(source, line);
      continue;
    }
    const PosLine p = parse_pos_line(source, line);
    if (!out.empty() && !(p.solution.gpst_s > out.back().gpst_s))
      fail<InvalidArgument>(
          source, line, line.text.find_first_not_of(" \t") + 1,
          fmt::format("time {} ({:.3f} s GPST) does not increase (line {}: {} = {:.3f} s); "
                      "expected strictly increasing epochs",
                      p.stamp, p.solution.gpst_s, previous_line, previous_stamp,
                      out.back().gpst_s));
    previous_stamp = p.stamp;
    previous_line = line.number;
    out.push_back(p.solution);
  }
  if (out.empty())
    throw IoError(
        fmt::format("{}: no data line (only '%' comments or blank lines); expected "
                    "RTKLIB solution lines \"YYYY/MM/DD HH:MM:SS.sss lat lon height Q …\"",
                    source));
  return out;
}

// --- raw IMU CSV -----------------------------------------------------------------------------

namespace {

constexpr std::array<std::string_view, 7> imu_names = {"acc_x",  "acc_y",  "acc_z", "gyro_x",
                                                       "gyro_y", "gyro_z", "tick"};

struct ImuRow {
  std::array<double, 6> v{};
  std::int64_t tick = 0;
  std::size_t tick_column = 0;
};

// A fault of one line; `droppable` when a truncation could explain it.
struct ImuFault {
  std::size_t column = 0;
  std::string what;
  bool droppable = true;
};

// Splits at ',' into up to 8 trimmed fields; returns the count (8 meaning "more than 7").
std::size_t split_csv(std::string_view s, std::array<Field, 8>& f) {
  std::size_t n = 0;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = s.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? s.size() : comma;
    std::size_t a = start;
    while (a < end && is_blank(s[a])) ++a;
    f[n++] = {trim(s.substr(a, end - a)), a + 1};
    if (comma == std::string_view::npos || n == f.size()) return n;
    start = comma + 1;
  }
}

std::optional<ImuFault> parse_imu_row(std::string_view s, ImuRow& row) {
  std::array<Field, 8> f;
  const std::size_t n = split_csv(s, f);
  if (n > 7)
    return ImuFault{
        f[7].column,
        "more than 7 fields, expected acc_x, acc_y, acc_z, gyro_x, gyro_y, gyro_z, tick", false};
  if (n < 7)
    return ImuFault{s.size() + 1,
                    fmt::format("{} fields, expected 7 (acc_x, acc_y, acc_z, gyro_x, gyro_y, "
                                "gyro_z, tick)",
                                n)};
  for (std::size_t k = 0; k < 6; ++k) {
    const auto x = parse_real(f[k].text);
    if (!x)
      return ImuFault{f[k].column, fmt::format("{} {}: expected a finite decimal number",
                                               imu_names[k], quote_text(f[k].text))};
    row.v[k] = *x;
  }
  const auto tick = parse_digits(f[6].text);
  if (!tick)
    return ImuFault{f[6].column, fmt::format("tick {}: expected a whole number of milliseconds ≥ 0",
                                             quote_text(f[6].text))};
  row.tick = *tick;
  row.tick_column = f[6].column;
  return std::nullopt;
}

// True if `s` is the header line; throws when it looks like one (7 fields, the first starting
// with a letter) but names other columns.
bool imu_header(const std::string& source, const Line& line) {
  const std::string_view t = trim(line.text);
  if (t.empty() || !((t[0] >= 'a' && t[0] <= 'z') || (t[0] >= 'A' && t[0] <= 'Z'))) return false;
  std::array<Field, 8> f;
  if (split_csv(line.text, f) != 7) return false;
  for (std::size_t k = 0; k < 7; ++k)
    if (f[k].text != imu_names[k])
      fail<IoError>(source, line, f[k].column,
                    fmt::format("header column {} is {}, expected the header acc_x, acc_y, acc_z, "
                                "gyro_x, gyro_y, gyro_z, tick",
                                k + 1, quote_text(f[k].text)));
  return true;
}

// Offset of the start of the last non-blank line, or npos.
std::size_t last_line_start(std::string_view all) {
  std::size_t end = all.size();
  while (end > 0 && (is_blank(all[end - 1]) || all[end - 1] == '\n' || all[end - 1] == '\r')) --end;
  if (end == 0) return std::string_view::npos;
  const std::size_t nl = all.rfind('\n', end - 1);
  return nl == std::string_view::npos ? 0 : nl + 1;
}

}  // namespace

RtklibImuLog read_rtklib_imu_csv(const std::filesystem::path& path) {
  const io::detail::Bytes bytes = io::detail::read_file_bytes(path);
  const std::string source = path.string();
  const std::string_view all = bytes.view();
  const std::size_t last_start = last_line_start(all);
  RtklibImuLog log;
  const std::size_t expected = all.size() / 48 + 1;  // a line is ≈ 44 bytes
  log.accel_g.reserve(expected);
  log.gyro_deg_s.reserve(expected);
  log.tick_ms.reserve(expected);
  log.byte_offset.reserve(expected);
  log.crlf_offset.reserve(expected);
  Lines lines(all);
  Line line;
  bool first = true;  // the next data line is the first
  bool header_seen = false;
  std::size_t previous_line = 0;
  while (lines.next(line)) {
    if (blank_line(line.text)) continue;
    if (first && !header_seen && imu_header(source, line)) {
      header_seen = true;
      continue;
    }
    const bool is_first = first;
    const bool is_last = line.offset == last_start;
    first = false;
    ImuRow row;
    if (const auto fault = parse_imu_row(line.text, row)) {
      if (fault->droppable && (is_first || is_last)) {
        ++(is_first ? log.dropped_first : log.dropped_last);
        continue;
      }
      fail<IoError>(
          source, line, fault->column,
          fault->what +
              (fault->droppable ? "; only the first or the last data line may be truncated" : ""));
    }
    if (!log.tick_ms.empty() && row.tick <= log.tick_ms.back()) {
      if (is_last && !line.terminated) {  // the tick itself was cut
        ++log.dropped_last;
        continue;
      }
      fail<InvalidArgument>(
          source, line, row.tick_column,
          fmt::format("tick {} ms does not increase (line {}: {} ms); expected strictly "
                      "increasing IMU ticks",
                      row.tick, previous_line, log.tick_ms.back()));
    }
    log.accel_g.emplace_back(row.v[0], row.v[1], row.v[2]);
    log.gyro_deg_s.emplace_back(row.v[3], row.v[4], row.v[5]);
    log.tick_ms.push_back(row.tick);
    log.byte_offset.push_back(line.offset);
    log.crlf_offset.push_back(line.crlf_offset);
    previous_line = line.number;
  }
  if (log.tick_ms.empty())
    throw IoError(fmt::format(
        "{}: no IMU sample ({} truncated line(s) dropped); expected lines acc_x, acc_y, acc_z, "
        "gyro_x, gyro_y, gyro_z, tick",
        source, log.dropped_first + log.dropped_last));
  return log;
}

}  // namespace latent::nav
