#include "latent/io/raw.hpp"

#include <cstring>
#include <string>

#include "io/file_bytes.hpp"
#include "latent/core/error.hpp"

namespace latent::io {

Table read_raw(const std::filesystem::path& path, const RawOptions& options) {
  if (options.columns == 0) {
    throw InvalidArgument("columns: 0; expected the number of values per row (≥ 1) of '" +
                          path.string() + "'");
  }
  const detail::Bytes bytes = detail::read_file_bytes(path);
  const std::size_t item = options.dtype == RawDtype::f64 ? 8 : 4;
  const std::size_t row_bytes = item * options.columns;
  if (bytes.size() == 0) throw IoError(path.string() + ": raw file is empty");
  if (bytes.size() % row_bytes != 0) {
    throw IoError(path.string() + ": raw file holds " + std::to_string(bytes.size()) +
                  " bytes, not a multiple of " + std::to_string(row_bytes) + " (" +
                  std::to_string(options.columns) + " column(s) x " + std::to_string(item) +
                  "-byte " + (item == 8 ? "float64" : "float32") +
                  "); wrong dtype or column count?");
  }
  const std::size_t rows = bytes.size() / row_bytes;
  Table t;
  t.source = path.string();
  for (std::size_t j = 0; j < options.columns; ++j) {
    std::vector<double> v(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      const char* p = bytes.data() + i * row_bytes + j * item;
      if (item == 8) {
        std::memcpy(&v[i], p, 8);
      } else {
        float f;
        std::memcpy(&f, p, 4);
        v[i] = f;
      }
    }
    t.columns.push_back(Column{std::to_string(j), {}, std::move(v)});
  }
  return t;
}

}  // namespace latent::io
