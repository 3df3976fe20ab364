#pragma once
// Inference part of gmwm::fit (internal): sandwich covariance, intervals, J-test, bootstrap
// intervals, and the mapping from the canonical order back to the user's.
#include <functional>
#include <span>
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
  // V of ν̂ (over taus) under a model; empty: model_wv_covariance on wv (levels first..last). The
  // pooled fit stacks several replicates' levels and gives their block-diagonal V.
  std::function<Eigen::MatrixXd(const process::Model&)> covariance = {};
};

void infer(const InferenceInput& in, Fit& out);

// The J-test's minimum (MATHS 4.5): T = min_θ (ν̂ − ν(θ))ᵀ V⁻¹ (ν̂ − ν(θ)) from `fitted` (the
// parameters `held` fixed), kept at the fit's value when the re-minimisation does not improve it.
struct JTestMinimum {
  process::Model model;   // the minimiser (fitted's order)
  Eigen::MatrixXd omega;  // V⁻¹ (regularised as inverse_weights does)
  double t_min = 0.0;
  bool ok = false;  // false when V is not positive definite (no test)
};
JTestMinimum j_test_minimum(const process::Model& fitted, std::span<const double> taus,
                            const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& V,
                            const std::vector<Eigen::Index>& held, int max_iterations);

}  // namespace latent::gmwm::detail
