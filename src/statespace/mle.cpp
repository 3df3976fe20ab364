#include "latent/statespace/mle.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <span>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/statespace/process_state_space.hpp"
#include "statespace/bfgs.hpp"
#include "statespace/series_prep.hpp"
#include "statespace/start_values.hpp"

namespace latent::statespace {
MleResult fit_mle(const SeriesView& series, const process::Model& model_in,
                  const MleOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  if (model_in.size() == 0)
    throw InvalidArgument("fit_mle: model is empty, expected e.g. \"RW+WN\"");
  const detail::PreparedSeries prep = detail::prepare_series(series, model_in, "fit_mle");
  const std::span<const double> y = prep.y;
  model_in.require_identifiable();
  if (!(options.confidence > 0 && options.confidence < 1))
    throw InvalidArgument(
        fmt::format("fit_mle: confidence = {}, expected in (0, 1)", options.confidence));

  process::Model model = model_in;
  model.set_rate_hz(series.rate_hz);
  const detail::SeriesMoments mom = detail::moments(y);
  model = detail::with_start_values(model, mom);
  // A process without a finite state-space form (PL, FL, MATERN) is bad input here: the objective
  // below would only see it as "not finite" (InvalidArgument naming the process).
  (void)process_state_space(model);
  const Eigen::Index p = static_cast<Eigen::Index>(model.parameter_count());

  FilterOptions fo;
  fo.initialisation = options.initialisation;
  fo.kappa = options.kappa;
  fo.store = false;

  // Coordinates x = u / scale: O(1) steps for every parameter. The drift ω (identity transform)
  // is scaled by its rough standard error √(var / Σt²), which is ~1e-7 for N = 1e5.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(p);
  for (std::size_t k = 0; k < model.size(); ++k)
    if (model[k].code() == "DR")
      scale[static_cast<Eigen::Index>(model.parameter_offset(k))] =
          std::sqrt(mom.var_y / mom.sum_t2);

  process::Model work = model;
  int last_obs = 0;
  auto negloglik = [&](const Eigen::VectorXd& x) -> double {
    try {
      work.set_from_unconstrained(scale.cwiseProduct(x));
      const FilterResult f = process_loglik(y, work, fo);
      if (f.status != Status::ok) return std::numeric_limits<double>::infinity();
      last_obs = f.observations;
      return -f.loglik;
    } catch (const InvalidArgument&) {
      return std::numeric_limits<double>::infinity();
    }
  };

  const Eigen::VectorXd x0 = model.to_unconstrained().cwiseQuotient(scale);
  detail::BfgsOptions bo;
  bo.max_iterations = options.max_iterations;
  bo.decrement_tolerance = options.tolerance;
  const detail::BfgsResult br = detail::bfgs_minimise(negloglik, x0, bo);

  MleResult res;
  res.iterations = br.iterations;
  res.evaluations = br.evaluations;
  res.names = model.parameter_names();
  res.model = model;
  res.model.set_from_unconstrained(scale.cwiseProduct(br.x));
  res.theta = res.model.values();
  res.loglik = -br.f;
  negloglik(br.x);
  res.observations = last_obs;
  res.message = br.message + "; " + prep.note;
  res.mean_removed = prep.mean_removed;
  res.removed_mean = prep.mean;
  if (!std::isfinite(br.f)) {
    res.status = Status::numerical_failure;
  } else if (!br.converged) {
    res.status = Status::not_converged;
  }

  res.at_bound.assign(static_cast<std::size_t>(p), false);
  res.covariance = Eigen::MatrixXd::Constant(p, p, std::nan(""));
  res.lower = Eigen::VectorXd::Constant(p, std::nan(""));
  res.upper = Eigen::VectorXd::Constant(p, std::nan(""));
  const Eigen::VectorXd u_hat = scale.cwiseProduct(br.x);
  // Boundary: a variance that collapsed (u → −∞) or a correlation at ±1.
  std::size_t idx = 0;
  for (std::size_t k = 0; k < res.model.size(); ++k)
    for (std::size_t i = 0; i < res.model[k].size(); ++i, ++idx) {
      const double u = u_hat[static_cast<Eigen::Index>(idx)];
      const auto d = res.model[k].domain(i);
      if ((d == process::Domain::positive && u < std::log(mom.var_y) - 23.0) ||
          (d == process::Domain::correlation && std::abs(u) > 7.0) ||
          (d == process::Domain::unit && std::abs(u) > 14.0))
        res.at_bound[idx] = true;  // e^{−23} ≈ 1e-10 relative; tanh(7) = 1 − 1.7e-6
    }
  if (options.compute_covariance && std::isfinite(br.f)) {
    const Eigen::MatrixXd Hx = detail::central_hessian(negloglik, br.x, br.f, 1e-4);
    res.evaluations += static_cast<int>(2 * p * p);
    Eigen::LLT<Eigen::MatrixXd> llt(Hx);
    if (llt.info() == Eigen::Success) {
      const Eigen::MatrixXd Cx = llt.solve(Eigen::MatrixXd::Identity(p, p));
      const Eigen::MatrixXd Cu = scale.asDiagonal() * Cx * scale.asDiagonal();
      const Eigen::VectorXd D = res.model.d_values_d_unconstrained();
      res.covariance = D.asDiagonal() * Cu * D.asDiagonal();
      const double z = normal_quantile(0.5 + options.confidence / 2);
      const Eigen::VectorXd se = Cu.diagonal().cwiseSqrt();
      process::Model lo = res.model, hi = res.model;
      try {
        lo.set_from_unconstrained(u_hat - z * se);
        hi.set_from_unconstrained(u_hat + z * se);
        res.lower = lo.values().cwiseMin(hi.values());
        res.upper = lo.values().cwiseMax(hi.values());
      } catch (const InvalidArgument&) {
        // An end point beyond the representable domain (e.g. e^{800}): leave NaN.
      }
    } else {
      res.message += "; observed information not positive definite (no intervals)";
      if (res.status == Status::ok) res.status = Status::not_positive_definite;
    }
  }
  bool any_bound = false;
  for (bool b : res.at_bound) any_bound = any_bound || b;
  if (any_bound && res.status == Status::ok) {
    res.status = Status::at_bound;
    res.message += "; an estimate is at the boundary of its domain";
  }
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace latent::statespace
