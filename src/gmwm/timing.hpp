#pragma once
// Wall-clock timing of the estimators' stages (internal).
#include <chrono>

namespace latent::gmwm::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace latent::gmwm::detail
