#pragma once
// Unit strings of engineering values (MATHS §1.4) built from the signal unit ◇ ("" = unitless).
#include <string>
#include <string_view>

namespace latent::process::detail {

inline std::string grouped(std::string_view u) {
  if (u.find_first_of("/· *") != std::string_view::npos) return "(" + std::string(u) + ")";
  return std::string(u);
}
inline std::string per_sqrt_hz(std::string_view u) {  // ◇/√Hz
  return u.empty() ? "1/√Hz" : std::string(u) + "/√Hz";
}
inline std::string times(std::string_view u, std::string_view s) {  // ◇·s, ◇·√Hz
  return u.empty() ? std::string(s) : std::string(u) + "·" + std::string(s);
}
inline std::string per_second(std::string_view u) {  // ◇/s
  return u.empty() ? "1/s" : std::string(u) + "/s";
}
inline std::string squared_per_second(std::string_view u) {  // ◇²/s (PSD of a GM's driving noise)
  return u.empty() ? "1/s" : grouped(u) + "²/s";
}
inline std::string plain(std::string_view u) { return u.empty() ? "1" : std::string(u); }

}  // namespace latent::process::detail
