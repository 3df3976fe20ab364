#pragma once
// The JSON of one Allan-slope estimate, as `allan --slopes` and `imu` write it.
#include <nlohmann/json.hpp>

#include "latent/calibrate/allan_slope.hpp"

namespace latent::cli {

nlohmann::json slope_json(const calibrate::SlopeEstimate& e);

}  // namespace latent::cli
