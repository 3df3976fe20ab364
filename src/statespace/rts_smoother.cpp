#include "latent/statespace/rts_smoother.hpp"

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "latent/core/error.hpp"

namespace latent::statespace {

SmootherResult rts_smoother(const FilterResult& f) {
  const std::size_t T = f.x_filt.size();
  if (T == 0 || f.x_pred.size() != T || f.P_pred.size() != T || f.P_filt.size() != T ||
      f.Phi.empty())
    throw InvalidArgument(
        "rts_smoother: filtered has no stored steps; run kalman_filter with options.store = true");
  SmootherResult s;
  s.x.resize(T);
  s.P.resize(T);
  s.P_lag.resize(T - 1);
  s.x[T - 1] = f.x_filt[T - 1];
  s.P[T - 1] = f.P_filt[T - 1];
  for (std::size_t k = T - 1; k-- > 0;) {
    const Eigen::MatrixXd& Phi = f.Phi.size() == 1 ? f.Phi[0] : f.Phi[k];
    const Eigen::MatrixXd& Pp = f.P_pred[k + 1];
    const Eigen::MatrixXd rhs = Phi * f.P_filt[k];  // P⁻_{k+1} Cᵀ = Φ P⁺_k
    Eigen::MatrixXd Ct;
    Eigen::LDLT<Eigen::MatrixXd> ldlt(Pp);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() &&
        (ldlt.vectorD().array() > 1e-300).all()) {
      Ct = ldlt.solve(rhs);
    } else {
      Ct = Pp.completeOrthogonalDecomposition().pseudoInverse() * rhs;
    }
    const Eigen::MatrixXd C = Ct.transpose();
    s.x[k] = f.x_filt[k] + C * (s.x[k + 1] - f.x_pred[k + 1]);
    s.P[k] = f.P_filt[k] + C * (s.P[k + 1] - Pp) * Ct;
    s.P[k] = 0.5 * (s.P[k] + s.P[k].transpose()).eval();
    s.P_lag[k] = s.P[k + 1] * Ct;
    if (!s.x[k].allFinite() || !s.P[k].allFinite()) {
      s.status = Status::numerical_failure;
      s.message = fmt::format("non-finite smoothed state or covariance at step {}", k);
      return s;
    }
  }
  return s;
}

}  // namespace latent::statespace
