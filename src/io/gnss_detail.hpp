#pragma once
// Shared pieces of the GNSS readers (internal): lines, blank-separated fields, exact numbers, and
// the messages that name file, line, column and value.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "latent/io/gnss.hpp"

namespace latent::io::gnss_detail {

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

std::string_view trim(std::string_view s);
bool iequals(std::string_view a, std::string_view b);
bool istarts_with(std::string_view s, std::string_view prefix);

// Physical lines without their end ('\n', "\r\n", or '\r' when the text has no '\n'); a UTF-8
// byte-order mark at the start is skipped.
class Lines {
 public:
  explicit Lines(std::string_view text);
  bool next(std::string_view& line);              // false at the end
  std::size_t number() const { return number_; }  // 1-based number of the last line returned

 private:
  std::string_view text_;
  char eol_ = '\n';
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

// Blank-separated fields of a line.
std::vector<std::string_view> split_blanks(std::string_view line);

// The whole text as one decimal number (fast_float, locale-free, exact); nullopt otherwise. A
// leading '+' is accepted; "nan"/"inf" parse (the callers reject non-finite values by name).
std::optional<double> to_number(std::string_view text);

// Shortest text that reads back to `v` ("55000.5").
std::string number_text(double v);

// The name without a trailing ".gz" (any case), and the station of a file: its stem after that.
std::string_view without_gz(std::string_view name);
std::string stem_of(std::string_view file_name);

// "<file>:<line>: <what>" as IoError.
[[noreturn]] void fail(std::string_view file, std::size_t line, const std::string& what);

// Field `index` (0-based) of `fields` as a finite number, or IoError "<file>:<line>: column <k>
// (<name>): cannot parse "<text>" as a number ..." / "... value "<text>" is not finite ...".
double finite_field(const std::vector<std::string_view>& fields, std::size_t index,
                    std::string_view name, std::string_view file, std::size_t line);

// Epoch order: IoError "<file>:<line>: epoch MJD x repeats line p" or "... is before MJD y on line
// p; expected strictly increasing epochs" when `mjd` does not follow `previous`.
void check_epoch_order(double previous, std::size_t previous_line, double mjd, std::size_t line,
                       std::string_view file);

// The CSV reader (gnss_csv.cpp): header, time and value columns, then parse_csv.
GnssSeries parse_gnss_csv(std::string_view text, std::string_view file,
                          const GnssReadOptions& options);

}  // namespace latent::io::gnss_detail
