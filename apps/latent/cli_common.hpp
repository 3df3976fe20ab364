#pragma once
// Flags and helpers shared by the subcommands: reading the input series, writing the outputs.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "latent/core/series.hpp"
#include "latent/io/series_reader.hpp"

namespace latent::cli {

struct InputArgs {
  std::string path;
  double rate_hz = 0.0;         // --rate; 0 = from the time column
  std::string columns;          // --columns / --column: names or 0-based indices, comma separated
  std::string time_column;      // --time-column
  std::string format = "auto";  // --format auto|csv|npy|raw
  std::string raw_dtype = "f64";
  std::size_t raw_columns = 1;
  std::string unit;        // --unit: signal unit for every column (overrides the header)
  std::string delimiter;   // --delimiter
  bool no_header = false;  // --no-header
};

// Adds the input file (positional) and the flags above to `cmd`.
void add_input_args(CLI::App& cmd, InputArgs& a);
io::SeriesReadOptions to_read_options(const InputArgs& a);
// Reads the selected columns; prints the reader's warnings (jitter, gaps) to stderr. Estimators
// need finite samples: with require_finite (the default) a NaN/Inf is an error naming file, line,
// column and value (docs/data.md: gaps are never filled silently).
io::SeriesFile load_input(const InputArgs& a, bool require_finite = true);

struct OutputArgs {
  bool json = false;   // --json: JSON on stdout instead of the table
  bool csv = false;    // --csv: CSV on stdout instead of the table
  std::string output;  // -o FILE: .json or .csv, written atomically
  bool quiet = false;  // -q: no table on the terminal
};
void add_output_args(CLI::App& cmd, OutputArgs& o, const std::string& what);

// Writes the result in the forms asked: table on the terminal (default), --json / --csv on stdout,
// -o FILE by its extension (.json, .csv), atomically. The csv callback returns the whole CSV text.
void emit(const OutputArgs& o, const nlohmann::json& json, const std::function<std::string()>& csv,
          const std::function<void()>& table);

// "(rad/s)²" from "rad/s", "unit²" when unknown.
std::string squared_unit(const std::string& unit);
std::string unit_or(const std::string& unit, const std::string& fallback = "unit");
// Splits "a,b,c" (trims blanks).
std::vector<std::string> split_list(const std::string& s);

}  // namespace latent::cli
