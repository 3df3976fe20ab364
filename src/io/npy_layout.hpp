#pragma once
// Where the float64 values of a one-column .npy image are (internal; mapped.cpp maps them in
// place).
#include <cstddef>
#include <optional>
#include <string_view>

namespace latent::io::detail {

struct NpyLayout {
  std::size_t offset = 0;  // of the first value, from the start of the image
  std::size_t rows = 0;
};

// The layout of a .npy image of `size` bytes that starts with `head` (at least its header) when it
// is a valid image of '<f8' (or '=f8') values of shape (n,) or (n, 1) whose data fill the rest of
// the image exactly; nullopt for anything else (other dtypes, shapes, a bad or truncated image:
// parse_npy reports those).
std::optional<NpyLayout> npy_f8_single_column(std::string_view head, std::size_t size);

}  // namespace latent::io::detail
