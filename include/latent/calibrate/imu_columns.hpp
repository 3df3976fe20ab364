#pragma once
// Which columns of a recording are gyroscope and accelerometer axes, and the factor that converts
// each to SI (rad/s, m/s²). Column names follow the spellings IMU logs use: gyro_x, gyr_x, gx,
// gyroX, wx, omega_x, angular_velocity_x; acc_x, accel_x, ax, accX, f_x, linear_acceleration_x
// (case, '_', '.', '-' and ' ' ignored).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace latent::calibrate {

enum class Sensor { gyro, accel };
std::string_view to_string(Sensor s);      // "gyro", "accel"
std::string_view si_unit(Sensor s);        // "rad/s", "m/s²"
std::string_view axis_quantity(Sensor s);  // "angular rate", "specific force"

struct ImuAxis {
  Sensor sensor = Sensor::gyro;
  char axis = 'x';     // 'x', 'y' or 'z'
  std::size_t column;  // index into the names given to detect_imu_axes
};

// The sensor and axis a column name denotes, or nothing.
std::optional<ImuAxis> classify_column(std::string_view name);

// The gyro and accelerometer columns among `names`, gyros first, each by axis x, y, z. Throws
// InvalidArgument when no name is recognised (the message lists the names and the accepted
// spellings) or when two columns claim the same sensor axis.
std::vector<ImuAxis> detect_imu_axes(const std::vector<std::string>& names);

// Multiplier that converts a sample in `unit` to SI (rad/s for a gyro, m/s² for an accelerometer).
// Gyro: rad/s, mrad/s, deg/s (°/s, dps), deg/h (°/h, dph), rad/h, rpm; accel: m/s² (m/s^2, m/s2),
// g, mg, µg (ug), mm/s², Gal (cm/s²), ft/s². Throws InvalidArgument naming the unit and the
// accepted spellings; an empty unit is refused (the caller decides on a default).
double si_factor(std::string_view unit, Sensor sensor);

}  // namespace latent::calibrate
