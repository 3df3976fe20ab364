#pragma once
// Headerless little-endian binary samples, interleaved by row (sample 0 of every column, then
// sample 1, ...).
#include <cstddef>
#include <filesystem>

#include "latent/io/table.hpp"

namespace latent::io {

enum class RawDtype { f32, f64 };

struct RawOptions {
  RawDtype dtype = RawDtype::f64;
  std::size_t columns = 1;  // values per row; the file size must be a multiple of columns·sizeof
};

// Columns are named "0", "1", ... Throws IoError if the size is not a whole number of rows or the
// file is empty; InvalidArgument if columns == 0.
Table read_raw(const std::filesystem::path& path, const RawOptions& options);

}  // namespace latent::io
