#include "latent/nav/trajectory.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>

#include <fmt/format.h>

#include "cubic_spline.hpp"
#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"

namespace latent::nav {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

// The physical line number of every data row of a plain-text file, by the reader's rules (blank
// and '#' lines skipped, the first remaining line is the header). Empty for gzip or unreadable
// files: messages then name the data row instead.
std::vector<std::size_t> data_line_numbers(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<std::size_t> lines;
  if (!f) return lines;
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f &&
      static_cast<unsigned char>(text[1]) == 0x8b)
    return lines;
  std::size_t number = 0;
  bool header_seen = false;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++number;
    if (const auto c = line.find('#'); c != std::string_view::npos) line = line.substr(0, c);
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    lines.push_back(number);
  }
  return lines;
}

// Finds the column called one of `names` (the first present); its angle scale when it ends in
// _deg. Returns false when none is present.
bool find_column(const io::Table& t, std::initializer_list<const char*> names, std::size_t& index,
                 double& scale) {
  const auto all = t.names();
  for (const char* n : names) {
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i] == n) {
        index = i;
        const std::string_view sv(n);
        scale = sv.ends_with("_deg") ? deg : 1.0;
        return true;
      }
    }
  }
  return false;
}

std::string list_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Continuous angle: adds multiples of 2π so that consecutive samples differ by at most π.
void unwrap(std::vector<Euler>& a, double Euler::*angle) {
  for (std::size_t i = 1; i < a.size(); ++i)
    a[i].*angle = a[i - 1].*angle + wrap_pi(a[i].*angle - a[i - 1].*angle);
}

void check(Trajectory& tr, const std::function<std::string(std::size_t)>& where) {
  const std::size_t n = tr.size();
  if (n < min_trajectory_epochs)
    throw InvalidArgument(
        fmt::format("{}: {} epoch(s), expected at least {}", tr.source, n, min_trajectory_epochs));
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = tr.position[i];
    const auto& e = tr.attitude[i];
    for (double v : {tr.time_s[i], p.lat_rad, p.lon_rad, p.h_m, e.roll_rad, e.pitch_rad, e.yaw_rad})
      if (!std::isfinite(v))
        throw InvalidArgument(
            fmt::format("{}: {} holds a value that is not finite ({}), "
                        "expected finite numbers",
                        tr.source, where(i), v));
    if (i > 0 && !(tr.time_s[i] > tr.time_s[i - 1]))
      throw InvalidArgument(fmt::format(
          "{}: {}: time {} s does not increase (previous epoch {} s), expected strictly "
          "increasing time",
          tr.source, where(i), tr.time_s[i], tr.time_s[i - 1]));
    if (std::abs(e.pitch_rad) >= std::numbers::pi / 2 - pitch_margin_rad)
      throw InvalidArgument(fmt::format(
          "{}: {}: pitch {} rad ({}°) is at ±90° (Euler ZYX is singular there), expected "
          "|pitch| < 90° − {} rad",
          tr.source, where(i), e.pitch_rad, e.pitch_rad / deg, pitch_margin_rad));
    if (std::abs(p.lat_rad) >= std::numbers::pi / 2)
      throw InvalidArgument(fmt::format("{}: {}: latitude {} rad, expected |latitude| < 90°",
                                        tr.source, where(i), p.lat_rad));
  }
  unwrap(tr.attitude, &Euler::roll_rad);
  unwrap(tr.attitude, &Euler::yaw_rad);
}

}  // namespace

void validate_trajectory(Trajectory& trajectory) {
  if (trajectory.position.size() != trajectory.size() ||
      trajectory.attitude.size() != trajectory.size())
    throw InvalidArgument(
        fmt::format("{}: {} times, {} positions, {} attitudes, expected as many of each",
                    trajectory.source.empty() ? "trajectory" : trajectory.source, trajectory.size(),
                    trajectory.position.size(), trajectory.attitude.size()));
  if (trajectory.source.empty()) trajectory.source = "trajectory";
  check(trajectory, [](std::size_t i) { return fmt::format("epoch {}", i); });
}

