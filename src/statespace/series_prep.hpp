#pragma once
// Screening and mean handling shared by the likelihood estimators (fit_mle, fit_em), internal.
#include <string>
#include <vector>

#include "latent/core/series.hpp"
#include "latent/process/model.hpp"

namespace latent::statespace::detail {

struct PreparedSeries {
  std::vector<double> y;  // the series minus `mean` (NaN = missing kept)
  double mean = 0.0;      // subtracted sample mean of the observed values (0 if not removed)
  bool mean_removed = false;
  std::string note;  // for the Result's message
};

// screen_series (finite or NaN, ≥ 3 observed, not constant, |y| ≤ kMaxAbsSample), then removes
// the sample mean when no component of `model` carries a level (RW, RC: their state absorbs a
// constant; DR: its line through the origin would be biased by removing the mean).
PreparedSeries prepare_series(const SeriesView& series, const process::Model& model,
                              const char* who);

}  // namespace latent::statespace::detail
