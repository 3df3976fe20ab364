// GNSS coordinate series readers: Hector .mom, NGL .tenv3, PBO .pos, CSV (docs/data.md "GNSS
// coordinate series").
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>

#include "io/file_bytes.hpp"
#include "io/gnss_detail.hpp"
#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"
#include "latent/io/gnss.hpp"

namespace latent::io {
namespace {

using namespace gnss_detail;

// Accumulates epochs in file order, checking that they increase strictly.
struct Rows {
  std::vector<double> mjd, value, sigma;
  std::size_t last_line = 0;

  void add(double t, double v, std::size_t line, std::string_view file) {
    if (!mjd.empty()) check_epoch_order(mjd.back(), last_line, t, line, file);
    mjd.push_back(t);
    value.push_back(v);
    last_line = line;
  }
};

GnssFormat format_from_name(std::string_view file_name) {
  const std::string ext =
      std::filesystem::path(std::string(without_gz(file_name))).extension().string();
  if (iequals(ext, ".mom")) return GnssFormat::mom;
  if (iequals(ext, ".tenv3")) return GnssFormat::tenv3;
  if (iequals(ext, ".pos")) return GnssFormat::pos;
  if (iequals(ext, ".csv")) return GnssFormat::csv;
  return GnssFormat::detect;
}

bool looks_like_ngl_date(std::string_view s) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  return s.size() == 7 && digit(s[0]) && digit(s[1]) && alpha(s[2]) && alpha(s[3]) && alpha(s[4]) &&
         digit(s[5]) && digit(s[6]);
}

GnssFormat format_from_content(std::string_view text, std::string_view file) {
  Lines lines(text);
  std::string_view line;
  bool hector_header = false;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    if (istarts_with(t, "PBO Station Position") || istarts_with(t, "Format Version") ||
        istarts_with(t, "4-character ID")) {
      return GnssFormat::pos;
    }
    if (t.front() == '#') {
      const std::string_view body = trim(t.substr(1));
      hector_header =
          hector_header || istarts_with(body, "sampling period") || istarts_with(body, "offset");
      continue;
    }
    if (hector_header) return GnssFormat::mom;
    const auto fields = split_blanks(t);
    if (iequals(fields[0], "site") || (fields.size() >= 17 && looks_like_ngl_date(fields[1]))) {
      return GnssFormat::tenv3;
    }
    const bool numbers = fields.size() >= 2 && std::all_of(fields.begin(), fields.end(),
                                                           [](auto f) { return to_number(f); });
    if (numbers) return GnssFormat::mom;
    if (t.find_first_of(",;\"\t") != std::string_view::npos || fields.size() >= 2) {
      return GnssFormat::csv;
    }
    break;
  }
  throw IoError(std::string(file) +
                ": cannot tell the GNSS format from the name or the content; expected a Hector "
                ".mom, NGL .tenv3, PBO .pos or CSV file (give the format)");
}

std::string format_label(GnssFormat f) {
  switch (f) {
    case GnssFormat::mom:
      return "a Hector .mom file";
    case GnssFormat::tenv3:
      return "an NGL .tenv3 file";
    case GnssFormat::pos:
      return "a PBO .pos file";
    case GnssFormat::csv:
      return "a CSV file";
    case GnssFormat::detect:
      break;
  }
  return "a GNSS file";
}

void check_options(GnssFormat f, const GnssReadOptions& o, std::string_view file) {
  const std::string what = "'" + std::string(file) + "' is " + format_label(f);
  const bool three = f == GnssFormat::tenv3 || f == GnssFormat::pos;
  if (three && o.component == GnssComponent::none) {
    throw InvalidArgument("component: " + what +
                          ", which has three components; choose north, east or up");
  }
  if (!three && o.component != GnssComponent::none) {
    throw InvalidArgument(
        "component '" + std::string(to_string(o.component)) + "': " + what +
        " with one component; leave the component unset" +
        (f == GnssFormat::csv ? " (choose the CSV column with value_column)" : ""));
  }
  if (f != GnssFormat::csv && !(o.time_column.empty() && o.value_column.empty())) {
    throw InvalidArgument(std::string(o.time_column.empty() ? "value_column" : "time_column") +
                          ": " + what + "; time_column and value_column apply to CSV files only");
  }
}

