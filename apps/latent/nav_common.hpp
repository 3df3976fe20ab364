#pragma once
// Flags shared by the `latent nav` verbs.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/nav/loosely_coupled_ekf.hpp"
#include "latent/nav/trajectory.hpp"
#include "latent/process/model.hpp"

namespace latent::cli {

// "a,b,c" → three finite numbers, or UsageError (exit 1) naming the flag and `expected`.
Eigen::Vector3d three_numbers(const std::string& flag, const std::string& text,
                              const std::string& expected);
// --origin "lat,lon,h" [deg, deg, m] → geodetic; UsageError (exit 1) naming the flag when it is
// not three finite numbers with |lat| < 90 and |lon| ≤ 360. Empty → the reader's default.
nav::Geodetic parse_origin(const std::string& text);
nav::TrajectoryReadOptions trajectory_read_options(const std::string& origin);
// The filter's initial state: the trajectory's first epoch, velocity from its interpolant (as
// nav emulate starts).
nav::NavState initial_state(const nav::Trajectory& trajectory);
// --initial-sigma "position,velocity,attitude" [m, m/s, deg] into the filter's P0 (UsageError).
void set_initial_sigma(nav::LooselyCoupledOptions& filter, const std::string& text);
// A sensor's error model from text or @FILE: one model for the three axes, or three (x, y, z in
// file order), every parameter with a value, per-sample at `rate_hz`. Empty arg → none.
// InvalidArgument (exit 2) for another count ("a model file for the wrong number of axes").
std::vector<process::Model> axis_models(const std::string& flag, const std::string& arg,
                                        double rate_hz);

// Both sensors' models from one flag (`--filter-model`, `--truth-model`, `--compare`): a model
// directory as `latent imu -o DIR` writes it (gyro_models.txt and/or accel_models.txt; the rate of
// their per-sample parameters from its summary.json's rate_hz, else `default_rate_hz`), or
// "GYRO_FILE,ACCEL_FILE" (model files as @FILE takes them, at `default_rate_hz`).
// IoError when a path does not exist; InvalidArgument when a directory holds neither file.
struct SensorModels {
  std::string name;  // the directory's (or gyro file's) name without its path
  std::vector<process::Model> gyro, accel;
  double rate_hz = 0.0;
};
SensorModels sensor_models(const std::string& flag, const std::string& spec,
                           double default_rate_hz);
// The files sensor_models() will read for `spec` (for the output-is-an-input check).
std::vector<std::string> sensor_model_files(const std::string& spec);

}  // namespace latent::cli
