#pragma once
// Shumway–Stoffer EM for a latent process model observed directly (MATHS 5.4): E-step by the
// Kalman filter + RTS smoother with lag-one covariances, M-step in closed form for the structured
// parameters: WN σ², RW γ², DR ω, and AR1/GM (φ, σ²) — the latter by a one-dimensional profile
// maximisation that keeps the stationary initial distribution in the expected complete-data
// log-likelihood, so every iteration increases the likelihood (exact EM, not a conditional
// approximation).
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
  int max_iterations = 1000;  // EM converges linearly; long series near a boundary need many
  double tolerance = 1e-6;    // stop when the log-likelihood gain of one iteration is below
};

struct EmResult {
  Status status = Status::ok;
  std::string message;
  process::Model model;              // with the estimates
  std::vector<std::string> names;    // parameter names, order of theta
  Eigen::VectorXd theta;             // per-sample estimates
  double loglik = 0.0;               // at theta
  std::vector<double> loglik_trace;  // log-likelihood before each M-step
  int iterations = 0;
  double elapsed_s = 0.0;
};

// Supported codes: WN, RW, DR, AR1, GM (others throw InvalidArgument naming the code). DR needs a
// WN component (otherwise the complete-data model is degenerate).
EmResult fit_em(const SeriesView& series, const process::Model& model,
                const EmOptions& options = {});

}  // namespace latent::statespace
