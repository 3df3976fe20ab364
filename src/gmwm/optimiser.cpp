#include "optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

namespace latent::gmwm::detail {
namespace {

// The optimiser's coordinates x: the model's unconstrained u (MATHS 4.1), except that a drift ω
// (u = ω, identity) is optimised as x = log ω² with its sign held: ν_DR = ω²·ν_DR(ω = 1) carries
// no sign (MATHS 9: the sign comes from the data), and on the ω scale the Gauss-Newton model
// degenerates as ω → 0 (∂ν/∂ω = 2ω·ν_DR(1) vanishes), so a drift the data does not support crept
// towards 0 until the iteration limit. On log ω² it collapses in a few steps, as a variance does.
// A drift in `held` (collapsed, see below) stays on the identity scale and is held constant.
class Coordinates {
 public:
  Coordinates(const process::Model& model, const std::vector<Eigen::Index>& held) {
    for (std::size_t k = 0; k < model.size(); ++k) {
      if (model[k].code() != "DR" || model[k].size() != 1 || !model[k].has_values()) continue;
      const auto i = static_cast<Eigen::Index>(model.parameter_offset(k));
      if (std::find(held.begin(), held.end(), i) != held.end()) continue;
      const double w = model[k].values()(0);
      if (w != 0.0 && std::isfinite(w)) drifts_.push_back({i, w < 0 ? -1.0 : 1.0});
    }
  }
  Eigen::VectorXd to_x(Eigen::VectorXd u) const {
    for (const auto& d : drifts_) u(d.index) = std::log(u(d.index) * u(d.index));
    return u;
  }
  Eigen::VectorXd to_u(Eigen::VectorXd x) const {
    for (const auto& d : drifts_) x(d.index) = d.sign * std::exp(0.5 * x(d.index));
    return x;
  }
  // du/dx (diagonal) at u.
  Eigen::VectorXd du_dx(const Eigen::VectorXd& u) const {
    Eigen::VectorXd g = Eigen::VectorXd::Ones(u.size());
    for (const auto& d : drifts_) g(d.index) = 0.5 * u(d.index);
    return g;
  }

