#pragma once
// KF self-tuning (issue 13, the seed's second calibration approach; docs/navigation.md "nav tune"):
// the sensor-error models of the navigation EKF adjusted on a training run with GNSS by
// maximising the filter's innovation log-likelihood Σ_k log N(ν_k; 0, S_k) over the GNSS updates
// (the state-space module's prediction-error likelihood, through the loosely coupled EKF), by
// BFGS with central-difference gradients on the models' unconstrained parameters
// (Process::to_unconstrained: logs of variances and rates).
#include <functional>
#include <string>
#include <vector>

#include "latent/core/status.hpp"
#include "latent/nav/ins_run.hpp"

namespace latent::nav {

struct TuneOptions {
  // Lever arm, initial σ, GNSS σ; the filter's models are the start below.
  InsRunOptions run;
  // Start: one model per sensor (shared by its three axes, per-sample values at their rate_hz),
  // e.g. WN+GM from the Allan read-offs. Either may be empty (that sensor not modelled, not tuned).
  process::Model gyro_start, accel_start;
  int max_iterations = 60;  // BFGS iterations
  // Called after each likelihood evaluation with (evaluations so far, best log-likelihood).
  std::function<void(int evaluations, double loglik)> progress;
};

struct TuneResult {
  Status status = Status::ok;  // not_converged when the iterations ran out
  std::string message;
  process::Model gyro, accel;  // the tuned models (the start's structure)
  double loglik_start = 0.0;   // innovation log-likelihood at the start
  double loglik = 0.0;         // at the tuned models
  std::size_t gnss_used = 0;   // fixes in the likelihood
  int iterations = 0;
  int evaluations = 0;  // filter runs over the training data
  double seconds = 0.0;
};

// Throws InvalidArgument when neither start model is given, a start model has no values or a
// component without a continuous form (QN), or what run_ins refuses (no GNSS fix inside the run).
TuneResult tune(const NavState& initial, const ImuSamples& imu, const std::vector<GnssFix>& gnss,
                const TuneOptions& options);

}  // namespace latent::nav
