#pragma once
// Quasi-Newton minimiser used by fit_mle (internal): BFGS on the inverse Hessian with central
// difference gradients and a backtracking Armijo line search (Nocedal & Wright 2006, Alg. 6.1).
#include <functional>
#include <string>

#include <Eigen/Core>

namespace latent::statespace::detail {

struct BfgsOptions {
  int max_iterations = 500;
  double decrement_tolerance = 1e-10;  // stop when ½ gᵀ H g (expected remaining decrease) is below
  double step = 1e-5;                  // central-difference step in the (scaled) coordinates
};

struct BfgsResult {
  Eigen::VectorXd x;
  double f = 0.0;
  Eigen::VectorXd gradient;
  int iterations = 0;
  int evaluations = 0;
  bool converged = false;
  std::string message;
};

// f may return +∞ or NaN where it is not defined (treated as a failed trial point).
BfgsResult bfgs_minimise(const std::function<double(const Eigen::VectorXd&)>& f,
                         const Eigen::VectorXd& x0, const BfgsOptions& options);

Eigen::VectorXd central_gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                 const Eigen::VectorXd& x, double h, int* evaluations);

// Central-difference Hessian (2p² evaluations).
Eigen::MatrixXd central_hessian(const std::function<double(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& x, double f0, double h);

}  // namespace latent::statespace::detail
