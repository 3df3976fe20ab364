#include "latent/core/summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace latent {

SummaryStatistics summary_statistics(std::span<const double> x) {
  SummaryStatistics s;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  double largest = 0;
  for (const double v : x) {
    if (!std::isfinite(v)) {
      ++s.non_finite;
      continue;
    }
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
    largest = std::max(largest, std::abs(v));
  }
  int e = 0;
  if (largest > 0) std::frexp(largest, &e);  // largest = f·2^e, f ∈ [0.5, 1)
  double n = 0, mean = 0, m2 = 0;
  for (const double v : x) {
    if (!std::isfinite(v)) continue;
    const double u = std::ldexp(v, -e);  // |u| < 1, exact unless v is subnormal after scaling
    n += 1;
    const double d = u - mean;
    mean += d / n;
    m2 += d * (u - mean);
  }
  s.count = static_cast<std::size_t>(n);
  s.mean = std::ldexp(mean, e);
  s.sd = n > 1 ? std::ldexp(std::sqrt(m2 / (n - 1)), e) : 0.0;
  return s;
}

}  // namespace latent
