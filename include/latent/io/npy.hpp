#pragma once
// NumPy .npy files (format versions 1.0, 2.0, 3.0). Read: '<f8', '<f4', '>f8', '>f4', '<i4', '<i8'
// (integers converted to double), 1-D (one column "0") or 2-D rows × columns (columns "0", "1",
// ...), C or Fortran order. Write: '<f8' or '<f4', version 1.0 (2.0 when the header needs it).
#include <filesystem>
#include <span>
#include <string_view>

#include "latent/io/table.hpp"

namespace latent::io {

enum class NpyDtype { f8, f4 };

// Throws IoError naming the file and what is wrong (magic, header, dtype, shape, size).
Table read_npy(const std::filesystem::path& path);
// Parses an in-memory .npy image (source_name used in messages).
Table parse_npy(std::string_view bytes, std::string_view source_name);

// 2-D array of shape (rows, cols) in C order (the time column, if any, is not written).
void write_npy(const std::filesystem::path& path, const Table& table,
               NpyDtype dtype = NpyDtype::f8);
// 1-D array.
void write_npy(const std::filesystem::path& path, std::span<const double> values,
               NpyDtype dtype = NpyDtype::f8);

}  // namespace latent::io
