#pragma once
// Filter consistency (MATHS 5.3): NEES when the truth is known, NIS from the innovations, and the
// two-sided χ² band of their averages over R Monte Carlo runs (Bar-Shalom et al. 2001, §5.4).
#include <Eigen/Core>

namespace latent::statespace {

// (x − x̂)ᵀ P⁻¹ (x − x̂) by a Cholesky solve; NaN if P is not positive definite.
double nees(const Eigen::VectorXd& x_true, const Eigen::VectorXd& x_hat, const Eigen::MatrixXd& P);

struct Chi2Band {
  double lower = 0.0;  // χ²_{dof·R}(α/2) / R
  double upper = 0.0;  // χ²_{dof·R}(1 − α/2) / R
};

// Band for the average of R independent χ²_dof statistics at two-sided level 1 − α.
Chi2Band average_chi2_band(int dof, int replicates, double alpha = 0.05);

}  // namespace latent::statespace
