#pragma once
// Ceres least-squares solve of the GMWM criterion on unconstrained parameters (internal).
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"

namespace latent::gmwm::detail {

struct OptimiseResult {
  double objective = 0.0;  // rᵀr at the end, r = R (ν̂ − ν(θ))
  int iterations = 0;
  bool converged = false;
  bool usable = true;  // false if Ceres failed outright (e.g. every step infeasible)
  std::string termination;
};

// Minimises ‖R (ν̂ − ν(θ))‖² over the model's unconstrained parameters, starting at the model's
// values; on return the model holds the best values found. R is the residual matrix (Ω = RᵀR).
OptimiseResult optimise(process::Model& model, std::span<const double> taus,
                        const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R,
                        int max_iterations);
// The same with the parameters `fixed` (indices into the model's parameter vector) held at their
// values: a GM absorbed into the white noise (degeneracy.hpp), or a profiled parameter.
OptimiseResult optimise(process::Model& model, std::span<const double> taus,
                        const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R, int max_iterations,
                        const std::vector<Eigen::Index>& fixed);
// The same with upper bounds on some unconstrained parameters (index, bound on u), e.g. log β of a
// GM kept from becoming white noise in the weak-identification checks.
using UpperBounds = std::vector<std::pair<Eigen::Index, double>>;
OptimiseResult optimise(process::Model& model, std::span<const double> taus,
                        const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R, int max_iterations,
                        const std::vector<Eigen::Index>& fixed, const UpperBounds& upper);

// Largest share ω²·ν_DR(τ_j; 1) / ν̂_j of the WV that a drift component takes over the levels, and
// (w_max) the largest |ω| for which it stays ≤ ν̂ at every level. ν_DR(τ; 1) is evaluated at ω = 1,
// so the share of a collapsed drift is exact even where ω² underflows.
double drift_share(const process::Process& drift, std::span<const double> taus,
                   const Eigen::VectorXd& nu_hat, double* w_max = nullptr);

// R with RᵀR = Ω (upper Cholesky factor).
Eigen::MatrixXd residual_matrix(const Eigen::MatrixXd& omega);

}  // namespace latent::gmwm::detail
