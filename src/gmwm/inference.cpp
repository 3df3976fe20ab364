#include "latent/gmwm/inference.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace latent::gmwm {

SandwichResult sandwich_covariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& omega,
                                   const Eigen::MatrixXd& V) {
  SandwichResult out;
  const Eigen::Index p = A.cols();
  const Eigen::MatrixXd H0 = A.transpose() * omega * A;  // AᵀΩA
  // Parameters differ by many decades (QN ~ 1, DR ~ 1e-5): judge definiteness on the
  // Jacobi-scaled matrix S H S, S = diag(H)^{-1/2}, which is scale-free.
  Eigen::VectorXd sc(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    sc(i) = H0(i, i) > 0 && std::isfinite(H0(i, i)) ? 1 / std::sqrt(H0(i, i)) : 0.0;
  }
  const Eigen::MatrixXd Hs = sc.asDiagonal() * (0.5 * (H0 + H0.transpose())) * sc.asDiagonal();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Hs);
  if ((sc.array() == 0).any() || ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      (ldlt.vectorD().array() <= 1e-12).any()) {
    out.status = Status::not_positive_definite;
    out.covariance = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
    return out;
  }
  // MATHS 4.4: B = (AᵀΩA)⁻¹ AᵀΩ = S (SHS)⁻¹ S AᵀΩ, Var = B V Bᵀ (solve, never invert).
  const Eigen::MatrixXd B = sc.asDiagonal() * ldlt.solve(sc.asDiagonal() * A.transpose() * omega);
  Eigen::MatrixXd C = B * V * B.transpose();
  C = 0.5 * (C + C.transpose());
  Eigen::VectorXd d = C.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.asDiagonal() * C * d.asDiagonal(),
                                                    Eigen::EigenvaluesOnly);
  if (es.eigenvalues().minCoeff() < -1e-10) out.status = Status::not_positive_definite;
  out.covariance = C;
  return out;
}

}  // namespace latent::gmwm
