#pragma once
// The exact Gaussian likelihood baseline of regress() (Method::mle), internal; see mle.cpp.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/regress.hpp"

namespace latent::regression::detail {

struct MleFit {
  Status status = Status::ok;
  std::string message;
  process::Model model;  // fitted noise
  std::vector<Estimate> parameters;
  Eigen::VectorXd beta;
  Eigen::MatrixXd beta_covariance;  // (XᵀΣ̂⁻¹X)⁻¹
  // With non-stationary noise the likelihood is that of the contrasts, in which the intercept
  // cancels: its column (else −1); beta and beta_covariance are NaN there.
  Eigen::Index intercept_column = -1;
  double m2ll = 0.0;  // −2 log L at the maximum
  int iterations = 0, evaluations = 0;
};

// Maximises the likelihood of the observed days over β (GLS) and the noise, from `start` (values
// set, rate 1 per grid step). With a non-stationary component (FL, RW) it is the likelihood of the
// contrasts y_i − y_0, which needs the design's intercept (see intercept_column).
MleFit fit_mle(const Design& d, const process::Model& start, double alpha);

// −2 log L of the observed days (of their contrasts with FL or RW) at the noise `m` (values set,
// rate 1 per grid step), β at its GLS estimate: what fit_mle minimises over the noise. +∞ where the
// covariance is not positive definite.
double mle_m2ll(const Design& d, const process::Model& m);

}  // namespace latent::regression::detail
