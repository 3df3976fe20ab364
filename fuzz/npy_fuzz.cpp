// libFuzzer target for the .npy parser and read_f64_column's layout check: any bytes; only IoError
// may escape parse_npy, and whenever npy_f8_single_column accepts the bytes (latent wv then reads
// the values straight from the file), parse_npy must read the same image as one column of exactly
// those values.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "io/npy_layout.hpp"
#include "latent/core/error.hpp"
#include "latent/io/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto layout = latent::io::detail::npy_f8_single_column(bytes, bytes.size());
  try {
    const latent::io::Table t = latent::io::parse_npy(bytes, "fuzz.npy");
    for (const auto& c : t.columns)
      if (c.values.size() != t.rows()) __builtin_trap();
    if (layout) {
      if (t.columns.size() != 1 || t.rows() != layout->rows) __builtin_trap();
      for (std::size_t i = 0; i < layout->rows; ++i) {
        double v;
        std::memcpy(&v, bytes.data() + layout->offset + 8 * i, 8);
        const double w = t.columns[0].values[i];
        if (std::memcmp(&v, &w, 8) != 0) __builtin_trap();  // bit for bit, NaN payloads included
      }
    }
  } catch (const latent::IoError&) {
    if (layout) __builtin_trap();  // the layout check accepted what the parser refuses
  }
  return 0;
}
