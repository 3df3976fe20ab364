#pragma once
// One call from a file name to the series an estimator takes (what the CLI calls).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "latent/core/series.hpp"
#include "latent/io/csv.hpp"
#include "latent/io/rate.hpp"
#include "latent/io/raw.hpp"

namespace latent::io {

enum class FileFormat { detect, csv, npy, raw };

struct SeriesReadOptions {
  FileFormat format = FileFormat::detect;  // detect: by extension (docs/data.md), then magic bytes
  CsvOptions csv;  // csv.columns / csv.time_column select columns (also for npy/raw)
  RawDtype raw_dtype = RawDtype::f64;  // for raw files; .f32 / .f64 extensions set it
  std::size_t raw_columns = 1;         // values per row of a raw file
  double rate_hz = 0.0;                // sampling rate [Hz]; 0 = infer from the time column
  double time_scale_s =
      0.0;  // seconds per time unit; 0 = from the time column's unit (s, ms, us, ns), else 1
  std::string unit;  // unit for every series; empty = from the header
  RateOptions rate;  // jitter / gap thresholds for the inference
};

struct SeriesFile {
  std::vector<Series> series;              // one per selected column
  std::optional<RateInfo> rate;            // when a time column was read
  std::vector<std::string> warnings;       // jitter, gaps, given rate ≠ time column
  FileFormat format = FileFormat::detect;  // format actually read
  std::size_t rows = 0;
};

// Throws IoError (file or content) or InvalidArgument (options): no rate given and no time column,
// fewer than two times, non-monotonic time, unknown column.
SeriesFile load_series(const std::filesystem::path& path, const SeriesReadOptions& options = {});
std::vector<Series> read_series(const std::filesystem::path& path,
                                const SeriesReadOptions& options = {});

// Format implied by the file name (".csv.gz" → csv, ".npy" → npy, ".f32" → raw, ...); detect if
// unknown.
FileFormat format_from_extension(const std::filesystem::path& path);

}  // namespace latent::io
