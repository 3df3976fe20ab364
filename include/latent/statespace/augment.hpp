#pragma once
// Augmentation of a base continuous model with sensor-error states built from latent process
// models (MATHS 1.3, 5.5): the error of input channel c enters the base dynamics through column c
// of G. Per component of the channel's model: WN becomes driving noise of PSD σ²/f on that column;
// RW, GM (AR1 via its GM form), DR and RC become states (their continuous_block()) whose output
// feeds the column. Discretising the result (discretise()) gives each state the exact Φ and Q at
// the filter's step.
//
// The seed's 1-D accelerometer with a bias and an AR1 is one line:
//   augment(base, {{process::Model::parse("RC(1e-4)+GM(beta=0.0167,sigma2_gm=4e-6)"), 0}})
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"
#include "latent/statespace/linear_model.hpp"

namespace latent::statespace {

struct SensorError {
  process::Model model;    // with values, per-sample parameters at model.rate_hz()
  Eigen::Index input = 0;  // column of the base G through which this error enters
};

struct Augmented {
  ContinuousModel model;                     // base states first, then the error states
  std::vector<Eigen::Index> channel_offset;  // first augmented state of each SensorError
  std::vector<Eigen::Index> channel_states;  // number of augmented states of each SensorError
};

// Throws InvalidArgument if an input column is out of range, a model has no values, or a
// component has no continuous form (QN, MA1, ...).
Augmented augment(const ContinuousModel& base, const std::vector<SensorError>& errors);

}  // namespace latent::statespace