// Hector .mom: "# sampling period <days>", "# offset <MJD> ..." header lines (other '#' lines
// ignored), then "MJD value [more columns ignored]" rows.
GnssSeries parse_mom(std::string_view text, std::string_view file) {
  GnssSeries s;
  Rows rows;
  Lines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    const std::size_t n = lines.number();
    if (t.front() == '#') {
      const std::string_view body = trim(t.substr(1));
      std::string_view token;
      const auto keyword_value = [&](std::string_view keyword) -> std::optional<double> {
        if (!istarts_with(body, keyword)) return std::nullopt;
        const std::string_view rest = body.substr(keyword.size());
        if (!rest.empty() && !is_blank(rest.front())) return std::nullopt;  // "offsets", ...
        const auto f = split_blanks(rest);
        if (f.empty()) fail(file, n, "'# " + std::string(keyword) + "' without a value");
        token = f[0];
        const auto v = to_number(f[0]);
        if (!v || !std::isfinite(*v)) {
          fail(file, n,
               "'# " + std::string(keyword) + "': cannot parse " + detail::quote_text(f[0]) +
                   " as a finite number");
        }
        return v;
      };
      if (const auto v = keyword_value("sampling period")) {
        if (!(*v > 0.0)) {
          fail(file, n,
               "'# sampling period' " + detail::quote_text(token) +
                   ": expected a positive number of days");
        }
        s.sampling_period_days = *v;
      } else if (const auto v2 = keyword_value("offset")) {
        s.offsets_mjd.push_back(*v2);
      }
      continue;
    }
    const auto f = split_blanks(t);
    if (f.size() < 2) {
      fail(file, n,
           std::to_string(f.size()) + " field, expected 2 (MJD value) in " +
               format_label(GnssFormat::mom));
    }
    const double mjd = finite_field(f, 0, "MJD", file, n);
    rows.add(mjd, finite_field(f, 1, "value", file, n), n, file);
  }
  s.mjd = std::move(rows.mjd);
  s.value = std::move(rows.value);
  s.station = stem_of(file);
  return s;
}

// Column indices (0-based) of a component's value and sigma in a three-component row.
struct ComponentColumns {
  std::size_t integer;  // .tenv3: integer part (e0/n0/u0); .pos: unused
  std::size_t value;
  std::size_t sigma;
  const char* integer_name;
  const char* value_name;
  const char* sigma_name;
};

ComponentColumns tenv3_columns(GnssComponent c) {
  switch (c) {
    case GnssComponent::east:
      return {7, 8, 14, "e0", "east", "sig_e"};
    case GnssComponent::north:
      return {9, 10, 15, "n0", "north", "sig_n"};
    default:
      return {11, 12, 16, "u0", "up", "sig_u"};
  }
}

ComponentColumns pos_columns(GnssComponent c) {
  switch (c) {
    case GnssComponent::north:
      return {0, 15, 18, "", "dN", "Sn"};
    case GnssComponent::east:
      return {0, 16, 19, "", "dE", "Se"};
    default:
      return {0, 17, 20, "", "dU", "Su"};
  }
}

double sigma_field(const std::vector<std::string_view>& f, std::size_t i, const char* name,
                   std::string_view file, std::size_t n) {
  const double v = finite_field(f, i, name, file, n);
  if (v < 0.0) {
    fail(file, n,
         "column " + std::to_string(i + 1) + " (" + name + "): standard deviation " +
             detail::quote_text(f[i]) + " is negative; expected a value >= 0");
  }
  return v;
}

