// libFuzzer target for the model text parser: arbitrary bytes in; only InvalidArgument may escape
// parse; anything that parses must print and parse back to the same model, bit for bit.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "latent/core/error.hpp"
#include "latent/process/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  latent::process::Model m;
  try {
    m = latent::process::Model::parse(text);
  } catch (const latent::InvalidArgument&) {
    return 0;
  }
  const std::string printed = m.to_string();
  const auto back = latent::process::Model::parse(printed);  // must not throw
  if (back.size() != m.size() || back.to_string() != printed) std::abort();
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (back[k].code() != m[k].code() || back[k].has_values() != m[k].has_values()) std::abort();
    if (!m[k].has_values()) continue;
    const auto& a = m[k].values();
    const auto& b = back[k].values();
    if (std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) != 0) {
      std::abort();
    }
  }
  return 0;
}
