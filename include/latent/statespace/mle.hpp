#pragma once
// Maximum-likelihood estimation of a latent process model observed directly (MATHS 5.4): the
// Kalman-filter likelihood of process_state_space() maximised over the unconstrained transforms
// (Process::to_unconstrained) by BFGS with central-difference gradients; intervals from the
// observed information (numerical Hessian), computed on the unconstrained scale and mapped back.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/core/series.hpp"
#include "latent/core/status.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/kalman_filter.hpp"

namespace latent::statespace {

struct MleOptions {
  // Diffuse states (RW) enter the likelihood this way; exact diffuse by default (statsmodels'
  // `UnobservedComponents` default too).
  Initialisation initialisation = Initialisation::exact_diffuse;
  double kappa = 1e6;              // κ of the approximate diffuse prior (if chosen)
  int max_iterations = 500;        // BFGS iterations
  double tolerance = 1e-10;        // stop when the expected remaining log-likelihood gain is below
  double confidence = 0.95;        // two-sided level of the intervals
  bool compute_covariance = true;  // numerical Hessian at the optimum (2p² likelihood passes)
  // Start: the model's values when it has them, otherwise rough moment-based guesses.
};

struct MleResult {
  Status status = Status::ok;
  std::string message;
  process::Model model;            // with the estimates (model.to_string() for --model-out)
  std::vector<std::string> names;  // parameter names, order of theta
  Eigen::VectorXd theta;           // per-sample estimates (model.values())
  Eigen::MatrixXd covariance;      // Cov(θ̂) by the delta method (NaN if not available)
  Eigen::VectorXd lower, upper;  // `confidence` intervals, mapped back from the unconstrained scale
  std::vector<bool> at_bound;    // estimate at (numerically) the edge of its domain
  double loglik = 0.0;
  int iterations = 0;
  int evaluations = 0;  // likelihood passes
  double elapsed_s = 0.0;
  int observations = 0;  // observations in the likelihood
  // Mean handling (docs/statespace.md): for a model without a level-carrying component (RW, RC,
  // DR) the sample mean of the observed values is removed before the likelihood and reported
  // here, in the series' unit; otherwise mean_removed is false and removed_mean 0.
  bool mean_removed = false;
  double removed_mean = 0.0;
};

// Throws InvalidArgument for an empty/short series, non-finite samples other than NaN (missing),
// a constant series, |sample| > kMaxAbsSample (core/screen.hpp), an empty model or one that is not
// identifiable.
MleResult fit_mle(const SeriesView& series, const process::Model& model,
                  const MleOptions& options = {});

}  // namespace latent::statespace