void too_few(std::string_view file, std::size_t n, std::size_t got, std::size_t need,
             const char* columns) {
  fail(file, n,
       std::to_string(got) + " fields, expected " + std::to_string(need) + " (" + columns + ")");
}

constexpr const char* kTenv3Columns =
    "site YYMMMDD yyyy.yyyy MJD week d reflon e0 east n0 north u0 up ant sig_e sig_n sig_u "
    "corr_en corr_eu corr_nu lat lon height";

// NGL .tenv3: an optional "site YYMMMDD ..." header, then 23 blank-separated columns; the
// component is the integer part plus the fractional part (e0 + east, ...).
GnssSeries parse_tenv3(std::string_view text, std::string_view file, GnssComponent c) {
  const ComponentColumns col = tenv3_columns(c);
  GnssSeries s;
  Rows rows;
  std::size_t site_line = 0;
  Lines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const auto f = split_blanks(line);
    if (f.empty()) continue;
    const std::size_t n = lines.number();
    if (iequals(f[0], "site") && (f.size() < 2 || iequals(f[1], "YYMMMDD"))) continue;
    if (f.size() < 17) too_few(file, n, f.size(), 23, kTenv3Columns);
    if (site_line == 0) {
      s.station = std::string(f[0]);
      site_line = n;
    } else if (f[0] != s.station) {
      fail(file, n,
           "column 1 (site): station " + detail::quote_text(f[0]) + " differs from " +
               detail::quote_text(s.station) + " on line " + std::to_string(site_line) +
               "; expected one station per .tenv3 file");
    }
    const double mjd = finite_field(f, 3, "MJD", file, n);
    const double v = finite_field(f, col.integer, col.integer_name, file, n) +
                     finite_field(f, col.value, col.value_name, file, n);
    rows.add(mjd, v, n, file);
    rows.sigma.push_back(sigma_field(f, col.sigma, col.sigma_name, file, n));
  }
  s.mjd = std::move(rows.mjd);
  s.value = std::move(rows.value);
  s.sigma = std::move(rows.sigma);
  return s;
}

constexpr const char* kPosColumns =
    "YYYYMMDD HHMMSS MJD X Y Z Sx Sy Sz Rxy Rxz Ryz NLat Elong Height dN dE dU Sn Se Su Rne Rnu "
    "Reu Soln";

// PBO .pos: a header up to the "*YYYYMMDD HHMMSS ..." column line (the station from its
// "4-character ID:" line), then 25 blank-separated columns; dN/dE/dU with Sn/Se/Su.
GnssSeries parse_pos(std::string_view text, std::string_view file, GnssComponent c) {
  const ComponentColumns col = pos_columns(c);
  GnssSeries s;
  Rows rows;
  bool in_data = false;
  Lines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    const std::size_t n = lines.number();
    if (!in_data) {
      if (istarts_with(t, "4-character ID")) {
        const std::size_t colon = t.find(':');
        if (colon != std::string_view::npos) s.station = std::string(trim(t.substr(colon + 1)));
      }
      in_data = t.front() == '*';
      continue;
    }
    const auto f = split_blanks(t);
    if (f.size() < 21) too_few(file, n, f.size(), 25, kPosColumns);
    const double mjd = finite_field(f, 2, "MJD", file, n);
    rows.add(mjd, finite_field(f, col.value, col.value_name, file, n), n, file);
    rows.sigma.push_back(sigma_field(f, col.sigma, col.sigma_name, file, n));
  }
  if (!in_data) {
    throw IoError(std::string(file) +
                  ": no column line '*YYYYMMDD HHMMSS JJJJJ.JJJJ ...' (expected after 'End Field "
                  "Description' in a PBO .pos header), so no data rows");
  }
  if (s.station.empty()) s.station = stem_of(file);
  s.mjd = std::move(rows.mjd);
  s.value = std::move(rows.value);
  s.sigma = std::move(rows.sigma);
  return s;
}

}  // namespace

