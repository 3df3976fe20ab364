// libFuzzer target for the report's reading of results: arbitrary bytes → JSON parse → the page.
// Only a JSON parse error (or number overflow) or InvalidArgument (a value of the wrong shape,
// named by its pointer) may escape; a page that renders must be one HTML document with its five
// scripts.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "latent/core/error.hpp"
#include "latent/report/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(data, data + size);
  } catch (const nlohmann::json::parse_error&) {
    return 0;
  } catch (const nlohmann::json::out_of_range&) {  // a number beyond double ("1e999")
    return 0;
  }
  std::string html;
  try {
    html = latent::report::render_html(j);
  } catch (const latent::InvalidArgument& e) {
    if (std::string(e.what()).rfind("report: /", 0) != 0) std::abort();  // names a pointer
    return 0;
  }
  if (html.rfind("<!DOCTYPE html>", 0) != 0) std::abort();
  std::size_t closes = 0;
  for (std::size_t p = html.find("</script>"); p != std::string::npos;
       p = html.find("</script>", p + 1))
    ++closes;
  if (closes != 5) std::abort();  // the data could not close a script element
  return 0;
}
