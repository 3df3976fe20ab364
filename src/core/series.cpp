#include "latent/core/series.hpp"

#include <cmath>
#include <string>

#include "latent/core/error.hpp"

namespace latent {

void require_valid_rate(double rate_hz, std::string_view what) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw InvalidArgument(std::string(what) + " = " + std::to_string(rate_hz) +
                          ": expected a finite sampling rate > 0 Hz");
  }
}

void require_finite(std::span<const double> s, std::string_view what) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i])) {
      throw InvalidArgument(std::string(what) + ": sample " + std::to_string(i) + " is " +
                            (std::isnan(s[i]) ? "NaN" : (s[i] > 0 ? "+Inf" : "-Inf")) +
                            ": expected finite values (remove or fill gaps first)");
    }
  }
}

}  // namespace latent
