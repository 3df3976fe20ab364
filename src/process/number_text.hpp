#pragma once
// Locale-free, exact number text for the model text form: shortest round-trip printing
// (std::to_chars) and strict parsing (std::from_chars), so parse(print(x)) == x bit for bit.
#include <optional>
#include <string>
#include <string_view>

namespace latent::process::detail {

std::string format_double(double x);
// Parses the whole of `s` as a finite decimal number (optional leading '+'); nullopt otherwise.
std::optional<double> parse_double(std::string_view s);

}  // namespace latent::process::detail
