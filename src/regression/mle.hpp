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
  double m2ll = 0.0;                // −2 log L at the maximum
  int iterations = 0, evaluations = 0;
};

// Maximises the likelihood of the observed days over β (GLS) and the noise, from `start` (values
// set, rate 1 per grid step, every component stationary: regress() checks it).
MleFit fit_mle(const Design& d, const process::Model& start, double alpha);

}  // namespace latent::regression::detail
