#pragma once
// GNSS station coordinate time series (daily positions for regression with latent noise): Hector
// .mom, NGL .tenv3, PBO .pos and two-column CSV, the NGL steps file, and the dates they use.
// Formats, columns, units and errors: docs/data.md "GNSS coordinate series".
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace latent::io {

enum class GnssFormat {
  detect,  // by extension (.mom, .tenv3, .pos, .csv; each also with .gz), then by content
  mom,     // Hector: "# sampling period", "# offset" header lines, then "MJD value" rows
  tenv3,   // Nevada Geodetic Laboratory: east/north/up with formal sigmas
  pos,     // UNAVCO/PBO: dN/dE/dU with formal sigmas
  csv,     // a header, a time column (MJD) and one value column
};

enum class GnssComponent { none, north, east, up };

std::string_view to_string(GnssFormat format);        // "detect", "mom", "tenv3", "pos", "csv"
std::string_view to_string(GnssComponent component);  // "none", "north", "east", "up"

// "north"/"n"/"dn", "east"/"e"/"de", "up"/"u"/"v"/"vertical"/"du"/"h"/"height" (any case), and
// "none". Throws InvalidArgument naming the value and the choices otherwise.
GnssComponent parse_gnss_component(std::string_view text);
// "detect"/"auto", "mom", "tenv3", "pos", "csv" (any case); InvalidArgument otherwise.
GnssFormat parse_gnss_format(std::string_view text);

struct GnssReadOptions {
  GnssFormat format = GnssFormat::detect;  // detect: by extension, then by content
  // Required for the three-component files (.tenv3, .pos): InvalidArgument when none. A one-
  // component file (.mom, CSV) accepts only none (InvalidArgument otherwise: nothing is guessed).
  GnssComponent component = GnssComponent::none;
  // CSV only (InvalidArgument for other formats when set). Header names (as in the header, unit
  // brackets removed) or 0-based indices. Empty time_column: the column named mjd, time or t (any
  // case); empty value_column: the only other column.
  std::string time_column;
  std::string value_column;
};

struct GnssSeries {
  std::string station;              // .tenv3 site / .pos 4-character ID / file stem (.mom, CSV)
  std::string component;            // "north" | "east" | "up" | CSV value column name | "" (.mom)
  std::vector<double> mjd;          // strictly increasing epochs [day, Modified Julian Date]
  std::vector<double> value;        // position of the component [m]
  std::vector<double> sigma;        // formal standard deviation [m] (.tenv3, .pos); else empty
  std::vector<double> offsets_mjd;  // steps from the header (.mom "# offset") [MJD], sorted, unique
  double sampling_period_days = 1.0;       // .mom "# sampling period" [day]; else 1
  GnssFormat format = GnssFormat::detect;  // the format read
  std::string unit = "m";                  // unit of value and sigma

  std::size_t size() const { return mjd.size(); }
};

// Reads a GNSS series file (plain or gzip, detected by its magic bytes). Throws IoError for the
// file and its content (the message names the file, the 1-based line, the column and the text,
// and what was expected: empty file, no data rows, a field that is not a number, too few columns,
// non-finite values, repeated or decreasing epochs) and InvalidArgument for options (component,
// format, CSV column names).
GnssSeries read_gnss(const std::filesystem::path& path, const GnssReadOptions& options = {});
// Same, from text in memory; `file_name` names it in messages, gives the extension for format
// detection (a trailing ".gz" ignored) and the station of .mom/CSV files (its stem).
GnssSeries parse_gnss(std::string_view text, std::string_view file_name,
                      const GnssReadOptions& options = {});

// One line of an NGL steps file (steps.txt): "SITE YYMMMDD 1 description..." (equipment change),
// "SITE YYMMMDD 2 threshold distance magnitude event-id" (earthquake), "SITE YYMMMDD 3 ..."
// (other).
struct GnssStep {
  double mjd = 0.0;         // the date at 00:00 [MJD]
  int code = 0;             // 1, 2 or 3 as in the file
  bool earthquake = false;  // code 2
  std::string description;  // the rest of the line after the code (blank runs kept as one)
};

// The steps of `station` (compared ignoring case), sorted by MJD (lines of the same date in file
// order); empty when the station has none. Only the station's lines are parsed: IoError naming
// file, line and value for a bad date, a bad code or a short line among them; IoError for a file
// with no step line at all; InvalidArgument for an empty station.
std::vector<GnssStep> read_ngl_steps(const std::filesystem::path& path, std::string_view station);
std::vector<GnssStep> parse_ngl_steps(std::string_view text, std::string_view file_name,
                                      std::string_view station);

// Modified Julian Date of a Gregorian calendar date at 00:00 (1858-11-17 = 0; 1995-05-19 =
// 49856). InvalidArgument for a month outside 1–12 or a day outside the month.
double civil_to_mjd(int year, int month, int day);
// "95MAY19" (two-digit year: 50–99 → 19xx, 00–49 → 20xx; month in any case) → MJD at 00:00.
// InvalidArgument naming the text otherwise.
double ngl_date_to_mjd(std::string_view yymmmdd);
// An epoch as the CLI takes it (--steps 2005-03-13,55000): an ISO date "YYYY-MM-DD" (at 00:00),
// optionally with a time "THH:MM[:SS]" or " HH:MM[:SS]", or an MJD number ("55000", "55000.5").
// InvalidArgument naming the text and both forms otherwise (also for a number in 1900–2100,
// which looks like a year, and for epochs outside MJD 0–100000, 1858-11-17 to 2132-09-01).
double parse_epoch_mjd(std::string_view text);

}  // namespace latent::io
