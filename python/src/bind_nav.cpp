// latent.read_rtklib_pos, read_rtklib_time_tag, rtklib_time_at, read_rtklib_imu_csv,
// imu_from_rtklib, gnss_from_rtklib, align_static_then_course (the nav module's RTKLIB readers
// and the recorded-drive import, include/latent/nav/rtklib.hpp and recorded_run.hpp).
//
// Each reader's result is an opaque Python object that keeps the C++ struct (shared, immutable)
// and the NumPy arrays of its fields, built once when the object is made (read-only: they are a
// view of what the C++ side holds, not an input to it). Passing such an object on
// (imu_from_rtklib(log, tag), ...) hands the C++ struct over without a copy.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common.hpp"
#include "latent/core/error.hpp"
#include "latent/nav/attitude.hpp"
#include "latent/nav/ins_run.hpp"
#include "latent/nav/recorded_run.hpp"
#include "latent/nav/rtklib.hpp"

namespace latent::python {
namespace {

using nav::GnssFix;
using nav::ImuSamples;
using nav::RtklibImuLog;
using nav::RtklibSolution;
using nav::RtklibTimeTag;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A C++ result and the NumPy arrays of its fields (made once, read-only).
template <typename T>
struct Held {
  std::shared_ptr<const T> value;
  py::dict fields;
};

using HeldTag = Held<RtklibTimeTag>;
using HeldSolutions = Held<std::vector<RtklibSolution>>;
using HeldImuLog = Held<RtklibImuLog>;
using HeldImu = Held<ImuSamples>;
using HeldGnss = Held<std::vector<GnssFix>>;

py::object read_only(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// n × 3 rows, NaN where `row(i)` has no value.
template <typename Row>
py::object rows3(std::size_t n, Row row) {
  py::array_t<double> a({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  double* w = a.mutable_data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<Eigen::Vector3d> v = row(i);
    for (int k = 0; k < 3; ++k) w[3 * i + static_cast<std::size_t>(k)] = v ? (*v)[k] : kNaN;
  }
  return read_only(a);
}

template <typename Value>
py::object column(std::size_t n, Value value) {
  using V = decltype(value(std::size_t{0}));
  py::array_t<V> a(static_cast<py::ssize_t>(n));
  V* w = a.mutable_data();
  for (std::size_t i = 0; i < n; ++i) w[i] = value(i);
  return read_only(a);
}

template <typename T>
py::object int64_column(const std::vector<T>& v) {
  return column(v.size(), [&](std::size_t i) { return static_cast<std::int64_t>(v[i]); });
}

py::object doubles(const std::vector<double>& v) {
  return column(v.size(), [&](std::size_t i) { return v[i]; });
}

py::object vec3s(const std::vector<Eigen::Vector3d>& v) {
  return rows3(v.size(), [&](std::size_t i) { return std::optional<Eigen::Vector3d>(v[i]); });
}

// --- building the held objects (GIL held) -------------------------------------------------

HeldTag hold(RtklibTimeTag&& t) {
  HeldTag h;
  h.value = std::make_shared<const RtklibTimeTag>(std::move(t));
  const auto& v = *h.value;
  h.fields["header"] = v.header;
  h.fields["tick_f"] = v.tick_f;
  h.fields["start_gpst_s"] = v.start_gpst_s;
  h.fields["tick_ms"] = int64_column(v.tick_ms);
  h.fields["file_pos"] = int64_column(v.file_pos);
  return h;
}

HeldSolutions hold(std::vector<RtklibSolution>&& s) {
  HeldSolutions h;
  h.value = std::make_shared<const std::vector<RtklibSolution>>(std::move(s));
  const auto& v = *h.value;
  const std::size_t n = v.size();
  auto& f = h.fields;
  f["gpst_s"] = column(n, [&](std::size_t i) { return v[i].gpst_s; });
  f["lat_deg"] = column(n, [&](std::size_t i) { return v[i].lat_deg; });
  f["lon_deg"] = column(n, [&](std::size_t i) { return v[i].lon_deg; });
  f["height_m"] = column(n, [&](std::size_t i) { return v[i].height_m; });
  f["q"] = column(n, [&](std::size_t i) { return static_cast<std::int64_t>(v[i].q); });
  f["ns"] = column(n, [&](std::size_t i) { return static_cast<std::int64_t>(v[i].ns); });
  f["sd_neu"] = rows3(n, [&](std::size_t i) { return std::optional(v[i].sd_neu); });
  f["sd_cross_ne_eu_un"] =
      rows3(n, [&](std::size_t i) { return std::optional(v[i].sd_cross_ne_eu_un); });
  f["age_s"] = column(n, [&](std::size_t i) { return v[i].age_s; });
  f["ratio"] = column(n, [&](std::size_t i) { return v[i].ratio; });
  f["velocity_neu"] = rows3(n, [&](std::size_t i) { return v[i].velocity_neu; });
  f["velocity_sd_neu"] = rows3(n, [&](std::size_t i) { return v[i].velocity_sd_neu; });
  f["velocity_sd_cross_ne_eu_un"] =
      rows3(n, [&](std::size_t i) { return v[i].velocity_sd_cross_ne_eu_un; });
  return h;
}

HeldImuLog hold(RtklibImuLog&& l) {
  HeldImuLog h;
  h.value = std::make_shared<const RtklibImuLog>(std::move(l));
  const auto& v = *h.value;
  h.fields["accel_g"] = vec3s(v.accel_g);
  h.fields["gyro_deg_s"] = vec3s(v.gyro_deg_s);
  h.fields["tick_ms"] = int64_column(v.tick_ms);
  h.fields["byte_offset"] = int64_column(v.byte_offset);
  h.fields["crlf_offset"] = int64_column(v.crlf_offset);
  h.fields["dropped_first"] = v.dropped_first;
  h.fields["dropped_last"] = v.dropped_last;
  return h;
}

HeldImu hold(ImuSamples&& s, std::optional<double> seconds_per_tick) {
  HeldImu h;
  h.value = std::make_shared<const ImuSamples>(std::move(s));
  const auto& v = *h.value;
  h.fields["time_s"] = doubles(v.time_s);
  h.fields["gyro_rad_s"] = vec3s(v.gyro_rad_s);
  h.fields["accel_m_s2"] = vec3s(v.accel_m_s2);
  h.fields["seconds_per_tick"] =
      seconds_per_tick ? py::object(py::float_(*seconds_per_tick)) : py::object(py::none());
  return h;
}

HeldGnss hold(std::vector<GnssFix>&& g) {
  HeldGnss h;
  h.value = std::make_shared<const std::vector<GnssFix>>(std::move(g));
  const auto& v = *h.value;
  const std::size_t n = v.size();
  h.fields["time_s"] = column(n, [&](std::size_t i) { return v[i].time_s; });
  h.fields["lat_rad"] = column(n, [&](std::size_t i) { return v[i].antenna.lat_rad; });
  h.fields["lon_rad"] = column(n, [&](std::size_t i) { return v[i].antenna.lon_rad; });
  h.fields["h_m"] = column(n, [&](std::size_t i) { return v[i].antenna.h_m; });
  h.fields["velocity_ned"] = rows3(n, [&](std::size_t i) { return v[i].velocity_n; });
  return h;
}

// --- inputs from arrays (latent/__init__.py makes them C-contiguous float64 beforehand) ----

using Rows3 = py::array_t<double, py::array::c_style>;

std::size_t rows_of(const Rows3& a, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InvalidArgument(what + ": an array of shape " + std::string(py::str(a.attr("shape"))) +
                          "; expected n × 3");
  return static_cast<std::size_t>(a.shape(0));
}

void require_rows(std::size_t rows, std::size_t n, const std::string& what) {
  if (rows != n)
    throw InvalidArgument(what + ": " + std::to_string(rows) + " rows; expected " +
                          std::to_string(n) + " (one per time)");
}

Eigen::Vector3d row_of(const Rows3& a, std::size_t i) {
  const double* p = a.data() + 3 * i;
  return {p[0], p[1], p[2]};
}

HeldImu imu_samples(const InputArray& time_s, const Rows3& gyro_rad_s, const Rows3& accel_m_s2) {
  const auto t = samples_of(time_s, "time_s");
  require_rows(rows_of(gyro_rad_s, "gyro_rad_s"), t.size(), "gyro_rad_s");
  require_rows(rows_of(accel_m_s2, "accel_m_s2"), t.size(), "accel_m_s2");
  ImuSamples s;
  s.time_s.assign(t.begin(), t.end());
  s.gyro_rad_s.resize(t.size());
  s.accel_m_s2.resize(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
      throw InvalidArgument("time_s[" + std::to_string(i) + "] = " + std::to_string(t[i]) +
                            ": expected finite times, strictly increasing");
    s.gyro_rad_s[i] = row_of(gyro_rad_s, i);
    s.accel_m_s2[i] = row_of(accel_m_s2, i);
    if (!s.gyro_rad_s[i].allFinite() || !s.accel_m_s2[i].allFinite())
      throw InvalidArgument("sample " + std::to_string(i) +
                            ": non-finite gyro or accelerometer value; expected finite numbers");
  }
  return hold(std::move(s), std::nullopt);
}

HeldGnss gnss_fixes(const InputArray& time_s, const InputArray& lat_rad, const InputArray& lon_rad,
                    const InputArray& h_m, const Rows3& velocity_ned) {
  const auto t = samples_of(time_s, "time_s");
  const auto lat = samples_of(lat_rad, "lat_rad");
  const auto lon = samples_of(lon_rad, "lon_rad");
  const auto h = samples_of(h_m, "h_m");
  require_rows(lat.size(), t.size(), "lat_rad");
  require_rows(lon.size(), t.size(), "lon_rad");
  require_rows(h.size(), t.size(), "h_m");
  require_rows(rows_of(velocity_ned, "velocity_ned"), t.size(), "velocity_ned");
  std::vector<GnssFix> g(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
      throw InvalidArgument("time_s[" + std::to_string(i) + "] = " + std::to_string(t[i]) +
                            ": expected finite times, strictly increasing");
    if (!std::isfinite(lat[i]) || !std::isfinite(lon[i]) || !std::isfinite(h[i]))
      throw InvalidArgument("fix " + std::to_string(i) +
                            ": non-finite position; expected finite lat_rad, lon_rad, h_m");
    g[i].time_s = t[i];
    g[i].antenna = {lat[i], lon[i], h[i]};
    const Eigen::Vector3d v = row_of(velocity_ned, i);
    if (v.allFinite()) {
      g[i].velocity_n = v;
    } else if (!v.array().isNaN().all()) {
      throw InvalidArgument("velocity_ned row " + std::to_string(i) +
                            ": partly NaN; expected three finite values or a row of NaN (none)");
    }
  }
  return hold(std::move(g));
}

// --- the functions ---------------------------------------------------------------------------

HeldSolutions read_pos(const std::string& path) {
  std::vector<RtklibSolution> s;
  {
    py::gil_scoped_release unlocked;
    s = nav::read_rtklib_pos(path);
  }
  return hold(std::move(s));
}

HeldTag read_tag(const std::string& path) {
  RtklibTimeTag t;
  {
    py::gil_scoped_release unlocked;
    t = nav::read_rtklib_time_tag(path);
  }
  return hold(std::move(t));
}

HeldImuLog read_imu_csv(const std::string& path) {
  RtklibImuLog l;
  {
    py::gil_scoped_release unlocked;
    l = nav::read_rtklib_imu_csv(path);
  }
  return hold(std::move(l));
}

py::array_t<double> time_at(const HeldTag& tag,
                            const py::array_t<std::uint64_t, py::array::c_style>& offsets) {
  py::array_t<double> out(
      std::vector<py::ssize_t>(offsets.shape(), offsets.shape() + offsets.ndim()));
  const auto n = static_cast<std::size_t>(offsets.size());
  const std::uint64_t* in = offsets.data();
  double* w = out.mutable_data();
  const auto t = tag.value;
  {
    py::gil_scoped_release unlocked;
    if (n == 0) (void)nav::rtklib_time_at(*t, 0);  // the same error for a tag without records
    for (std::size_t i = 0; i < n; ++i) w[i] = nav::rtklib_time_at(*t, in[i]);
  }
  return out;
}

HeldImu imu_from_rtklib(const HeldImuLog& log, const HeldTag& tag, double delay_s,
                        const Rows3& C_bi) {
  if (C_bi.ndim() != 2 || C_bi.shape(0) != 3 || C_bi.shape(1) != 3)
    throw InvalidArgument("C_bi: expected a 3 × 3 rotation matrix (IMU axes → body)");
  if (!std::isfinite(delay_s))
    throw InvalidArgument("delay_s = " + std::to_string(delay_s) + ": expected a finite delay");
  nav::RtklibImuImport import;
  import.delay_s = delay_s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) import.C_bi(r, c) = C_bi.data()[3 * r + c];
  if (!import.C_bi.allFinite()) throw InvalidArgument("C_bi: non-finite entries");
  const auto l = log.value;
  const auto t = tag.value;
  ImuSamples s;
  double seconds_per_tick = 0.0;
  {
    py::gil_scoped_release unlocked;
    s = nav::imu_from_rtklib(*l, *t, import, &seconds_per_tick);
  }
  return hold(std::move(s), seconds_per_tick);
}

HeldGnss gnss_from_rtklib(const HeldSolutions& solutions, int max_q, double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz < 0)
    throw InvalidArgument("rate_hz = " + std::to_string(rate_hz) +
                          ": expected a rate ≥ 0 (0: every solution)");
  const auto s = solutions.value;
  std::vector<GnssFix> g;
  {
    py::gil_scoped_release unlocked;
    g = nav::gnss_from_rtklib(*s, {.max_q = max_q, .rate_hz = rate_hz});
  }
  return hold(std::move(g));
}

py::array_t<double> vector3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_data()[k] = v[k];
  return a;
}

py::dict align(const HeldImu& imu, const HeldGnss& gnss, double static_speed_m_s,
               double moving_speed_m_s, const InputArray& lever_arm_b) {
  const auto l = samples_of(lever_arm_b, "lever_arm_b");
  if (l.size() != 3 || !std::isfinite(l[0]) || !std::isfinite(l[1]) || !std::isfinite(l[2]))
    throw InvalidArgument("lever_arm_b: expected 3 finite values (IMU → antenna, body, m)");
  nav::AlignmentOptions o;
  o.static_speed_m_s = static_speed_m_s;
  o.moving_speed_m_s = moving_speed_m_s;
  o.lever_arm_b = {l[0], l[1], l[2]};
  const auto i = imu.value;
  const auto g = gnss.value;
  nav::Alignment a;
  nav::Euler e;
  {
    py::gil_scoped_release unlocked;
    a = nav::align_static_then_course(*i, *g, o);
    e = nav::euler_from_C_nb(a.state.q_nb.toRotationMatrix());
  }
  py::dict d;
  d["time_s"] = a.state.time_s;
  d["lat_rad"] = a.state.position.lat_rad;
  d["lon_rad"] = a.state.position.lon_rad;
  d["h_m"] = a.state.position.h_m;
  d["v_ned"] = vector3(a.state.v_n);
  d["roll_rad"] = e.roll_rad;
  d["pitch_rad"] = e.pitch_rad;
  d["yaw_rad"] = e.yaw_rad;
  d["static_end_s"] = a.static_end_s;
  d["static_samples"] = a.static_samples;
  d["levelled_roll_rad"] = a.levelled.roll_rad;
  d["levelled_pitch_rad"] = a.levelled.pitch_rad;
  d["gyro_bias_rad_s"] = vector3(a.gyro_bias_rad_s);
  d["gyro_sd_rad_s"] = vector3(a.gyro_sd_rad_s);
  d["accel_sd_m_s2"] = vector3(a.accel_sd_m_s2);
  return d;
}

// The held class `name` with one read-only property per field.
template <typename H>
void bind_held(py::module_& m, const char* name, const std::vector<const char*>& fields,
               std::size_t (*length)(const H&)) {
  py::class_<H> c(m, name);
  for (const char* f : fields) {
    const std::string key = f;
    c.def_property_readonly(f, [key](const H& h) { return py::object(h.fields[key.c_str()]); });
  }
  c.def("to_dict", [](const H& h) { return py::dict(h.fields); });
  c.def("__len__", length);
}

}  // namespace

