#pragma once
// One call from a file name to the series an estimator takes (what the CLI calls).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "latent/core/series.hpp"
#include "latent/io/bag.hpp"
#include "latent/io/csv.hpp"
#include "latent/io/rate.hpp"
#include "latent/io/raw.hpp"

namespace latent::io {

// ros1_bag / ros2_bag are detected by content only (docs/data.md "ROS bags").
enum class FileFormat { detect, csv, npy, raw, ros1_bag, ros2_bag };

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
  // Bags: the topic to read; empty = the only sensor_msgs/Imu topic. The header stamps are the time
  // column (csv.time_column must be empty); csv.columns selects among the message's columns.
  std::string topic;
};

struct SeriesFile {
  std::vector<Series> series;              // one per selected column
  std::optional<RateInfo> rate;            // when a time column was read
  std::vector<std::string> warnings;       // jitter, gaps, given rate ≠ time column
  FileFormat format = FileFormat::detect;  // format actually read
  std::size_t rows = 0;
  // For a bag: topic, type, every topic, the absolute start stamp (table.time is empty here).
  std::optional<BagRead> bag;
};

// Throws IoError (file or content) or InvalidArgument (options): no rate given and no time column
// (not for bags: their stamps are the time column), fewer than two times, non-monotonic time,
// unknown column or topic.
SeriesFile load_series(const std::filesystem::path& path, const SeriesReadOptions& options = {});
std::vector<Series> read_series(const std::filesystem::path& path,
                                const SeriesReadOptions& options = {});

// The sample type of a raw file: the .f32 / .f64 extension (under a .gz too) when the format is
// detected, else options.raw_dtype.
RawDtype raw_dtype_of(const std::filesystem::path& path, const SeriesReadOptions& options);

// Format implied by the file name (".csv.gz" → csv, ".npy" → npy, ".f32" → raw, ...); detect if
// unknown.
FileFormat format_from_extension(const std::filesystem::path& path);

}  // namespace latent::io
