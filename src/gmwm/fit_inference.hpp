#pragma once
// Inference part of gmwm::fit (internal): sandwich covariance, intervals, J-test, bootstrap
// intervals, and the mapping from the canonical order back to the user's.
#include <vector>

#include <Eigen/Core>

#include "degeneracy.hpp"
#include "latent/gmwm/fit.hpp"

namespace latent::gmwm::detail {

struct InferenceInput {
  const process::Model& fitted;  // canonical order, fitted values
  const process::Model& user;    // user's order (rate and constraints applied), values ignored
  const std::vector<double>& taus;
  const Eigen::VectorXd& nu_hat;
  const Eigen::MatrixXd& omega;
  const Eigen::MatrixXd& R;  // residual matrix of omega
  const variance::WaveletVariance& wv;
  const variance::WaveletVarianceOptions& wv_opt;
  int first;
  int last;
  const Options& opt;
  const std::vector<Absorbed>& absorbed;  // degenerate GMs merged into another component (fitted's
                                          // component indices)
};

void infer(const InferenceInput& in, Fit& out);

}  // namespace latent::gmwm::detail
