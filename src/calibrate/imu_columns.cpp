#include "latent/calibrate/imu_columns.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

#include <fmt/core.h>

#include "latent/core/error.hpp"
#include "latent/core/units.hpp"

namespace latent::calibrate {
namespace {

// Prefixes after lower-casing and dropping separators; the axis letter follows.
constexpr std::array<std::string_view, 8> kGyroPrefixes = {
    "gyroscope", "gyro", "gyr", "angularvelocity", "angularrate", "omega", "w", "g"};
constexpr std::array<std::string_view, 8> kAccelPrefixes = {
    "accelerometer", "accel",         "acc", "linearacceleration",
    "acceleration",  "specificforce", "a",   "f"};

std::string normalised(std::string_view name) {
  std::string s;
  for (char c : name) {
    if (c == '_' || c == '.' || c == '-' || c == ' ') continue;
    s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

std::string compact_unit(std::string_view unit) {
  std::string u;
  for (char c : unit)
    if (c != ' ') u += c;
  return u;
}

}  // namespace

std::string_view to_string(Sensor s) { return s == Sensor::gyro ? "gyro" : "accel"; }
std::string_view si_unit(Sensor s) { return s == Sensor::gyro ? "rad/s" : "m/s²"; }
std::string_view axis_quantity(Sensor s) {
  return s == Sensor::gyro ? "angular rate" : "specific force";
}

std::optional<ImuAxis> classify_column(std::string_view name) {
  const std::string s = normalised(name);
  if (s.size() < 2) return std::nullopt;
  const char axis = s.back();
  if (axis != 'x' && axis != 'y' && axis != 'z') return std::nullopt;
  const std::string_view prefix(s.data(), s.size() - 1);
  for (auto p : kGyroPrefixes)
    if (prefix == p) return ImuAxis{Sensor::gyro, axis, 0};
  for (auto p : kAccelPrefixes)
    if (prefix == p) return ImuAxis{Sensor::accel, axis, 0};
  return std::nullopt;
}

std::vector<ImuAxis> detect_imu_axes(const std::vector<std::string>& names) {
  std::vector<ImuAxis> found;
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto a = classify_column(names[i]);
    if (!a) continue;
    a->column = i;
    for (const auto& f : found)
      if (f.sensor == a->sensor && f.axis == a->axis)
        throw InvalidArgument(fmt::format(
            "columns '{}' and '{}' both name the {} {} axis; choose with --gyro-columns / "
            "--accel-columns",
            names[f.column], names[i], to_string(a->sensor), a->axis));
    found.push_back(*a);
  }
  if (found.empty()) {
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + ("'" + names[i] + "'");
    throw InvalidArgument(
        "no gyroscope or accelerometer column among " + (list.empty() ? "no columns" : list) +
        "; expected names such as gyro_x, gx, wx, omega_x, angular_velocity_x or acc_x, accel_x, "
        "ax, f_x, linear_acceleration_x (or give --gyro-columns / --accel-columns)");
  }
  std::stable_sort(found.begin(), found.end(), [](const ImuAxis& a, const ImuAxis& b) {
    return std::pair(a.sensor, a.axis) < std::pair(b.sensor, b.axis);
  });
  return found;
}

double si_factor(std::string_view unit, Sensor sensor) {
  const std::string u = compact_unit(unit);
  using namespace units;
  if (sensor == Sensor::gyro) {
    if (u == "rad/s") return 1.0;
    if (u == "mrad/s") return 1e-3;
    if (u == "deg/s" || u == "°/s" || u == "dps") return deg_to_rad;
    if (u == "deg/h" || u == "°/h" || u == "dph" || u == "deg/hr") return deg_to_rad / 3600.0;
    if (u == "rad/h") return 1.0 / 3600.0;
    if (u == "rpm") return 2.0 * pi / 60.0;
    throw InvalidArgument(fmt::format(
        "gyro unit '{}': expected rad/s, mrad/s, deg/s (°/s, dps), deg/h (°/h, dph), rad/h or rpm",
        unit));
  }
  if (u == "m/s²" || u == "m/s^2" || u == "m/s2" || u == "m/s/s") return 1.0;
  if (u == "g") return g0;
  if (u == "mg") return 1e-3 * g0;
  if (u == "µg" || u == "ug" || u == "μg") return 1e-6 * g0;
  if (u == "mm/s²" || u == "mm/s^2" || u == "mm/s2") return 1e-3;
  if (u == "Gal" || u == "gal" || u == "cm/s²" || u == "cm/s^2" || u == "cm/s2") return 1e-2;
  if (u == "ft/s²" || u == "ft/s^2" || u == "ft/s2") return 0.3048;
  throw InvalidArgument(fmt::format(
      "accelerometer unit '{}': expected m/s² (m/s^2, m/s2), g, mg, µg (ug), mm/s², Gal (cm/s²) "
      "or ft/s²",
      unit));
}

}  // namespace latent::calibrate
