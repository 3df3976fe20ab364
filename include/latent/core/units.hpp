#pragma once
// Physical constants and unit helpers.
#include <numbers>

namespace latent::units {

inline constexpr double pi = std::numbers::pi;
inline constexpr double deg_to_rad = pi / 180.0;
inline constexpr double rad_to_deg = 180.0 / pi;
inline constexpr double g0 = 9.80665;  // standard gravity [m/s²]
inline constexpr double seconds_per_hour = 3600.0;

}  // namespace latent::units
