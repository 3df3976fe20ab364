// float64 columns read straight into their storage (f64_column.hpp).
#include "latent/io/f64_column.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <string_view>

#include "io/npy_layout.hpp"

namespace latent::io {
namespace {

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Reads exactly `n` bytes at `offset`; false on any short read or error.
bool read_at(int fd, char* dst, std::size_t n, std::size_t offset) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd, dst + done, n - done, static_cast<off_t>(offset + done));
    if (r <= 0) return false;
    done += static_cast<std::size_t>(r);
  }
  return true;
}

}  // namespace

std::optional<F64Column> read_f64_column(const std::filesystem::path& path,
                                         const SeriesReadOptions& options) {
  if (!(options.rate_hz > 0.0) || !std::isfinite(options.rate_hz) ||
      !options.csv.time_column.empty())
    return std::nullopt;
  if (!options.csv.columns.empty() && options.csv.columns != "0") return std::nullopt;
  FileFormat format =
      options.format != FileFormat::detect ? options.format : format_from_extension(path);
  if (format != FileFormat::detect && format != FileFormat::raw && format != FileFormat::npy)
    return std::nullopt;
  if (format == FileFormat::raw &&
      (raw_dtype_of(path, options) != RawDtype::f64 || options.raw_columns != 1))
    return std::nullopt;
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (f.fd < 0 || ::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0)
    return std::nullopt;
  const auto size = static_cast<std::size_t>(st.st_size);
  std::string head(std::min<std::size_t>(size, 65536 + 12), '\0');
  if (!read_at(f.fd, head.data(), head.size(), 0)) return std::nullopt;
  if (head.size() >= 2 && static_cast<unsigned char>(head[0]) == 0x1f &&
      static_cast<unsigned char>(head[1]) == 0x8b)
    return std::nullopt;  // gzip: read and decompressed by load_series
  const bool npy_magic =
      head.size() >= 6 && std::string_view(head).substr(0, 6) == std::string_view("\x93NUMPY", 6);
  if (format == FileFormat::detect) {
    if (!npy_magic) return std::nullopt;  // load_series reads it as CSV
    format = FileFormat::npy;
  }
  std::size_t offset = 0, rows = 0;
  if (format == FileFormat::npy) {
    // The layout check needs the data size: the header, then the size of the rest from fstat.
    const auto layout = detail::npy_f8_single_column(head, size);
    if (!layout) return std::nullopt;
    offset = layout->offset;
    rows = layout->rows;
  } else {
    if (size % sizeof(double) != 0) return std::nullopt;
    rows = size / sizeof(double);
  }
  if (rows == 0) return std::nullopt;
  F64Column c;
  c.buffer = LargeBuffer(rows);
  if (!read_at(f.fd, reinterpret_cast<char*>(c.buffer.data()), rows * sizeof(double), offset))
    return std::nullopt;
  c.name = "0";
  c.unit = options.unit;
  c.rate_hz = options.rate_hz;
  c.format = format;
  return c;
}

void require_finite_column(const F64Column& c, const std::filesystem::path& path) {
  latent::require_finite(c.samples(), path.string() + ": column '" + c.name + "'");
}

}  // namespace latent::io
