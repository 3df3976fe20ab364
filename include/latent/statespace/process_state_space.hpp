#pragma once
// State-space form of a latent process model observed directly, y_t = Σ_k X^{(k)}_t (MATHS 1.3,
// 5.4): components' discrete blocks stacked block-diagonally. AR1/GM states start from their
// stationary distribution, RW from a diffuse prior (so RW+WN is the local-level model); WN is the
// observation noise. A drift DR(ω) is the deterministic mean ω·t (t = 1..N, MATHS 1: X_t = ω t),
// with ω a parameter of the likelihood rather than a diffuse state, so that it gets an interval
// from the information matrix like every other parameter.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "latent/core/series.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/kalman_filter.hpp"

namespace latent::statespace {

struct ProcessStateSpace {
  DiscreteModel model;                     // scalar observation (H is 1×n)
  std::vector<Eigen::Index> state_offset;  // first state of component k (−1: none, WN or DR)
  std::vector<Eigen::Index> state_count;   // number of states of component k
  double drift = 0.0;                      // ω of a DR component (0 if none)
  bool has_drift = false;
};

// Throws InvalidArgument if a component has no values.
ProcessStateSpace process_state_space(const process::Model& model);

// Observations z_k = y_k − ω (k + 1) as a T×1 matrix (NaN kept as missing).
Eigen::MatrixXd detrended_observations(std::span<const double> y, double drift);

// Log-likelihood of y under `model` at its values (MATHS 5.3 prediction-error decomposition).
FilterResult process_loglik(std::span<const double> y, const process::Model& model,
                            const FilterOptions& options = {.store = false});

}  // namespace latent::statespace
