// latent.read_series (the io module): a recording file to its columns, as the CLI reads its
// input (CSV/TSV (.gz), .npy, raw .f32/.f64, ROS 1/2 bags), with the CLI's option names.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "common.hpp"
#include "latent/core/error.hpp"
#include "latent/io/series_reader.hpp"

namespace latent::python {
namespace {

io::SeriesReadOptions read_options(const std::string& format, const std::string& columns,
                                   const std::string& time_column, std::optional<double> rate,
                                   const std::string& raw_dtype, std::size_t raw_columns,
                                   const std::string& unit, const std::string& delimiter,
                                   bool header, const std::string& topic) {
  io::SeriesReadOptions o;
  if (format == "csv") {
    o.format = io::FileFormat::csv;
  } else if (format == "npy") {
    o.format = io::FileFormat::npy;
  } else if (format == "raw") {
    o.format = io::FileFormat::raw;
  } else if (format != "auto") {
    throw InvalidArgument("format = '" + format + "': expected auto, csv, npy or raw");
  }
  if (raw_dtype == "f32") {
    o.raw_dtype = io::RawDtype::f32;
  } else if (raw_dtype != "f64") {
    throw InvalidArgument("raw_dtype = '" + raw_dtype + "': expected f32 or f64");
  }
  if (raw_columns < 1 || raw_columns > 65536)
    throw InvalidArgument("raw_columns = " + std::to_string(raw_columns) +
                          ": expected 1 to 65536 values per row");
  o.raw_columns = raw_columns;
  if (rate) {
    if (!(*rate > 0)) throw InvalidArgument("rate = " + std::to_string(*rate) + ": expected > 0");
    o.rate_hz = *rate;
  }
  o.unit = unit;
  o.csv.columns = columns;
  o.csv.time_column = time_column;
  o.topic = topic;
  if (!header) o.csv.header = io::HeaderMode::absent;
  if (!delimiter.empty()) {
    if (delimiter == "tab" || delimiter == "\t") {
      o.csv.delimiter = '\t';
    } else if (delimiter == "space") {
      o.csv.delimiter = ' ';
    } else if (delimiter.size() == 1) {
      o.csv.delimiter = delimiter[0];
    } else {
      throw InvalidArgument("delimiter = '" + delimiter +
                            "': expected one character, 'tab' or 'space'");
    }
  }
  return o;
}

const char* format_name(io::FileFormat f) {
  switch (f) {
    case io::FileFormat::csv:
      return "csv";
    case io::FileFormat::npy:
      return "npy";
    case io::FileFormat::raw:
      return "raw";
    case io::FileFormat::ros1_bag:
      return "ros1_bag";
    case io::FileFormat::ros2_bag:
      return "ros2_bag";
    case io::FileFormat::detect:
      break;
  }
  return "auto";
}

py::dict read_series_py(const std::string& path, const std::string& format,
                        const std::string& columns, const std::string& time_column,
                        std::optional<double> rate, const std::string& raw_dtype,
                        std::size_t raw_columns, const std::string& unit,
                        const std::string& delimiter, bool header, const std::string& topic) {
  const auto o = read_options(format, columns, time_column, rate, raw_dtype, raw_columns, unit,
                              delimiter, header, topic);
  io::SeriesFile f;
  {
    py::gil_scoped_release release;
    f = io::load_series(path, o);
  }
  py::list cols;
  for (auto& s : f.series) {
    py::dict c;
    c["name"] = s.name;
    c["unit"] = s.unit;
    c["rate"] = s.rate_hz;
    c["samples"] = to_numpy(s.samples);
    cols.append(std::move(c));
  }
  py::dict out;
  out["path"] = path;
  out["columns"] = cols;
  out["rows"] = f.rows;
  out["format"] = format_name(f.format);
  out["warnings"] = f.warnings;
  out["rate_from_time_column"] = f.rate.has_value();
  return out;
}

}  // namespace

void bind_io(py::module_& m) {
  m.def("read_series", &read_series_py, py::arg("path"), py::arg("format") = "auto",
        py::arg("columns") = "", py::arg("time_column") = "", py::arg("rate") = std::nullopt,
        py::arg("raw_dtype") = "f64", py::arg("raw_columns") = 1, py::arg("unit") = "",
        py::arg("delimiter") = "", py::arg("header") = true, py::arg("topic") = "");
}

}  // namespace latent::python
