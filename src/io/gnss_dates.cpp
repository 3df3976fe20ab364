// Calendar dates → Modified Julian Date for the GNSS readers and the CLI's --steps.
#include <cmath>
#include <optional>
#include <string>

#include "io/file_bytes.hpp"
#include "io/gnss_detail.hpp"
#include "latent/core/error.hpp"
#include "latent/io/gnss.hpp"

namespace latent::io {
namespace {

using gnss_detail::trim;

bool leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int days_in_month(int y, int m) {
  static constexpr int days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap(y) ? 29 : days[m - 1];
}

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

int digits_value(std::string_view s) {
  int v = 0;
  for (char c : s) v = v * 10 + (c - '0');
  return v;
}

[[noreturn]] void bad_epoch(std::string_view text, const std::string& why = {}) {
  throw InvalidArgument("epoch " + detail::quote_text(text) + ": " +
                        (why.empty() ? std::string() : why + "; ") +
                        "expected an ISO date YYYY-MM-DD (e.g. 2005-03-13, optionally with a time "
                        "THH:MM[:SS]) or a Modified Julian Date (e.g. 55000 or 55000.5)");
}

// "HH:MM" or "HH:MM:SS[.s]" as a fraction of a day; nullopt when malformed or out of range.
std::optional<double> day_fraction(std::string_view t) {
  if (t.size() < 5 || t[2] != ':' || !all_digits(t.substr(0, 2)) || !all_digits(t.substr(3, 2))) {
    return std::nullopt;
  }
  const int h = digits_value(t.substr(0, 2));
  const int m = digits_value(t.substr(3, 2));
  double s = 0.0;
  if (t.size() > 5) {
    if (t[5] != ':' || t.size() < 8 || !all_digits(t.substr(6, 2))) return std::nullopt;
    const auto v = gnss_detail::to_number(t.substr(6));
    if (!v || !(*v >= 0.0 && *v < 60.0)) return std::nullopt;
    s = *v;
  }
  if (h > 23 || m > 59) return std::nullopt;
  return (h * 3600.0 + m * 60.0 + s) / 86400.0;
}

}  // namespace

double civil_to_mjd(int year, int month, int day) {
  if (year < 1 || year > 9999) {
    throw InvalidArgument("year " + std::to_string(year) + ": expected 1 to 9999");
  }
  if (month < 1 || month > 12) {
    throw InvalidArgument("month " + std::to_string(month) + ": expected 1 to 12");
  }
  if (day < 1 || day > days_in_month(year, month)) {
    throw InvalidArgument("day " + std::to_string(day) + " of " + std::to_string(year) + "-" +
                          (month < 10 ? "0" : "") + std::to_string(month) + ": expected 1 to " +
                          std::to_string(days_in_month(year, month)));
  }
  // Count days from 0000-03-01 in the proleptic Gregorian calendar, with the year starting in
  // March so that the leap day is the last day of the year: 400-year eras of 146097 days, then
  // 365 days a year plus the leap days so far, then the day of the (March-based) year, where
  // (153·m + 2)/5 is the cumulative length of the months 31,30,31,30,31, 31,30,31,30,31, 31,28.
  const int y = month <= 2 ? year - 1 : year;
  const int era = y / 400;  // y ≥ 0 here
  const int year_of_era = y - era * 400;
  const int m = (month + 9) % 12;  // March = 0
  const int day_of_year = (153 * m + 2) / 5 + day - 1;
  const long day_of_era = 365L * year_of_era + year_of_era / 4 - year_of_era / 100 + day_of_year;
  const long days_since_0000_03_01 = 146097L * era + day_of_era;
  // 1858-11-17 (MJD 0) is day 678881 of that count.
  return static_cast<double>(days_since_0000_03_01 - 678881L);
}

double ngl_date_to_mjd(std::string_view text) {
  static constexpr const char* months[] = {"JAN", "FEB", "MAR", "APR", "MAY", "JUN",
                                           "JUL", "AUG", "SEP", "OCT", "NOV", "DEC"};
  const auto bad = [&](const std::string& why) {
    throw InvalidArgument("date " + detail::quote_text(text) + ": " + why +
                          "; expected YYMMMDD such as 95MAY19 (year 50-99 = 19xx, 00-49 = 20xx)");
  };
  if (text.size() != 7 || !all_digits(text.substr(0, 2)) || !all_digits(text.substr(5, 2))) {
    bad("not of the form YYMMMDD");
  }
  int month = 0;
  for (int i = 0; i < 12; ++i) {
    if (gnss_detail::iequals(text.substr(2, 3), months[i])) month = i + 1;
  }
  if (month == 0) bad("unknown month " + detail::quote_text(text.substr(2, 3)));
  const int yy = digits_value(text.substr(0, 2));
  const int year = yy >= 50 ? 1900 + yy : 2000 + yy;
  const int day = digits_value(text.substr(5, 2));
  if (day < 1 || day > days_in_month(year, month)) {
    bad("day " + std::to_string(day) + " is not in " + months[month - 1] + " " +
        std::to_string(year));
  }
  return civil_to_mjd(year, month, day);
}

double parse_epoch_mjd(std::string_view raw) {
  const std::string_view text = trim(raw);
  if (text.empty()) bad_epoch(raw, "empty");
  if (text.size() >= 10 && text[4] == '-' && text[7] == '-' && all_digits(text.substr(0, 4)) &&
      all_digits(text.substr(5, 2)) && all_digits(text.substr(8, 2))) {
    const int y = digits_value(text.substr(0, 4));
    const int m = digits_value(text.substr(5, 2));
    const int d = digits_value(text.substr(8, 2));
    if (y < 1 || m < 1 || m > 12 || d < 1 || d > days_in_month(y, m)) {
      bad_epoch(raw, "no such date");
    }
    double fraction = 0.0;
    if (text.size() > 10) {
      if (text[10] != 'T' && text[10] != ' ') bad_epoch(raw);
      const auto f = day_fraction(text.substr(11));
      if (!f) bad_epoch(raw, "the time is not HH:MM or HH:MM:SS (00:00 to 23:59:59)");
      fraction = *f;
    }
    const double mjd = civil_to_mjd(y, m, d) + fraction;
    if (mjd < 0.0 || mjd >= 100000.0) bad_epoch(raw, "outside 1858-11-17 (MJD 0) to 2132-09-01");
    return mjd;
  }
  const auto v = gnss_detail::to_number(text);
  if (!v) bad_epoch(raw);
  if (!std::isfinite(*v)) bad_epoch(raw, "not finite");
  if (*v >= 1900.0 && *v <= 2100.0) {
    bad_epoch(raw, "this looks like a year, not an MJD (MJD " + gnss_detail::number_text(*v) +
                       " is in " + std::to_string(1858 + static_cast<int>(*v / 365.25)) + ")");
  }
  if (*v < 0.0 || *v >= 100000.0) {
    bad_epoch(raw, "outside MJD 0 (1858-11-17) to 100000 (2132-09-01)");
  }
  return *v;
}

}  // namespace latent::io
