#include "process/number_text.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace latent::process::detail {

std::string format_double(double x) {
  char buf[64];
  // Shortest representation that parses back to the same double (C++17 to_chars guarantee).
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::optional<double> parse_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  // from_chars accepts "inf"/"nan" and a leading '-'; reject anything not finite below.
  if (!(s.front() == '-' || s.front() == '.' || (s.front() >= '0' && s.front() <= '9'))) {
    return std::nullopt;
  }
  double v = 0.0;
  auto res = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

}  // namespace latent::process::detail
