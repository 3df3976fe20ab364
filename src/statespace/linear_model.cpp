#include "latent/statespace/linear_model.hpp"

#include <string>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/statespace/covariance_check.hpp"

namespace latent::statespace {
namespace {

void require_shape(const Eigen::MatrixXd& A, Eigen::Index rows, Eigen::Index cols,
                   const char* name) {
  if (A.rows() != rows || A.cols() != cols)
    throw InvalidArgument(fmt::format("DiscreteModel: {} is {}x{}, expected {}x{}", name, A.rows(),
                                      A.cols(), rows, cols));
  if (!A.allFinite())
    throw InvalidArgument(fmt::format("DiscreteModel: {} has a non-finite entry", name));
}

}  // namespace

void DiscreteModel::validate() const {
  const Eigen::Index n = system.Phi.rows();
  if (n == 0) throw InvalidArgument("DiscreteModel: Phi is empty, expected an n×n matrix, n ≥ 1");
  require_shape(system.Phi, n, n, "Phi");
  const Eigen::Index q = system.Gamma.size() == 0 ? n : system.Gamma.cols();
  if (system.Gamma.size() != 0) require_shape(system.Gamma, n, q, "Gamma");
  require_shape(system.Q, q, q, "Q");
  if (system.B.size() != 0) require_shape(system.B, n, system.B.cols(), "B");
  const Eigen::Index m = system.H.rows();
  if (m == 0) throw InvalidArgument("DiscreteModel: H is empty, expected an m×n matrix, m ≥ 1");
  require_shape(system.H, m, n, "H");
  require_shape(system.R, m, m, "R");
  if (x0.size() != 0) require_shape(x0, n, 1, "x0");
  require_shape(P0, n, n, "P0");
  if (!diffuse.empty() && static_cast<Eigen::Index>(diffuse.size()) != n)
    throw InvalidArgument(fmt::format("DiscreteModel: diffuse has {} flags, expected {} (or none)",
                                      diffuse.size(), n));
  // Covariances (issue 9): a Q with a negative eigenvalue drives P indefinite and the filter
  // reports nonsense (P → −1998) or an "innovation variance" failure far from the cause.
  check_covariance(system.Q, "Q", "DiscreteModel");
  check_covariance(system.R, "R", "DiscreteModel");
  check_covariance(P0, "P0", "DiscreteModel");
}

ContinuousSystem companion_form(const Eigen::VectorXd& a, double qc) {
  const Eigen::Index n = a.size();
  if (n < 1) throw InvalidArgument("companion_form: a is empty, expected n ≥ 1 coefficients");
  ContinuousSystem s;
  s.F = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) s.F(i, i + 1) = 1.0;
  s.F.row(n - 1) = -a.transpose();  // MATHS 5.1: last row −a_0 … −a_{n−1}
  s.G = Eigen::MatrixXd::Zero(n, 1);
  s.G(n - 1, 0) = 1.0;
  s.Qc = Eigen::MatrixXd::Constant(1, 1, qc);
  s.H = Eigen::MatrixXd::Zero(1, n);
  s.H(0, 0) = 1.0;
  s.R = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

}  // namespace latent::statespace
