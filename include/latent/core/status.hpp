#pragma once
// Algorithmic outcomes (never exceptions): every Result carries one.
#include <string_view>

namespace latent {

enum class Status {
  ok,                     // converged / computed as asked
  not_converged,          // iteration limit reached before the tolerance
  at_bound,               // estimate on (or numerically at) the boundary of the parameter space
  not_positive_definite,  // a covariance lost definiteness
  too_few_samples,        // not enough data for what was asked (e.g. a scale)
  numerical_failure,      // NaN/Inf produced along the way
  weakly_identified,      // some parameters are not identified at this sample size (the message
                          // names them); the others' intervals are profile intervals
};

constexpr std::string_view to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::not_converged:
      return "not_converged";
    case Status::at_bound:
      return "at_bound";
    case Status::not_positive_definite:
      return "not_positive_definite";
    case Status::too_few_samples:
      return "too_few_samples";
    case Status::numerical_failure:
      return "numerical_failure";
    case Status::weakly_identified:
      return "weakly_identified";
  }
  return "unknown";
}

}  // namespace latent
