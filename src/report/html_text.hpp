#pragma once
// Small text helpers of the page builders.
#include <string>
#include <string_view>

namespace latent::report {

// &, <, >, " and ' as character references: safe in element content and quoted attributes.
std::string escape_html(std::string_view text);
// A number for a table cell: 4 significant digits ("1.234e-05", "0.1235"); "–" for NaN/Inf.
std::string number_text(double v, int digits = 4);

}  // namespace latent::report
