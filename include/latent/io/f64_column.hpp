#pragma once
// One column of float64 samples read straight into its final storage: a raw `.f64` file of one
// column, or a `.npy` '<f8' array of one column (1-D, or 2-D with one column), uncompressed. One
// read() from the page cache into 2 MiB-page storage (LargeBuffer), where load_series reads the
// file into a byte buffer and then copies it into the column (two copies, twice the memory).
// A read-only mmap of the file was tried instead: on this kernel file pages are 4 KiB, and the
// Haar WV's passes over them took longer than the copy saves (bench/README.md, issue 15).
// `latent wv` uses it; every other file goes through load_series.
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "latent/core/large_buffer.hpp"
#include "latent/core/series.hpp"
#include "latent/io/series_reader.hpp"

namespace latent::io {

struct F64Column {
  LargeBuffer buffer;
  std::string name;  // "0", as load_series names the column
  std::string unit;  // options.unit
  double rate_hz = 0.0;
  FileFormat format = FileFormat::detect;  // raw or npy
  std::span<const double> samples() const { return buffer.span(); }
};

// The file's one column, when load_series(path, options) would give exactly one series whose
// samples are the file's float64 values as stored: a raw file of float64 and one column per row, or
// a .npy '<f8' array of one column, neither gzip-compressed, with options.rate_hz given, no time
// column and no column selection other than "0". nullopt in every other case, including a file
// load_series would refuse: its error then comes from load_series. The samples are not screened
// here (that would be a pass of its own): the estimator's screening is the first pass, and when it
// refuses the series, require_finite_column gives load_series' message for a non-finite sample.
std::optional<F64Column> read_f64_column(const std::filesystem::path& path,
                                         const SeriesReadOptions& options);

// Throws load_series' InvalidArgument (with csv.require_finite) for the first non-finite sample of
// `c` read from `path`; returns when every sample is finite.
void require_finite_column(const F64Column& c, const std::filesystem::path& path);

}  // namespace latent::io