 private:
  struct Drift {
    Eigen::Index index;
    double sign;
  };
  std::vector<Drift> drifts_;
};

// Residuals r(x) = R (ν̂ − ν(θ(u(x)))); Jacobian −R (∂ν/∂θᵀ) diag(∂θ/∂u · ∂u/∂x) (MATHS 4.1).
class WvCost final : public ceres::CostFunction {
 public:
  WvCost(const process::Model& model, const Coordinates& coords, std::span<const double> taus,
         const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R)
      : model_(model), coords_(coords), taus_(taus), nu_hat_(nu_hat), R_(R) {
    set_num_residuals(static_cast<int>(R.rows()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(model.parameter_count()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const auto p = static_cast<Eigen::Index>(model_.parameter_count());
    const Eigen::Map<const Eigen::VectorXd> x(parameters[0], p);
    if (!x.allFinite()) return false;
    const Eigen::VectorXd u = coords_.to_u(x);
    Eigen::MatrixXd A;
    Eigen::VectorXd nu;
    try {
      model_.set_from_unconstrained(u);
      nu = model_.wavelet_variance(taus_, jacobians && jacobians[0] ? &A : nullptr);
    } catch (const std::exception&) {
      return false;  // a value outside its domain (overflow of a transform): infeasible step
    }
    if (!nu.allFinite()) return false;
    const auto m = R_.rows();
    Eigen::Map<Eigen::VectorXd> r(residuals, m);
    r = R_ * (nu_hat_ - nu);
    // A trial step far out on a log scale (e.g. log ω² = 700) can give a finite ν whose weighted
    // residual overflows; Ceres would log it through glog (the library never prints): infeasible.
    if (!r.allFinite()) return false;
    if (jacobians && jacobians[0]) {
      const Eigen::VectorXd dv = model_.d_values_d_unconstrained().cwiseProduct(coords_.du_dx(u));
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jr(
          jacobians[0], m, p);
      Jr = -R_ * (A * dv.asDiagonal());
      // At an accepted step with finite residuals, a transform at its asymptote (e.g. β → ∞ on the
      // log scale: ∂θ/∂u overflows while ∂ν/∂θ underflows) gives inf·0. Failing here made Ceres
      // abort the solve and log through glog (the library never prints); that direction has no
      // local effect on ν, so its column is zero.
      if (!Jr.allFinite()) Jr = Jr.unaryExpr([](double v) { return std::isfinite(v) ? v : 0.0; });
    }
    return true;
  }

 private:
  mutable process::Model model_;
  const Coordinates& coords_;
  std::span<const double> taus_;
  const Eigen::VectorXd& nu_hat_;
  const Eigen::MatrixXd& R_;
};

// Parameter indices of the drifts whose WV is below 1e-6 of ν̂ at every level: collapsed. On the
// log ω² scale such a drift sits at x ≪ 0 with a zero Jacobian column, and ‖x‖ (which Ceres's
// relative step test uses) is then dominated by it: Levenberg–Marquardt stopped on "parameter
// tolerance" with the other parameters 2 % short of their optimum (QN + WN + RW + DR). Held
// constant instead, the others converge.
std::vector<Eigen::Index> collapsed_drifts(const process::Model& model,
                                           std::span<const double> taus,
                                           const Eigen::VectorXd& nu_hat) {
  std::vector<Eigen::Index> out;
  for (std::size_t k = 0; k < model.size(); ++k) {
    if (model[k].code() != "DR" || model[k].size() != 1 || !model[k].has_values()) continue;
    if (drift_share(model[k], taus, nu_hat) < 1e-6)
      out.push_back(static_cast<Eigen::Index>(model.parameter_offset(k)));
  }
  return out;
}

// One Levenberg–Marquardt solve with the `held` parameters constant.
OptimiseResult solve(process::Model& model, std::span<const double> taus,
                     const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R, int max_iterations,
                     const std::vector<Eigen::Index>& held, const UpperBounds& upper);

}  // namespace

double drift_share(const process::Process& drift, std::span<const double> taus,
                   const Eigen::VectorXd& nu_hat, double* w_max) {
  const double w = drift.values()(0);
  auto unit = drift.clone();
  unit->set_values(Eigen::VectorXd::Constant(1, 1.0));
  double share = 0, wm = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < taus.size(); ++j) {
    const double nu1 = unit->wavelet_variance(taus[j]);
    const double nu = nu_hat(static_cast<Eigen::Index>(j));
    share = std::max(share, w * w * nu1 / nu);
    if (nu1 > 0) wm = std::min(wm, std::sqrt(nu / nu1));
  }
  if (w_max) *w_max = wm;
  return share;
}

Eigen::MatrixXd residual_matrix(const Eigen::MatrixXd& omega) {
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (omega + omega.transpose()));
  // Ω = L Lᵀ ⇒ R = Lᵀ gives RᵀR = Ω.
  return llt.matrixU();
}

OptimiseResult optimise(process::Model& model, std::span<const double> taus,
                        const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R,
                        int max_iterations) {
  return optimise(model, taus, nu_hat, R, max_iterations, {});
}

OptimiseResult optimise(process::Model& model, std::span<const double> taus,
                        const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R, int max_iterations,
                        const std::vector<Eigen::Index>& fixed) {
  return optimise(model, taus, nu_hat, R, max_iterations, fixed, {});
}

OptimiseResult optimise(process::Model& model, std::span<const double> taus,
                        const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R, int max_iterations,
                        const std::vector<Eigen::Index>& fixed, const UpperBounds& upper) {
  auto with_fixed = [&](std::vector<Eigen::Index> h) {
    for (const auto i : fixed) {
      if (std::find(h.begin(), h.end(), i) == h.end()) h.push_back(i);
    }
    std::sort(h.begin(), h.end());
    return h;
  };
  const auto held = with_fixed(collapsed_drifts(model, taus, nu_hat));
  auto out = solve(model, taus, nu_hat, R, max_iterations, held, upper);
  if (!out.usable) return out;
  // A drift that collapsed during this solve: hold it and polish the others.
  const auto now = with_fixed(collapsed_drifts(model, taus, nu_hat));
  if (now.size() > held.size()) {
    process::Model polished(model);
    const auto again = solve(polished, taus, nu_hat, R, max_iterations, now, upper);
    if (again.usable && again.objective <= out.objective) {
      model = std::move(polished);
      const int first = out.iterations;
      out = again;
      out.iterations += first;
    }
  }
  return out;
}

namespace {

OptimiseResult solve(process::Model& model, std::span<const double> taus,
                     const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& R, int max_iterations,
                     const std::vector<Eigen::Index>& held, const UpperBounds& upper) {
  OptimiseResult out;
  const Eigen::VectorXd u = model.to_unconstrained();
  if (static_cast<Eigen::Index>(held.size()) >= u.size()) {  // nothing to optimise
    const Eigen::VectorXd r = R * (nu_hat - model.wavelet_variance(taus));
    out.objective = r.squaredNorm();
    out.converged = true;
    out.usable = r.allFinite();
    out.termination = "every parameter held";
    return out;
  }
  const Coordinates coords(model, held);
  const Eigen::VectorXd x0 = coords.to_x(u);
  std::vector<double> x(x0.data(), x0.data() + x0.size());
  ceres::Problem::Options popt;
  popt.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  auto* cost = new WvCost(model, coords, taus, nu_hat, R);
  // Ceres logs an error through glog when the start cannot be evaluated, and the library never
  // prints: check the start here and report it instead.
  // The Jacobian too: Ceres evaluates both at the start, and a non-finite Jacobian there made it
  // log "Residual and Jacobian evaluation failed" (seen in bootstrap replicates).
  {
    std::vector<double> r(static_cast<std::size_t>(R.rows()));
    std::vector<double> jac(static_cast<std::size_t>(R.rows()) * u.size());
    const double* params[] = {x.data()};
    double* jacs[] = {jac.data()};
    if (!cost->Evaluate(params, r.data(), jacs)) {
      delete cost;
      out.usable = false;
      out.termination = "the starting point cannot be evaluated";
      return out;
    }
  }
  problem.AddResidualBlock(cost, nullptr, x.data());
  if (!held.empty()) {
    std::vector<int> constant(held.begin(), held.end());
    problem.SetManifold(x.data(), new ceres::SubsetManifold(static_cast<int>(x.size()), constant));
  }
  for (const auto& [i, b] : upper) {
    if (i < 0 || i >= u.size()) continue;
    x[static_cast<std::size_t>(i)] = std::min(x[static_cast<std::size_t>(i)], b);
    problem.SetParameterUpperBound(x.data(), static_cast<int>(i), b);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  // Few residuals and parameters: tight tolerances are cheap and let the closed-form check (MATHS
  // 4.9) agree to 1e-8.
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-13;
  so.logging_type = ceres::SILENT;
  // With bounds the trust-region minimizer line-searches along the projected step, and its
  // polynomial interpolation logs through glog when it fails ("Failed to extract eigenvalues from
  // companion matrix": 226 times in 2000 fits of the identifiability Monte Carlo); the library
  // never prints. 0 turns that line search off: an infeasible step is then clipped to the bound.
  if (!upper.empty()) so.max_num_line_search_step_size_iterations = 0;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.termination = summary.message;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.usable = summary.termination_type != ceres::FAILURE && std::isfinite(summary.final_cost);
  const Eigen::Map<const Eigen::VectorXd> best(x.data(), u.size());
  try {
    model.set_from_unconstrained(coords.to_u(best));
  } catch (const std::exception&) {
    model.set_from_unconstrained(u);
    out.usable = false;
  }
  out.objective = 2.0 * summary.final_cost;  // Ceres minimises ½‖r‖²
  return out;
}

}  // namespace

}  // namespace latent::gmwm::detail
