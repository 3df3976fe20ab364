#include "cli_common.hpp"

#include <cstdio>
#include <filesystem>

#include <fmt/core.h>

#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/io/atomic_file.hpp"

namespace latent::cli {

void add_input_args(CLI::App& cmd, InputArgs& a) {
  cmd.add_option("input", a.path, "Recording: CSV/TSV (.gz), NumPy .npy, or raw .f32/.f64 binary")
      ->required()
      ->check(CLI::ExistingFile);
  cmd.add_option("--rate", a.rate_hz, "Sampling rate [Hz] (default: inferred from --time-column)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--columns,--column", a.columns,
                 "Columns by name or 0-based index, comma separated (default: all)");
  cmd.add_option("--time-column", a.time_column, "Time column (name or index), in seconds");
  cmd.add_option("--format", a.format, "Input format")
      ->check(CLI::IsMember({"auto", "csv", "npy", "raw"}))
      ->capture_default_str();
  cmd.add_option("--raw-dtype", a.raw_dtype, "Raw binary sample type")
      ->check(CLI::IsMember({"f32", "f64"}))
      ->capture_default_str();
  cmd.add_option("--raw-columns", a.raw_columns, "Values per row of a raw binary file")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--unit", a.unit,
                 "Unit of the samples, e.g. deg/s, rad/s, m/s^2 (default: header)");
  cmd.add_option("--delimiter", a.delimiter,
                 "CSV delimiter: ',', ';', 'tab' or 'space' (default: detect)");
  cmd.add_flag("--no-header", a.no_header, "The CSV file has no header line");
}

io::SeriesReadOptions to_read_options(const InputArgs& a) {
  io::SeriesReadOptions o;
  if (a.format == "csv") o.format = io::FileFormat::csv;
  if (a.format == "npy") o.format = io::FileFormat::npy;
  if (a.format == "raw") o.format = io::FileFormat::raw;
  o.raw_dtype = a.raw_dtype == "f32" ? io::RawDtype::f32 : io::RawDtype::f64;
  o.raw_columns = a.raw_columns;
  o.rate_hz = a.rate_hz;
  o.unit = a.unit;
  o.csv.columns = a.columns;
  o.csv.time_column = a.time_column;
  if (a.no_header) o.csv.header = io::HeaderMode::absent;
  if (!a.delimiter.empty()) {
    if (a.delimiter == "tab" || a.delimiter == "\\t") {
      o.csv.delimiter = '\t';
    } else if (a.delimiter == "space") {
      o.csv.delimiter = ' ';
    } else if (a.delimiter.size() == 1) {
      o.csv.delimiter = a.delimiter[0];
    } else {
      throw UsageError("--delimiter '" + a.delimiter +
                       "': expected one character, 'tab' or 'space'");
    }
  }
  return o;
}

io::SeriesFile load_input(const InputArgs& a, bool require_finite) {
  io::SeriesReadOptions o = to_read_options(a);
  o.csv.require_finite = require_finite;
  io::SeriesFile f = io::load_series(a.path, o);

  for (const auto& w : f.warnings) fmt::print(stderr, "latent: warning: {}: {}\n", a.path, w);
  return f;
}

void add_output_args(CLI::App& cmd, OutputArgs& o, const std::string& what) {
  cmd.add_flag("--json", o.json, "Print " + what + " as JSON instead of a table");
  cmd.add_flag("--csv", o.csv, "Print " + what + " as CSV (with a header) instead of a table");
  cmd.add_option("-o,--output", o.output, "Write " + what + " to FILE (.json or .csv), atomically");
  cmd.add_flag("-q,--quiet", o.quiet, "No table on the terminal");
}

void emit(const OutputArgs& o, const nlohmann::json& json, const std::function<std::string()>& csv,
          const std::function<void()>& table) {
  if (o.json && o.csv) throw UsageError("--json and --csv exclude each other");
  if (!o.output.empty()) {
    const std::string ext = std::filesystem::path(o.output).extension().string();
    if (ext == ".json") {
      io::write_atomically(o.output, json.dump(2) + "\n");
    } else if (ext == ".csv") {
      io::write_atomically(o.output, csv());
    } else {
      throw UsageError("-o " + o.output + ": expected a file name ending in .json or .csv");
    }
  }
  if (o.json) {
    fmt::print("{}\n", json.dump(2));
  } else if (o.csv) {
    fmt::print("{}", csv());
  } else if (!o.quiet) {
    table();
  }
  std::fflush(stdout);
}

std::string squared_unit(const std::string& unit) {
  if (unit.empty()) return "unit²";
  if (unit.find_first_of("/*^ ") != std::string::npos) return "(" + unit + ")²";
  return unit + "²";
}

std::string unit_or(const std::string& unit, const std::string& fallback) {
  return unit.empty() ? fallback : unit;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    const auto b = cur.find_first_not_of(" \t");
    const auto e = cur.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? "" : cur.substr(b, e - b + 1));
    cur.clear();
  };
  for (char c : s) {
    if (c == ',') {
      flush();
    } else {
      cur += c;
    }
  }
  flush();
  return out;
}

}  // namespace latent::cli
