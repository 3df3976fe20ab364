#include "latent/core/message.hpp"

#include <cstdio>

namespace latent {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string truncate_for_message(std::string_view text, std::size_t max_chars) {
  std::size_t chars = 0, i = 0;
  for (; i < text.size(); ++i) {
    // Count code points: a byte that is not a UTF-8 continuation byte starts one.
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      if (chars == max_chars) break;
      ++chars;
    }
  }
  if (i == text.size()) return std::string(text);
  return std::string(text.substr(0, i)) + "… (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace latent
