#include "latent/gmwm/inference.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace latent::gmwm {

SandwichResult sandwich_covariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& omega,
                                   const Eigen::MatrixXd& V) {
  SandwichResult out;
  const Eigen::MatrixXd H = A.transpose() * omega * A;  // AᵀΩA
  Eigen::LDLT<Eigen::MatrixXd> ldlt(0.5 * (H + H.transpose()));
  const Eigen::Index p = A.cols();
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      (ldlt.vectorD().array() <= 1e-14 * ldlt.vectorD().cwiseAbs().maxCoeff()).any()) {
    out.status = Status::not_positive_definite;
    out.covariance = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
    return out;
  }
  // MATHS 4.4: B = (AᵀΩA)⁻¹ AᵀΩ, Var = B V Bᵀ (solve, never invert).
  const Eigen::MatrixXd B = ldlt.solve(A.transpose() * omega);
  Eigen::MatrixXd C = B * V * B.transpose();
  C = 0.5 * (C + C.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C, Eigen::EigenvaluesOnly);
  if (es.eigenvalues().minCoeff() < -1e-12 * std::abs(es.eigenvalues().maxCoeff())) {
    out.status = Status::not_positive_definite;
  }
  out.covariance = C;
  return out;
}

}  // namespace latent::gmwm
