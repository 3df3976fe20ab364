#pragma once
// Closed-form GMWM for models linear in their parameters (MATHS §4.9): WN, QN, RW (and DR through
// ω², whose sign the WV cannot see). Used as a check of the iterative estimator.
#include <span>
#include <string>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/process/model.hpp"

namespace latent::gmwm {

struct ClosedFormResult {
  Status status = Status::ok;  // at_bound if a variance came out ≤ 0; not_positive_definite if
                               // HᵀΩH is singular
  std::string message;
  Eigen::VectorXd theta;  // in the model's order; DR's entry is +√(ω²)
};

// θ̂ = (HᵀΩH)⁻¹ HᵀΩ ν̂ with H_jk = ∂ν_j/∂θ_k (ω² for DR). Throws InvalidArgument if the model has a
// component other than WN/QN/RW/DR, or if sizes disagree.
ClosedFormResult closed_form_linear(const process::Model& model, std::span<const double> taus,
                                    const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& omega);

}  // namespace latent::gmwm