std::string_view to_string(GnssFormat format) {
  switch (format) {
    case GnssFormat::mom:
      return "mom";
    case GnssFormat::tenv3:
      return "tenv3";
    case GnssFormat::pos:
      return "pos";
    case GnssFormat::csv:
      return "csv";
    case GnssFormat::detect:
      break;
  }
  return "detect";
}

std::string_view to_string(GnssComponent component) {
  switch (component) {
    case GnssComponent::north:
      return "north";
    case GnssComponent::east:
      return "east";
    case GnssComponent::up:
      return "up";
    case GnssComponent::none:
      break;
  }
  return "none";
}

GnssComponent parse_gnss_component(std::string_view text) {
  const std::string_view t = trim(text);
  const auto any = [&](std::initializer_list<const char*> words) {
    return std::any_of(words.begin(), words.end(), [&](const char* w) { return iequals(t, w); });
  };
  if (any({"north", "n", "dn"})) return GnssComponent::north;
  if (any({"east", "e", "de"})) return GnssComponent::east;
  if (any({"up", "u", "v", "vertical", "du", "h", "height"})) return GnssComponent::up;
  if (any({"none"})) return GnssComponent::none;
  throw InvalidArgument("component " + detail::quote_text(text) +
                        ": expected north, east or up (or n, e, u; none for one-component "
                        "files)");
}

GnssFormat parse_gnss_format(std::string_view text) {
  const std::string_view t = trim(text);
  for (GnssFormat f : {GnssFormat::mom, GnssFormat::tenv3, GnssFormat::pos, GnssFormat::csv}) {
    if (iequals(t, to_string(f))) return f;
  }
  if (iequals(t, "detect") || iequals(t, "auto")) return GnssFormat::detect;
  throw InvalidArgument("GNSS format " + detail::quote_text(text) +
                        ": expected mom, tenv3, pos, csv or detect");
}

GnssSeries parse_gnss(std::string_view text, std::string_view file_name,
                      const GnssReadOptions& options) {
  std::string_view body = text;
  if (body.size() >= 3 && body.substr(0, 3) == "\xEF\xBB\xBF") body.remove_prefix(3);
  if (std::all_of(body.begin(), body.end(), [](char c) { return is_blank(c) || c == '\n'; })) {
    throw IoError(std::string(file_name) +
                  ": empty file; expected a GNSS series (Hector .mom, NGL .tenv3, PBO .pos or "
                  "CSV)");
  }
  GnssFormat format = options.format;
  if (format == GnssFormat::detect) format = format_from_name(file_name);
  if (format == GnssFormat::detect) format = format_from_content(text, file_name);
  check_options(format, options, file_name);
  GnssSeries s;
  switch (format) {
    case GnssFormat::mom:
      s = parse_mom(text, file_name);
      break;
    case GnssFormat::tenv3:
      s = parse_tenv3(text, file_name, options.component);
      break;
    case GnssFormat::pos:
      s = parse_pos(text, file_name, options.component);
      break;
    default:
      s = parse_gnss_csv(text, file_name, options);
      break;
  }
  if (s.mjd.empty()) {
    throw IoError(std::string(file_name) + ": no data rows (" + format_label(format) +
                  " with a header only); expected epochs with values");
  }
  if (format != GnssFormat::csv) s.component = std::string(to_string(options.component));
  if (format == GnssFormat::mom) s.component.clear();
  std::sort(s.offsets_mjd.begin(), s.offsets_mjd.end());
  s.offsets_mjd.erase(std::unique(s.offsets_mjd.begin(), s.offsets_mjd.end()), s.offsets_mjd.end());
  s.format = format;
  return s;
}

GnssSeries read_gnss(const std::filesystem::path& path, const GnssReadOptions& options) {
  const detail::Bytes bytes = detail::read_file_bytes(path);
  return parse_gnss(bytes.view(), path.string(), options);
}

}  // namespace latent::io
