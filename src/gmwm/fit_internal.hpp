#pragma once
// gmwm::fit in two stages (internal), so that model selection and the pooled fit compute a
// series' wavelet variance and screening once and fit many models to it.
#include <string>

#include "latent/core/series.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/process/model.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace latent::gmwm::detail {

// A series checked (finite, not constant) and reduced to what every fit of it needs.
struct PreparedSeries {
  variance::WaveletVariance wv;
  double drift_sign = 1.0;  // sign of the least-squares slope: a drift's sign (MATHS 9)
  std::string unit;
  double wv_seconds = 0.0;  // time spent on the WV
};

// The user's model with a fit's rate and constraints (opt.imu_constraints: AR1/MA1 in (0, 1)).
process::Model user_model(const process::Model& model, double rate_hz, const Options& opt);

// Throws InvalidArgument for what gmwm::fit(SeriesView) refuses (rate, length, NaN, constant).
PreparedSeries prepare_series(const SeriesView& x, const Options& opt);

// gmwm::fit on a prepared series (opt's WV settings must be those it was prepared with).
Fit fit_prepared(const PreparedSeries& s, const process::Model& model, const Options& opt);

}  // namespace latent::gmwm::detail
