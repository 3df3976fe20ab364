#pragma once
// The Monte Carlo of the validation protocol (issue 13, MATHS 6): reference trajectory → emulated
// IMU → sensor errors simulated from a truth model → GNSS with noise and outages → closed-loop EKF
// with the filter model under test → errors against the truth, against the filter's σ.
// Runs are independent and parallel (OpenMP); run r draws from Rng(seed, r) only, and statistics
// are summed in run order, so the result is the same for any thread count.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/nav/emulate.hpp"
#include "latent/nav/loosely_coupled_ekf.hpp"

namespace latent::nav {

struct MonteCarloOptions {
  // Truth sensor-error models per axis (3 each, with values, per-sample at their rate_hz; units
  // rad/s and m/s²); empty = that sensor is perfect.
  std::vector<process::Model> truth_gyro_models;
  std::vector<process::Model> truth_accel_models;
  // Real sensor noise instead of (or on top of) the truth models: a static recording at the IMU
  // rate, six columns gyro x, y, z [rad/s] and accel x, y, z [m/s²]. Each run adds a window at a
  // random start (from its own stream), each column's window mean removed (the course protocol).
  // Empty = none; otherwise six columns of equal length ≥ the run's sample count.
  std::vector<std::vector<double>> noise_recording;
  // The filter under test (its models, P0, lever arm; the lever arm also places the simulated
  // antenna).
  LooselyCoupledOptions filter;
  int runs = 200;
  double gnss_rate_hz = 1.0;   // fixes at t₀ + k/rate, on IMU epochs
  double gnss_sigma_m = 0.02;  // 1σ per NED component; the same σ in the filter
  // GNSS outages [start, end] in the trajectory's time [s]: no fix with start ≤ t ≤ end.
  std::vector<std::pair<double, double>> outages;
  std::uint64_t seed = 1;
  // Initial navigation errors drawn from the filter's P0 (else the filter starts on the truth).
  bool draw_initial_errors = true;
  double report_every_s = 1.0;  // statistics at epochs t₀ + k·report_every_s (on IMU epochs)
  int threads = 0;              // 0 = OpenMP's default
  // Called after each run with (runs done, runs), from one thread at a time; may be empty.
  std::function<void(int done, int total)> progress;
};

struct MonteCarloEpoch {
  double time_s = 0.0;
  bool in_outage = false;
  double anees = 0.0;  // average over runs of the NEES of δr, δv, ψ (9 dof)
  Eigen::Vector3d rms_position_m = Eigen::Vector3d::Zero();         // over runs, per NED axis
  Eigen::Vector3d rms_velocity_m_s = Eigen::Vector3d::Zero();       // over runs, per NED axis
  Eigen::Vector3d rms_attitude_rad = Eigen::Vector3d::Zero();       // over runs, ψ per axis
  Eigen::Vector3d mean_sigma_position_m = Eigen::Vector3d::Zero();  // filter's σ, run average
  // Fraction of (run, axis) pairs whose error is inside the filter's 95 % interval (±1.96σ).
  double coverage_position = 0.0, coverage_velocity = 0.0, coverage_attitude = 0.0;
};

struct OutageDrift {
  double start_s = 0.0, end_s = 0.0;
  double rms_horizontal_m = 0.0;         // over runs, at the last epoch before the first fix after
  double mean_sigma_horizontal_m = 0.0;  // the filter's √(σ_N² + σ_E²) there, run average
};

struct MonteCarloResult {
  Status status = Status::ok;  // not_positive_definite if some run's update failed
  std::string message;
  int runs = 0;
  std::vector<MonteCarloEpoch> epochs;
  // Two-sided 95 % band of ANEES under the model: χ²(9·runs) quantiles / runs (Bar-Shalom).
  double anees_band_lo = 0.0, anees_band_hi = 0.0;
  double fraction_inside = 0.0;         // of the epochs after t₀
  double fraction_inside_outage = 0.0;  // of the epochs inside outages (0 if none)
  // 95 % binomial band of a coverage fraction from runs·3 trials: 0.95 ± 1.96√(0.95·0.05/(3·runs))
  // (the three axes are treated as independent).
  double coverage_band_lo = 0.0, coverage_band_hi = 0.0;
  std::vector<OutageDrift> outages;
  double seconds = 0.0;
};

// Throws InvalidArgument for bad options (runs < 1, rates or σ not finite > 0, an outage outside
// the trajectory or with end < start, model counts other than 0 or 3, models without values).
MonteCarloResult monte_carlo(const Trajectory& trajectory, const EmulateOptions& imu,
                             const MonteCarloOptions& options);

// Several filters on the same realisations (the seed's comparison, `nav mc --compare`): per run,
// the sensor errors, the initial errors and the GNSS noise are drawn once (exactly as
// monte_carlo() draws them, so filter k's result equals monte_carlo() with options.filter =
// filters[k]) and every filter runs on them. The filters differ in their sensor-error models
// only: their initial σ and lever arm must equal filters[0]'s (InvalidArgument otherwise);
// options.filter is ignored.
struct FilterUnderTest {
  std::string name;
  LooselyCoupledOptions options;
};
std::vector<MonteCarloResult> monte_carlo_compare(const Trajectory& trajectory,
                                                  const EmulateOptions& imu,
                                                  const MonteCarloOptions& options,
                                                  const std::vector<FilterUnderTest>& filters);

}  // namespace latent::nav
