#pragma once
// GMWM of the noise on regression residuals, matched to their expected WV (internal).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/regress.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace latent::regression::detail {

struct NoiseFitInput {
  const Design* design = nullptr;
  Eigen::VectorXd residuals;  // on the grid, zero on missing days
  int levels = 0;
  double alpha = 0.05;
  int max_iterations = 200;
};

struct NoiseFit {
  Status status = Status::ok;
  std::string message;
  process::Model model;  // fitted values
  std::vector<Estimate> parameters;
  double objective = 0.0;
  variance::WaveletVariance wv;
  Eigen::VectorXd fitted_wv;
  Eigen::MatrixXd fitted_wv_components;
};

// Index of the parameter a process's WV is proportional to (σ², γ², Q²), or −1.
int variance_parameter(const process::Process& p);

// A parameter's unit with the series unit for ◇ and GM's 1/s as 1/day (one grid step).
std::string parameter_unit(const std::string& unit, const std::string& series_unit, double step);

// Throws InvalidArgument for a noise model regress cannot use.
void check_noise_model(const process::Model& noise);

NoiseFit fit_noise(const NoiseFitInput& in, const process::Model& noise, Timings& timings);

}  // namespace latent::regression::detail
