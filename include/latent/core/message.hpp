#pragma once
// Small helpers for InvalidArgument / IoError messages: numbers in a readable form and echoed user
// text bounded in length (a message must not repeat 160 KB of model text).
#include <cstddef>
#include <string>
#include <string_view>

namespace latent {

// %.6g form of a double ("1e+308", "0.05", "nan", "inf").
std::string format_number(double v);

// `text` if it has at most `max_chars` characters (UTF-8 code points), otherwise its first
// `max_chars` code points followed by "…" and the total size ("… (160000 bytes)").
std::string truncate_for_message(std::string_view text, std::size_t max_chars = 80);

}  // namespace latent
