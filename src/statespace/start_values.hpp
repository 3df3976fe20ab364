#pragma once
// Rough deterministic starting values for the likelihood-based estimators (internal).
#include <span>

#include "latent/process/model.hpp"

namespace latent::statespace::detail {

struct SeriesMoments {
  double var_y = 1.0;     // variance of y after removing the least-squares slope through 0
  double var_diff = 1.0;  // variance of the first differences
  double slope = 0.0;     // least-squares slope through the origin against t = 1..N
  double sum_t2 = 1.0;    // Σ t² over observed samples
};

SeriesMoments moments(std::span<const double> y);

// Returns `model` with values: its own if it has them, else guesses from the moments.
process::Model with_start_values(const process::Model& model, const SeriesMoments& m);

}  // namespace latent::statespace::detail
