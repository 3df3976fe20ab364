#include "latent/statespace/covariance_check.hpp"

#include <cmath>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "latent/core/error.hpp"

namespace latent::statespace {

void check_covariance(const Eigen::MatrixXd& A, std::string_view name, std::string_view context,
                      Definiteness kind) {
  if (A.size() == 0) return;
  const double scale = A.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = i + 1; j < A.cols(); ++j)
      if (std::abs(A(i, j) - A(j, i)) > kSymmetryTolerance * scale)
        throw InvalidArgument(fmt::format(
            "{}: {} is not symmetric: {}({}, {}) = {:g}, {}({}, {}) = {:g} (a covariance matrix "
            "must be symmetric)",
            context, name, name, i, j, A(i, j), name, j, i, A(j, i)));
  const Eigen::MatrixXd S = 0.5 * (A + A.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // increasing
  const double norm = lambda.cwiseAbs().maxCoeff();
  const double lmin = lambda(0);
  if (kind == Definiteness::semi_definite) {
    if (lmin < -kDefinitenessTolerance * norm)
      throw InvalidArgument(
          fmt::format("{}: {} is not positive semi-definite: eigenvalue {:g} (expected ≥ 0)",
                      context, name, lmin));
  } else if (!(lmin > kDefinitenessTolerance * norm)) {
    throw InvalidArgument(fmt::format(
        "{}: {} is not positive definite: eigenvalue {:g} (expected > 0)", context, name, lmin));
  }
}

}  // namespace latent::statespace
