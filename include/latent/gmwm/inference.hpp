#pragma once
// Asymptotic inference for GMWM (MATHS §4.4).
#include <Eigen/Core>

#include "latent/core/status.hpp"

namespace latent::gmwm {

struct SandwichResult {
  Eigen::MatrixXd covariance;  // p × p
  Status status = Status::ok;  // not_positive_definite if AᵀΩA is singular or the result is not PSD
};

// Var(θ̂) ≈ (AᵀΩA)⁻¹ AᵀΩ V ΩA (AᵀΩA)⁻¹ (MATHS §4.4); A is J × p, Ω and V are J × J.
// Equals (AᵀV⁻¹A)⁻¹ when Ω = V⁻¹.
SandwichResult sandwich_covariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& omega,
                                   const Eigen::MatrixXd& V);

}  // namespace latent::gmwm
