#pragma once
// Optimism of a GMWM fit (MATHS 4.6) and the linearised resampling of the equivalence check
// (internal, used by select()).
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"

namespace latent::gmwm::detail {

// H = ∂ν(θ̂)/∂ν̂ (L × L) of the fit `m` (at its minimum of ‖ν̂ − ν(θ)‖²_Ω) over the parameters
// `free` (indices into m's parameter vector), by the implicit-function theorem on the optimiser's
// unconstrained scale u: H = A (AᵀΩA + D)⁻¹ AᵀΩ, A = ∂ν/∂uᵀ, D_kl = Σ_j ∂²ν_j/∂u_k∂u_l [Ω(ν − ν̂)]_j
// (second derivatives by central differences of the analytic A). H does not depend on the scale u
// at a minimum. Where AᵀΩA + D is not positive definite (not at a minimum in the free
// parameters) the Gauss–Newton AᵀΩA replaces it (`curvature` false), pseudo-inverted if singular.
struct HatMatrix {
  Eigen::MatrixXd H;
  bool curvature = true;
};
HatMatrix hat_matrix(const process::Model& m, std::span<const double> taus,
                     const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& omega,
                     const std::vector<Eigen::Index>& free);

// Asymptotic optimism 2 tr(Ω H V) = 2 tr(Ω Cov(ν̂, ν(θ̂))) (Cov(ν̂, Hν̂) = V Hᵀ): ≥ 0 whenever
// the matrix inverted for H is positive (semi-)definite, as hat_matrix() ensures.
double asymptotic_optimism(const Eigen::MatrixXd& H, const Eigen::MatrixXd& omega,
                           const Eigen::MatrixXd& V);

// Bootstrap optimism 2 tr(Cov(ν̂*, ν(θ̂*)) Ω) from B draws (rows) of ν̂* and ν(θ̂*).
double bootstrap_optimism(const Eigen::MatrixXd& nu_star, const Eigen::MatrixXd& fitted_star,
                          const Eigen::MatrixXd& omega);

// Draws e_b ~ N(0, V) (rows, `draws` × L) from Rng::derive(seed, stream, b); V's square root by
// Cholesky, or by a symmetric eigen-decomposition with negative eigenvalues clamped at 0.
Eigen::MatrixXd gaussian_draws(const Eigen::MatrixXd& V, int draws, std::uint64_t seed,
                               std::uint64_t stream);

// The objective of a fit with residual r = ν̂ − ν(θ̂) and hat matrix H, linearised, under each
// perturbation e_b of ν̂ (rows of E): (r + (I − H)e_b)ᵀ Ω (r + (I − H)e_b).
Eigen::VectorXd linearised_objectives(const Eigen::VectorXd& r, const Eigen::MatrixXd& H,
                                      const Eigen::MatrixXd& omega, const Eigen::MatrixXd& E);

}  // namespace latent::gmwm::detail
