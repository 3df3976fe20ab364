#pragma once
// Helpers for the process tests: construct a process with values, finite differences.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/process/process.hpp"
#include "latent/process/registry.hpp"

namespace latent::process::testing {

inline std::unique_ptr<Process> make(const std::string& code, std::vector<double> v,
                                     double rate_hz = 1.0) {
  auto p = make_process(code);
  p->set_rate_hz(rate_hz);
  p->set_values(Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  return p;
}

inline double rel_err(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

// Central difference of f along unconstrained coordinate i of p (p restored afterwards).
template <class F>
double central_difference_u(Process& p, std::size_t i, double h, F&& f) {
  const Eigen::VectorXd u0 = p.to_unconstrained();
  Eigen::VectorXd u = u0;
  u[static_cast<Eigen::Index>(i)] = u0[static_cast<Eigen::Index>(i)] + h;
  p.set_from_unconstrained(u);
  const double fp = f(p);
  u[static_cast<Eigen::Index>(i)] = u0[static_cast<Eigen::Index>(i)] - h;
  p.set_from_unconstrained(u);
  const double fm = f(p);
  p.set_from_unconstrained(u0);
  return (fp - fm) / (2.0 * h);
}

}  // namespace latent::process::testing
