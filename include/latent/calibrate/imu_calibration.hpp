#pragma once
// The engineer's workflow over a whole static IMU recording (`latent imu`): per axis the Allan
// deviation with intervals, the IEEE 952 read-offs and Allan-slope estimates, the selection of a
// noise model among the sub-models of a maximal model (gmwm::select) with the selected fit's
// intervals; then one datasheet table for all axes in the units of datasheets, the GMWM values
// side by side with the Allan read-offs, and the Kalibr noise terms.
//
// Typical use:
//   std::vector<latent::calibrate::AxisInput> axes = ...;  // SI samples (rad/s, m/s²)
//   latent::calibrate::ImuCalibration c = latent::calibrate::calibrate_imu(axes, {});
//   for (const auto& row : c.datasheet) ...
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "latent/calibrate/allan_slope.hpp"
#include "latent/calibrate/imu_columns.hpp"
#include "latent/core/series.hpp"
#include "latent/gmwm/select.hpp"
#include "latent/io/kalibr.hpp"
#include "latent/variance/allan_variance.hpp"

namespace latent::calibrate {

// The default maximal model (docs/imu.md): quantisation of the output words (QN), angle/velocity
// random walk (WN), rate random walk (RW), a ramp from warm-up or temperature (DR), and up to three
// Gauss–Markov processes for the bias-instability region (one per decade of correlation time
// is enough to follow a flicker floor over the τ range of a static recording; docs/imu.md); 63
// candidates.
inline constexpr std::string_view kDefaultImuModel = "QN+WN+RW+DR+3*GM";

struct AxisInput {
  Series series;  // samples in SI (rad/s for a gyro, m/s² for an accelerometer), name, rate
  Sensor sensor = Sensor::gyro;
  char axis = 'x';
};

// Which columns are the IMU's axes and in which unit (`latent imu`'s --gyro-columns ... options,
// and latent.imu's keywords); the *_name fields say how the caller calls each option in messages.
struct ImuColumnOptions {
  std::vector<std::string> gyro_columns, accel_columns;  // x, y, z in order; both empty: by name
  std::string gyro_unit, accel_unit;                     // empty: each column's header unit
  std::string gyro_columns_name = "--gyro-columns", accel_columns_name = "--accel-columns";
  std::string gyro_unit_name = "--gyro-unit", accel_unit_name = "--accel-unit";
};

// The axes among the columns `names`: the named ones, or those detect_imu_axes finds. Throws
// InvalidArgument for more than three columns of a sensor or a name the file does not have (the
// message names the option and lists the file's columns), and what detect_imu_axes throws.
std::vector<ImuAxis> choose_imu_axes(const std::vector<std::string>& names,
                                     const ImuColumnOptions& o);

// The samples of one axis converted to SI, in the unit of the options or else of the column's
// header. Throws InvalidArgument (prefixed with `source`, the file) for a column without a unit
// when none is given, and for a unit si_factor does not know.
AxisInput si_axis_input(const Series& s, const ImuAxis& ax, const ImuColumnOptions& o,
                        const std::string& source);

// Progress: stage ("allan", "select"), the axis (0-based) and the fraction done of that stage.
using ImuProgress = std::function<void(std::string_view stage, std::size_t axis, double fraction)>;

struct ImuCalibrationOptions {
  process::Model maximal = process::Model::parse(kDefaultImuModel);  // one for every axis
  std::vector<process::Model> maximal_per_axis;  // overrides `maximal` when not empty (one each)
  gmwm::SelectOptions select;  // selection and final-fit settings (select.fit.alpha: intervals)
  ImuProgress progress;        // optional
};

struct Interval {
  double value = 0.0;
  double low = 0.0;  // NaN: no interval
  double high = 0.0;
};

struct AxisCalibration {
  std::string column;
  Sensor sensor = Sensor::gyro;
  char axis = 'x';
  std::string unit;               // SI unit of the samples
  variance::AllanResult allan;    // overlapping, octave τ, intervals at 1 − select.fit.alpha
  std::vector<Readoff> readoffs;  // IEEE 952 N, B, K (SI units)
  std::vector<SlopeRange> slope_ranges;  // found by auto_slope_ranges
  std::vector<SlopeEstimate> slopes;     // Allan-slope estimates on those ranges
  gmwm::Selection selection;             // selection.fit: the selected model with intervals
  // The selected model's bias instability read off its own Allan deviation the IEEE way (its
  // minimum on the octave τ grid / 0.664), with a delta-method interval (NaN when the fit has
  // none). SI unit.
  Interval model_bias_instability;
  double seconds = 0.0;  // wall-clock time of this axis
};

// One line of the datasheet table.
struct DatasheetRow {
  std::string column;
  std::string quantity;          // "angle_random_walk", "bias_instability", "rate_random_walk",
                                 // "velocity_random_walk", "acceleration_random_walk",
                                 // "correlation_time", "quantisation", "rate_ramp"
  std::string symbol;            // "N", "B", "K", "T_c", "Q", "R"
  std::string unit;              // datasheet unit ("deg/√h", "deg/h", "µg", "s", ...)
  std::optional<Interval> gmwm;  // the selected model's value and interval
  std::optional<double> allan;   // the IEEE 952 read-off
};

// The relative difference between the GMWM's and the Allan read-off's white-noise density above
// which calibrate_imu warns.
inline constexpr double kWhiteNoiseDisagreement = 0.25;

struct ImuCalibration {
  std::vector<AxisCalibration> axes;
  std::vector<DatasheetRow> datasheet;
  // Per axis whose GMWM N and Allan read-off N differ by more than kWhiteNoiseDisagreement
  // (relative): the message names the column, both values and what to do.
  std::vector<std::string> warnings;
};

// Throws InvalidArgument for no axes, non-finite samples, mismatched options, or what
// gmwm::select refuses (the message names the column).
ImuCalibration calibrate_imu(const std::vector<AxisInput>& axes,
                             const ImuCalibrationOptions& options = {});

// The white-noise density [unit/√Hz] of a fit on every τ ≥ Δt: the WN's √(σ²/f) together with every
// GM whose correlation time is below one sample interval (its spectrum is flat up to β/2π > f/2π,
// so on the Allan and wavelet scales it is white noise of density √(σ²_gm(1+φ)/((1−φ)f)), φ =
// e^{−β/f}, its long-run variance per sample over f, → √(2σ²_gm/β) for β ≪ f; a MEMS IMU's
// decimation filter makes one: ADIS16405 at 100 Hz, T_c ≈ 5 ms). Interval by the delta method on
// ln N from Cov(θ̂) (held parameters fixed). `found` false when there is neither.
struct WhiteNoise {
  bool found = false;
  double value = 0.0;
  double low = 0.0;  // NaN without interval
  double high = 0.0;
  std::vector<std::size_t>
      folded_white;  // indices of the GMs and AR1s counted as white (process::white_equivalent)
};
WhiteNoise white_noise_density(const gmwm::Fit& fit, double confidence);

// Kalibr's four terms from the calibration (the largest over the axes of a sensor, MATHS §1.4).
// Kalibr's noise density is white_noise_density(). Kalibr's bias model is a random walk: each other
// selected Gauss–Markov is folded into it by its
// driving noise (K² + Σ 2βσ²_gm, exact for lags ≪ T_c and conservative beyond), which the
// file's notes explain; a sensor without a WN gets noise density 0 with a note. nullopt when the
// calibration has no gyro or no accelerometer axis.
std::optional<io::KalibrImu> kalibr_export(const ImuCalibration& c);

}  // namespace latent::calibrate
