#include "statespace/bfgs.hpp"

#include <cmath>
#include <limits>

namespace latent::statespace::detail {

Eigen::VectorXd central_gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                 const Eigen::VectorXd& x, double h, int* evaluations) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd a = x, b = x;
    a[i] += h;
    b[i] -= h;
    g[i] = (f(a) - f(b)) / (2.0 * h);
  }
  if (evaluations) *evaluations += static_cast<int>(2 * x.size());
  return g;
}

Eigen::MatrixXd central_hessian(const std::function<double(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& x, double f0, double h) {
  const Eigen::Index p = x.size();
  Eigen::MatrixXd H(p, p);
  for (Eigen::Index i = 0; i < p; ++i) {
    Eigen::VectorXd a = x, b = x;
    a[i] += h;
    b[i] -= h;
    H(i, i) = (f(a) - 2.0 * f0 + f(b)) / (h * h);
    for (Eigen::Index j = 0; j < i; ++j) {
      Eigen::VectorXd pp = x, pm = x, mp = x, mm = x;
      pp[i] += h, pp[j] += h;
      pm[i] += h, pm[j] -= h;
      mp[i] -= h, mp[j] += h;
      mm[i] -= h, mm[j] -= h;
      H(i, j) = H(j, i) = (f(pp) - f(pm) - f(mp) + f(mm)) / (4.0 * h * h);
    }
  }
  return H;
}

BfgsResult bfgs_minimise(const std::function<double(const Eigen::VectorXd&)>& f_in,
                         const Eigen::VectorXd& x0, const BfgsOptions& o) {
  BfgsResult r;
  auto f = [&](const Eigen::VectorXd& x) {
    ++r.evaluations;
    const double v = f_in(x);
    return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  };
  const Eigen::Index p = x0.size();
  r.x = x0;
  r.f = f(r.x);
  if (!std::isfinite(r.f)) {
    r.message = "objective not finite at the starting point";
    return r;
  }
  r.gradient = central_gradient(f, r.x, o.step, nullptr);
  Eigen::MatrixXd Hinv = Eigen::MatrixXd::Identity(p, p);
  bool scaled = false;
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    const double decrement = 0.5 * r.gradient.dot(Hinv * r.gradient);
    if (decrement < o.decrement_tolerance && scaled) {
      r.converged = true;
      r.message = "converged (expected remaining decrease below tolerance)";
      return r;
    }
    Eigen::VectorXd d = -Hinv * r.gradient;
    if (!(r.gradient.dot(d) < 0)) {  // not a descent direction: restart from steepest descent
      Hinv.setIdentity();
      d = -r.gradient;
    }
    // Keep trial steps bounded in the unconstrained coordinates (e^{±5}: variances ×/÷ 150).
    const double dn = d.cwiseAbs().maxCoeff();
    if (dn > 5.0) d *= 5.0 / dn;
    double t = 1.0, ft = f(r.x + d);
    const double slope = r.gradient.dot(d);
    int backtracks = 0;
    while (!(ft <= r.f + 1e-4 * t * slope) && backtracks < 40) {
      t *= 0.5;
      ft = f(r.x + t * d);
      ++backtracks;
    }
    if (!(ft <= r.f)) {
      // No decrease along d: at the optimum to the accuracy of the finite differences.
      r.converged = decrement < 1e3 * o.decrement_tolerance;
      r.message = r.converged ? "converged (no further decrease possible)"
                              : "line search failed to decrease the objective";
      return r;
    }
    const Eigen::VectorXd s = t * d;
    const Eigen::VectorXd x_new = r.x + s;
    const Eigen::VectorXd g_new = central_gradient(f, x_new, o.step, nullptr);
    const Eigen::VectorXd y = g_new - r.gradient;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      if (!scaled) {
        Hinv *= sy / y.squaredNorm();  // Nocedal & Wright (6.20)
        scaled = true;
      }
      const double rho = 1.0 / sy;
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(p, p);
      Hinv = (I - rho * s * y.transpose()) * Hinv * (I - rho * y * s.transpose()) +
             rho * s * s.transpose();
    }
    const double df = r.f - ft;
    r.x = x_new;
    r.f = ft;
    r.gradient = g_new;
    if (df < 1e-14 * (1.0 + std::abs(r.f)) &&
        0.5 * r.gradient.dot(Hinv * r.gradient) < 1e3 * o.decrement_tolerance) {
      r.converged = true;
      r.message = "converged (objective change at rounding level)";
      ++r.iterations;
      return r;
    }
  }
  r.message = "iteration limit reached";
  return r;
}

}  // namespace latent::statespace::detail
