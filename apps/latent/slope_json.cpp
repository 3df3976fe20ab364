#include "slope_json.hpp"

#include <cmath>
#include <string>

namespace latent::cli {

nlohmann::json slope_json(const calibrate::SlopeEstimate& e) {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"term", std::string(calibrate::to_string(e.range.term))},
          {"first", e.range.first},
          {"last", e.range.last},
          {"name", e.name},
          {"symbol", e.symbol},
          {"unit", e.unit},
          {"value", e.value},
          {"ci_low", finite(e.ci_low)},
          {"ci_high", finite(e.ci_high)},
          {"axes", e.axes},
          {"points", e.points}};
}

}  // namespace latent::cli
