#pragma once
// Exact discretisation of a continuous linear model (MATHS 5.2): Φ = e^{FΔt} and the Van Loan
// Q_k = ∫_0^Δt e^{Fs} G Qc Gᵀ e^{Fᵀs} ds. Taylor approximations only when asked for explicitly.
#include <Eigen/Core>

#include "latent/statespace/linear_model.hpp"

namespace latent::statespace {

enum class DiscretisationMethod {
  van_loan,  // exact: matrix exponential (Padé, scaling and squaring) + Van Loan (default)
  taylor,    // truncated series of order `taylor_order` for Φ and for Q (approximation)
};

struct DiscretisationOptions {
  DiscretisationMethod method = DiscretisationMethod::van_loan;  // exact unless asked otherwise
  int taylor_order = 1;  // order k of the Taylor option (1: Φ ≈ I + FΔt, Q ≈ G Qc Gᵀ Δt)
};

struct Discretised {
  Eigen::MatrixXd Phi;  // n×n
  Eigen::MatrixXd Q;    // n×n Cov of the accumulated noise over Δt (symmetric)
  Eigen::MatrixXd B;    // n×p input gain ∫_0^Δt e^{Fs} ds L (empty if L empty)
};

// Throws InvalidArgument for non-square F, mismatched G/Qc/L, dt ≤ 0 / non-finite, or a Qc that is
// not symmetric positive semi-definite (covariance_check.hpp).
Discretised discretise(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G,
                       const Eigen::MatrixXd& Qc, double dt,
                       const DiscretisationOptions& options = {}, const Eigen::MatrixXd& L = {});

// The discrete model at step dt (time-varying systems are re-discretised at t0 + k·dt).
DiscreteModel discretise(const ContinuousModel& model, double dt,
                         const DiscretisationOptions& options = {}, double t0 = 0.0);

}  // namespace latent::statespace
