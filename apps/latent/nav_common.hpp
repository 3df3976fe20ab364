#pragma once
// Flags shared by the `latent nav` verbs.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"

namespace latent::cli {

// "a,b,c" → three finite numbers, or UsageError (exit 1) naming the flag and `expected`.
Eigen::Vector3d three_numbers(const std::string& flag, const std::string& text,
                              const std::string& expected);
// A sensor's error model from text or @FILE: one model for the three axes, or three (x, y, z in
// file order), every parameter with a value, per-sample at `rate_hz`. Empty arg → none.
// InvalidArgument (exit 2) for another count ("a model file for the wrong number of axes").
std::vector<process::Model> axis_models(const std::string& flag, const std::string& arg,
                                        double rate_hz);

}  // namespace latent::cli
