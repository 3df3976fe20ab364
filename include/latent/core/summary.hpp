#pragma once
// Descriptive statistics of a column (latent info), computed without overflow.
#include <cstddef>
#include <span>

namespace latent {

struct SummaryStatistics {
  std::size_t count = 0;        // finite values
  std::size_t non_finite = 0;   // NaN and ±inf (skipped)
  double mean = 0.0;            // of the finite values (0 when none)
  double sd = 0.0;              // sample SD (n − 1), 0 for fewer than 2 finite values
  double min = 0.0, max = 0.0;  // of the finite values (±inf when none)
};

// Welford's recursion on the values scaled by an exact power of two so that |v| ≤ 1: differences
// and squares of values near DBL_MAX cannot overflow, and the scaling loses no digit. The SD is
// +inf only when the true SD exceeds DBL_MAX.
SummaryStatistics summary_statistics(std::span<const double> x);

}  // namespace latent
