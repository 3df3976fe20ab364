// Lines, fields, numbers and messages shared by the GNSS readers (gnss_detail.hpp).
#include <fast_float/fast_float.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "io/file_bytes.hpp"
#include "io/gnss_detail.hpp"
#include "latent/core/error.hpp"

namespace latent::io::gnss_detail {

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

namespace {
char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }
}  // namespace

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

bool istarts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && iequals(s.substr(0, prefix.size()), prefix);
}

Lines::Lines(std::string_view text) : text_(text) {
  if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  if (std::memchr(text_.data(), '\n', text_.size()) == nullptr &&
      std::memchr(text_.data(), '\r', text_.size()) != nullptr) {
    eol_ = '\r';  // classic Mac OS line ends
  }
}

bool Lines::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const char* start = text_.data() + pos_;
  const void* end = std::memchr(start, eol_, text_.size() - pos_);
  std::size_t len =
      end ? static_cast<std::size_t>(static_cast<const char*>(end) - start) : text_.size() - pos_;
  pos_ += len + 1;
  if (len > 0 && start[len - 1] == '\r') --len;
  line = std::string_view(start, len);
  ++number_;
  return true;
}

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_blank(line[j])) ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::optional<double> to_number(std::string_view text) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first == last) return std::nullopt;
  if (*first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
  double v = 0.0;
  const auto r = fast_float::from_chars(first, last, v);
  if (r.ec != std::errc() || r.ptr != last) return std::nullopt;
  return v;
}

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string_view without_gz(std::string_view name) {
  if (name.size() > 3 && iequals(name.substr(name.size() - 3), ".gz")) name.remove_suffix(3);
  return name;
}

std::string stem_of(std::string_view file_name) {
  return std::filesystem::path(std::string(without_gz(file_name))).stem().string();
}

void fail(std::string_view file, std::size_t line, const std::string& what) {
  throw IoError(std::string(file) + ":" + std::to_string(line) + ": " + what);
}

double finite_field(const std::vector<std::string_view>& fields, std::size_t index,
                    std::string_view name, std::string_view file, std::size_t line) {
  const std::string column = "column " + std::to_string(index + 1) + " (" + std::string(name) + ")";
  const std::string_view text = fields[index];
  const auto v = to_number(text);
  if (!v) {
    fail(file, line,
         column + ": cannot parse " + detail::quote_text(text) + " as a number; expected a " +
             "decimal number");
  }
  if (!std::isfinite(*v)) {
    fail(file, line,
         column + ": value " + detail::quote_text(text) + " is not finite; expected a finite " +
             "number (remove the row instead of marking it)");
  }
  return *v;
}

void check_epoch_order(double previous, std::size_t previous_line, double mjd, std::size_t line,
                       std::string_view file) {
  if (mjd > previous) return;
  if (mjd == previous) {
    fail(file, line,
         "epoch MJD " + number_text(mjd) + " repeats line " + std::to_string(previous_line) +
             "; expected strictly increasing epochs (one position per epoch)");
  }
  fail(file, line,
       "epoch MJD " + number_text(mjd) + " is before MJD " + number_text(previous) + " on line " +
           std::to_string(previous_line) + "; expected strictly increasing epochs");
}

}  // namespace latent::io::gnss_detail
