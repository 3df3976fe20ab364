// latent.read_series (the io module): a recording file to its columns, as the CLI reads its
// input (CSV/TSV (.gz), .npy, raw .f32/.f64, ROS 1/2 bags), with the CLI's option names; and
// latent.read_gnss / read_ngl_steps: GNSS station coordinate series (.mom, .tenv3, .pos, CSV).
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "common.hpp"
#include "latent/core/error.hpp"
#include "latent/io/gnss.hpp"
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

// latent.GnssSeries: the arrays are NumPy copies made once, when the file is read.
struct GnssSeriesPy {
  std::string path;
  std::string station;
  std::string component;
  py::array_t<double> mjd;
  py::array_t<double> value;
  py::array_t<double> sigma;  // empty when the file has no formal sigma (.mom, CSV)
  std::vector<double> offsets_mjd;
  double sampling_period_days = 1.0;
  std::string format;
  std::string unit;
};

GnssSeriesPy read_gnss_py(const std::filesystem::path& path, std::optional<std::string> component,
                          std::optional<std::string> format, std::optional<std::string> time_column,
                          std::optional<std::string> value_column) {
  io::GnssReadOptions o;
  if (component) o.component = io::parse_gnss_component(*component);
  if (format) o.format = io::parse_gnss_format(*format);
  if (time_column) o.time_column = *time_column;
  if (value_column) o.value_column = *value_column;
  io::GnssSeries s;
  {
    py::gil_scoped_release release;
    s = io::read_gnss(path, o);
  }
  GnssSeriesPy out;
  out.path = path.string();
  out.station = std::move(s.station);
  out.component = std::move(s.component);
  out.mjd = to_numpy(s.mjd);
  out.value = to_numpy(s.value);
  out.sigma = to_numpy(s.sigma);
  out.offsets_mjd = std::move(s.offsets_mjd);
  out.sampling_period_days = s.sampling_period_days;
  out.format = std::string(io::to_string(s.format));
  out.unit = std::move(s.unit);
  return out;
}

std::string gnss_repr(const GnssSeriesPy& s) {
  const auto n = static_cast<std::size_t>(s.mjd.size());
  std::string r = "<latent.GnssSeries " + s.station +
                  (s.component.empty() ? "" : " " + s.component) + " (" + s.format +
                  "): " + std::to_string(n) + " epochs";
  if (n > 0) {
    const double* t = s.mjd.data();
    r += " from MJD " + py::str(py::float_(t[0])).cast<std::string>() + " to " +
         py::str(py::float_(t[n - 1])).cast<std::string>();
  }
  r += ", value [" + s.unit + "]";
  if (s.sigma.size() > 0) r += " with sigma";
  r += ", " + std::to_string(s.offsets_mjd.size()) + " offset" +
       (s.offsets_mjd.size() == 1 ? "" : "s") + ">";
  return r;
}

py::list read_ngl_steps_py(const std::filesystem::path& path, const std::string& station) {
  std::vector<io::GnssStep> steps;
  {
    py::gil_scoped_release release;
    steps = io::read_ngl_steps(path, station);
  }
  py::list out;
  for (const auto& s : steps) {
    py::dict d;
    d["mjd"] = s.mjd;
    d["code"] = s.code;
    d["earthquake"] = s.earthquake;
    d["description"] = s.description;
    out.append(std::move(d));
  }
  return out;
}

}  // namespace

void bind_io(py::module_& m) {
  py::class_<GnssSeriesPy>(m, "GnssSeries",
                           "A GNSS station coordinate series (latent.read_gnss): mjd — epochs "
                           "[MJD, day], strictly increasing; value — the component [m]; sigma — "
                           "formal 1-sigma [m] (.tenv3, .pos; empty otherwise); station; component "
                           "(north/east/up, the CSV value column, or '' for .mom); offsets_mjd — "
                           "steps of the .mom header [MJD]; sampling_period_days; format; unit. "
                           "len(): number of epochs.")
      .def_readonly("path", &GnssSeriesPy::path)
      .def_readonly("station", &GnssSeriesPy::station)
      .def_readonly("component", &GnssSeriesPy::component)
      .def_readonly("mjd", &GnssSeriesPy::mjd)
      .def_readonly("value", &GnssSeriesPy::value)
      .def_readonly("sigma", &GnssSeriesPy::sigma)
      .def_readonly("offsets_mjd", &GnssSeriesPy::offsets_mjd)
      .def_readonly("sampling_period_days", &GnssSeriesPy::sampling_period_days)
      .def_readonly("format", &GnssSeriesPy::format)
      .def_readonly("unit", &GnssSeriesPy::unit)
      .def("__len__", [](const GnssSeriesPy& s) { return static_cast<std::size_t>(s.mjd.size()); })
      .def("__repr__", &gnss_repr)
      .def("to_dict", [](const GnssSeriesPy& s) {
        py::dict d;
        d["path"] = s.path;
        d["station"] = s.station;
        d["component"] = s.component;
        d["mjd"] = s.mjd;
        d["value"] = s.value;
        d["sigma"] = s.sigma;
        d["offsets_mjd"] = s.offsets_mjd;
        d["sampling_period_days"] = s.sampling_period_days;
        d["format"] = s.format;
        d["unit"] = s.unit;
        return d;
      });
  m.def("read_gnss", &read_gnss_py, py::arg("path"), py::arg("component") = std::nullopt,
        py::arg("format") = std::nullopt, py::arg("time_column") = std::nullopt,
        py::arg("value_column") = std::nullopt,
        "Reads a GNSS station coordinate series: Hector .mom, NGL .tenv3, PBO .pos or CSV "
        "(plain or gzip; format None = from the extension, then the content). component "
        "(north/east/up, or n/e/u) is required for .tenv3 and .pos and refused for one-component "
        "files; time_column/value_column choose CSV columns (default: the column named mjd, time "
        "or t, and the only other one). Bad files and options raise ValueError with the file, "
        "line, column and value (docs/data.md).");
  m.def("read_ngl_steps", &read_ngl_steps_py, py::arg("path"), py::arg("station"),
        "The steps of one station in an NGL steps file (steps.txt), sorted by date: a list of "
        "dicts with mjd (the date at 00:00), code (1 equipment, 2 earthquake, 3 other), "
        "earthquake (bool) and description (the rest of the line).");

  m.def("read_series", &read_series_py, py::arg("path"), py::arg("format") = "auto",
        py::arg("columns") = "", py::arg("time_column") = "", py::arg("rate") = std::nullopt,
        py::arg("raw_dtype") = "f64", py::arg("raw_columns") = 1, py::arg("unit") = "",
        py::arg("delimiter") = "", py::arg("header") = true, py::arg("topic") = "");
}

}  // namespace latent::python
