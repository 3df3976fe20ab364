#pragma once
// Shumway–Stoffer EM for a latent process model observed directly (MATHS 5.4): E-step by the
// Kalman filter + RTS smoother with lag-one covariances, M-step in closed form for the structured
// parameters: WN σ², RW γ², DR ω, and AR1/GM (φ, σ²) — the latter by a one-dimensional profile
// maximisation that keeps the stationary initial distribution in the expected complete-data
// log-likelihood, so every iteration increases the likelihood (exact EM, not a conditional
// approximation). Accelerated by SQUAREM (Varadhan & Roland 2008, Scand. J. Statist. 35: S3
// steplength, monotone safeguard), which plain EM needs: on the WN/AR1 ridge of DR+WN+AR1 plain EM
// had not converged after 1000 iterations at N = 1e3..1e5 (docs/examples.md, example 6).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/core/series.hpp"
#include "latent/core/status.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/kalman_filter.hpp"

namespace latent::statespace {

struct EmOptions {
  Initialisation initialisation = Initialisation::exact_diffuse;  // for RW (diffuse) states
  int max_iterations = 1000;  // outer iterations (one plain EM map, or one SQUAREM cycle)
  // Stop when the relative log-likelihood change between successive iterates,
  // |L_k − L_{k−1}| / (|L_k| + 1), is below (scale-free in N: L grows like N).
  double tolerance = 1e-10;
  bool accelerate = true;  // SQUAREM cycles (≤ 3 EM maps each) instead of single EM maps
};

struct EmResult {
  Status status = Status::ok;
  std::string message;
  process::Model model;              // with the estimates
  std::vector<std::string> names;    // parameter names, order of theta
  Eigen::VectorXd theta;             // per-sample estimates
  double loglik = 0.0;               // at theta
  std::vector<double> loglik_trace;  // log-likelihood before each M-step
  int iterations = 0;                // outer iterations
  int em_steps = 0;                  // E-steps (Kalman filter + RTS smoother passes): the cost
  int accelerated = 0;               // SQUAREM cycles whose extrapolated point was accepted
  double elapsed_s = 0.0;
  // Mean handling (docs/statespace.md): for a model without a level-carrying component (RW, RC,
  // DR) the sample mean of the observed values is removed before the likelihood and reported
  // here, in the series' unit; otherwise mean_removed is false and removed_mean 0.
  bool mean_removed = false;
  double removed_mean = 0.0;
};

// Supported codes: WN, RW, DR, AR1, GM (others throw InvalidArgument naming the code). DR needs a
// WN component (otherwise the complete-data model is degenerate). The series is screened like
// fit_mle's (finite or NaN, not constant, |sample| ≤ kMaxAbsSample) and its mean handled the same.
EmResult fit_em(const SeriesView& series, const process::Model& model,
                const EmOptions& options = {});

}  // namespace latent::statespace
