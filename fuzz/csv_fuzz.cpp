// libFuzzer target for the CSV parser: any bytes, several option sets; only the documented
// exceptions (IoError for content, InvalidArgument for options/columns) may escape.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the options, the rest is the file content.
  const std::uint8_t sel = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  latent::io::CsvOptions opt;
  constexpr char delims[] = {'\0', ',', ';', '\t', ' ', '|', '\0', '\0'};
  opt.delimiter = delims[sel & 7];
  opt.header = static_cast<latent::io::HeaderMode>((sel >> 3) % 3);
  opt.require_finite = (sel & 0x20) != 0;
  if (sel & 0x40) opt.columns = "1,0";
  if (sel & 0x80) opt.time_column = "0";
  try {
    const latent::io::Table t = latent::io::parse_csv(text, opt, "fuzz.csv");
    // Invariant: every column has the same length.
    for (const auto& c : t.columns) {
      if (c.values.size() != t.rows()) __builtin_trap();
    }
    if (t.has_time() && t.time.values.size() != t.rows()) __builtin_trap();
  } catch (const latent::IoError&) {
  } catch (const latent::InvalidArgument&) {
  }
  return 0;
}
