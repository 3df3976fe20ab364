#include "latent/statespace/consistency.hpp"

#include <cmath>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"

namespace latent::statespace {

double nees(const Eigen::VectorXd& x_true, const Eigen::VectorXd& x_hat, const Eigen::MatrixXd& P) {
  if (x_true.size() != x_hat.size() || P.rows() != x_hat.size() || P.cols() != x_hat.size())
    throw InvalidArgument(fmt::format("nees: sizes x_true {}, x_hat {}, P {}x{} do not agree",
                                      x_true.size(), x_hat.size(), P.rows(), P.cols()));
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return std::nan("");
  return llt.matrixL().solve(x_true - x_hat).squaredNorm();
}

Chi2Band average_chi2_band(int dof, int replicates, double alpha) {
  if (dof < 1) throw InvalidArgument(fmt::format("average_chi2_band: dof = {}, expected ≥ 1", dof));
  if (replicates < 1)
    throw InvalidArgument(
        fmt::format("average_chi2_band: replicates = {}, expected ≥ 1", replicates));
  if (!(alpha > 0.0 && alpha < 1.0))
    throw InvalidArgument(fmt::format("average_chi2_band: alpha = {}, expected in (0, 1)", alpha));
  const double d = static_cast<double>(dof) * replicates;
  return {chi2_quantile(alpha / 2, d) / replicates, chi2_quantile(1 - alpha / 2, d) / replicates};
}

}  // namespace latent::statespace