void bind_nav(py::module_& m) {
  bind_held<HeldTag>(m, "RtklibTimeTag",
                     {"header", "tick_f", "start_gpst_s", "tick_ms", "file_pos"},
                     [](const HeldTag& h) { return h.value->tick_ms.size(); });
  bind_held<HeldSolutions>(
      m, "RtklibSolutions",
      {"gpst_s", "lat_deg", "lon_deg", "height_m", "q", "ns", "sd_neu", "sd_cross_ne_eu_un",
       "age_s", "ratio", "velocity_neu", "velocity_sd_neu", "velocity_sd_cross_ne_eu_un"},
      [](const HeldSolutions& h) { return h.value->size(); });
  bind_held<HeldImuLog>(m, "RtklibImuLog",
                        {"accel_g", "gyro_deg_s", "tick_ms", "byte_offset", "crlf_offset",
                         "dropped_first", "dropped_last"},
                        [](const HeldImuLog& h) { return h.value->tick_ms.size(); });
  bind_held<HeldImu>(m, "ImuSamples", {"time_s", "gyro_rad_s", "accel_m_s2", "seconds_per_tick"},
                     [](const HeldImu& h) { return h.value->time_s.size(); });
  bind_held<HeldGnss>(m, "GnssFixes", {"time_s", "lat_rad", "lon_rad", "h_m", "velocity_ned"},
                      [](const HeldGnss& h) { return h.value->size(); });

  m.def("read_rtklib_pos", &read_pos, py::arg("path"));
  m.def("read_rtklib_time_tag", &read_tag, py::arg("path"));
  m.def("read_rtklib_imu_csv", &read_imu_csv, py::arg("path"));
  m.def("rtklib_time_at", &time_at, py::arg("tag"), py::arg("byte_offsets").noconvert());
  m.def("imu_samples", &imu_samples, py::arg("time_s").noconvert(),
        py::arg("gyro_rad_s").noconvert(), py::arg("accel_m_s2").noconvert());
  m.def("gnss_fixes", &gnss_fixes, py::arg("time_s").noconvert(), py::arg("lat_rad").noconvert(),
        py::arg("lon_rad").noconvert(), py::arg("h_m").noconvert(),
        py::arg("velocity_ned").noconvert());
  m.def("imu_from_rtklib", &imu_from_rtklib, py::arg("imu_log"), py::arg("tag"), py::arg("delay_s"),
        py::arg("C_bi").noconvert());
  m.def("gnss_from_rtklib", &gnss_from_rtklib, py::arg("solutions"), py::arg("max_q"),
        py::arg("rate_hz"));
  m.def("align_static_then_course", &align, py::arg("imu"), py::arg("gnss"),
        py::arg("static_speed_m_s"), py::arg("moving_speed_m_s"),
        py::arg("lever_arm_b").noconvert());
}

}  // namespace latent::python