Trajectory read_trajectory(const std::filesystem::path& path,
                           const TrajectoryReadOptions& options) {
  io::CsvOptions csv;
  csv.header = io::HeaderMode::present;
  csv.require_finite = true;
  const io::Table table = io::read_table(path, csv);
  Trajectory tr;
  tr.source = path.string();
  const auto names = table.names();
  std::size_t it = 0, i1 = 0, i2 = 0, i3 = 0, ir = 0, ip = 0, iy = 0;
  double st = 1, s1 = 1, s2 = 1, s3 = 1, sr = 1, sp = 1, sy = 1;
  const bool has_time = find_column(table, {"t_s", "time_s", "t", "time"}, it, st);
  const bool has_att =
      find_column(table, {"roll_rad", "roll_deg"}, ir, sr) &&
      find_column(table, {"pitch_rad", "pitch_deg"}, ip, sp) &&
      find_column(table, {"yaw_rad", "yaw_deg", "heading_rad", "heading_deg"}, iy, sy);
  const bool is_ned = find_column(table, {"x_N_m"}, i1, s1) &&
                      find_column(table, {"x_E_m"}, i2, s2) &&
                      find_column(table, {"x_D_m"}, i3, s3);
  const bool is_ell = !is_ned && find_column(table, {"lat_rad", "lat_deg"}, i1, s1) &&
                      find_column(table, {"lon_rad", "lon_deg"}, i2, s2) &&
                      find_column(table, {"alt_m", "h_m"}, i3, s3);
  if (!has_time || !has_att || !(is_ned || is_ell))
    throw InvalidArgument(fmt::format(
        "{}: columns {}; expected t_s, x_N_m, x_E_m, x_D_m, roll_rad, pitch_rad, yaw_rad (NED) or "
        "t_s, lat_rad, lon_rad, alt_m, roll_rad, pitch_rad, yaw_rad (ellipsoidal; angles may be "
        "*_deg)",
        tr.source, list_names(names)));
  if (is_ell && options.origin)
    throw InvalidArgument(fmt::format(
        "{}: an origin was given but the file is ellipsoidal (lat/lon/alt); an origin applies to "
        "NED files only",
        tr.source));
  tr.ned = is_ned;
  tr.origin = options.origin.value_or(course_origin);
  const std::size_t n = table.rows();
  const auto& T = table.columns[it].values;
  const auto& A = table.columns[i1].values;
  const auto& B = table.columns[i2].values;
  const auto& C = table.columns[i3].values;
  tr.time_s.resize(n);
  tr.position.resize(n);
  tr.attitude.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    tr.time_s[i] = T[i] * st;
    if (is_ned) {
      tr.position[i] = ned_to_geodetic(Eigen::Vector3d(A[i], B[i], C[i]), tr.origin);
    } else {
      tr.position[i] = Geodetic{A[i] * s1, B[i] * s2, C[i]};
    }
    tr.attitude[i] = Euler{table.columns[ir].values[i] * sr, table.columns[ip].values[i] * sp,
                           table.columns[iy].values[i] * sy};
  }
  const auto lines = data_line_numbers(path);
  check(tr, [&](std::size_t i) {
    if (lines.size() == n) return fmt::format("line {}", lines[i]);
    return fmt::format("data row {}", i + 1);
  });
  return tr;
}

struct TrajectoryInterpolant::Splines {
  detail::CubicSpline lat, lon, h, roll, pitch, yaw;
  double t0 = 0, t1 = 0;
};

TrajectoryInterpolant::TrajectoryInterpolant(const Trajectory& tr)
    : s_(std::make_unique<Splines>()) {
  const std::size_t n = tr.size();
  LATENT_ASSERT(n >= 2, "a validated trajectory has at least min_trajectory_epochs epochs");
  std::vector<double> lat(n), lon(n), h(n), r(n), p(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    lat[i] = tr.position[i].lat_rad;
    lon[i] = tr.position[i].lon_rad;
    h[i] = tr.position[i].h_m;
    r[i] = tr.attitude[i].roll_rad;
    p[i] = tr.attitude[i].pitch_rad;
    y[i] = tr.attitude[i].yaw_rad;
  }
  s_->lat = detail::CubicSpline(tr.time_s, std::move(lat));
  s_->lon = detail::CubicSpline(tr.time_s, std::move(lon));
  s_->h = detail::CubicSpline(tr.time_s, std::move(h));
  s_->roll = detail::CubicSpline(tr.time_s, std::move(r));
  s_->pitch = detail::CubicSpline(tr.time_s, std::move(p));
  s_->yaw = detail::CubicSpline(tr.time_s, std::move(y));
  s_->t0 = tr.time_s.front();
  s_->t1 = tr.time_s.back();
}

TrajectoryInterpolant::~TrajectoryInterpolant() = default;
TrajectoryInterpolant::TrajectoryInterpolant(TrajectoryInterpolant&&) noexcept = default;
TrajectoryInterpolant& TrajectoryInterpolant::operator=(TrajectoryInterpolant&&) noexcept = default;

double TrajectoryInterpolant::start_s() const { return s_->t0; }
double TrajectoryInterpolant::end_s() const { return s_->t1; }

Geodetic TrajectoryInterpolant::position(double t) const {
  return {s_->lat.value(t), s_->lon.value(t), s_->h.value(t)};
}

Eigen::Vector3d TrajectoryInterpolant::velocity_n(double t) const {
  const Geodetic p = position(t);
  return {(meridian_radius(p.lat_rad) + p.h_m) * s_->lat.derivative(t),
          (transverse_radius(p.lat_rad) + p.h_m) * std::cos(p.lat_rad) * s_->lon.derivative(t),
          -s_->h.derivative(t)};
}

Eigen::Vector3d TrajectoryInterpolant::position_second_derivative_m_s2(double t) const {
  const Geodetic p = position(t);
  return {
      (meridian_radius(p.lat_rad) + p.h_m) * s_->lat.second_derivative(t),
      (transverse_radius(p.lat_rad) + p.h_m) * std::cos(p.lat_rad) * s_->lon.second_derivative(t),
      -s_->h.second_derivative(t)};
}

Euler TrajectoryInterpolant::attitude(double t) const {
  return {s_->roll.value(t), s_->pitch.value(t), s_->yaw.value(t)};
}

}  // namespace latent::nav
