#include "latent/nav/tune.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "statespace/bfgs.hpp"

namespace latent::nav {

TuneResult tune(const NavState& initial, const ImuSamples& imu, const std::vector<GnssFix>& gnss,
                const TuneOptions& o) {
  const bool has_g = o.gyro_start.size() > 0, has_a = o.accel_start.size() > 0;
  if (!has_g && !has_a)
    throw InvalidArgument("tune: no start model for the gyroscopes or the accelerometers");
  for (const auto* m : {&o.gyro_start, &o.accel_start})
    if (m->size() > 0 && !m->has_values())
      throw InvalidArgument(fmt::format("tune: start model \"{}\" has no values", m->to_string()));
  if (gnss.empty()) throw InvalidArgument("tune: no GNSS fix: the likelihood needs updates");
  const auto t0 = std::chrono::steady_clock::now();
  process::Model gyro = o.gyro_start, accel = o.accel_start;
  const Eigen::Index pg = has_g ? gyro.to_unconstrained().size() : 0;
  const Eigen::Index pa = has_a ? accel.to_unconstrained().size() : 0;
  Eigen::VectorXd x0(pg + pa);
  if (has_g) x0.head(pg) = gyro.to_unconstrained();
  if (has_a) x0.tail(pa) = accel.to_unconstrained();

  InsRunOptions run = o.run;
  run.keep_epochs = false;
  int evaluations = 0;
  double best = -std::numeric_limits<double>::infinity();
  const auto loglik = [&](const Eigen::VectorXd& x) -> double {
    ++evaluations;
    try {
      if (has_g) gyro.set_from_unconstrained(x.head(pg));
      if (has_a) accel.set_from_unconstrained(x.tail(pa));
      run.filter.gyro_models.assign(has_g ? 3 : 0, gyro);
      run.filter.accel_models.assign(has_a ? 3 : 0, accel);
      const InsRunResult r = run_ins(initial, imu, gnss, run);
      if (r.status != Status::ok || !std::isfinite(r.loglik)) return -INFINITY;
      if (r.loglik > best) best = r.loglik;
      if (o.progress) o.progress(evaluations, best);
      return r.loglik;
    } catch (const InvalidArgument&) {
      return -INFINITY;  // a trial point outside a parameter's domain
    }
  };
  TuneResult res;
  // The start must be a valid filter: its errors are the user's (InvalidArgument from run_ins).
  {
    run.filter.gyro_models.assign(has_g ? 3 : 0, o.gyro_start);
    run.filter.accel_models.assign(has_a ? 3 : 0, o.accel_start);
    const InsRunResult r = run_ins(initial, imu, gnss, run);
    ++evaluations;
    if (r.status != Status::ok)
      throw InvalidArgument("tune: the filter with the start models fails: " + r.message);
    res.loglik_start = r.loglik;
    res.gnss_used = r.gnss_used;  // the same fixes in every run
  }
  statespace::detail::BfgsOptions bo;
  bo.max_iterations = o.max_iterations;
  bo.step = 1e-4;                 // on log-scale parameters: a 0.01 % change
  bo.decrement_tolerance = 1e-3;  // a log-likelihood gain below 0.001 is no gain
  const statespace::detail::BfgsResult br = statespace::detail::bfgs_minimise(
      [&](const Eigen::VectorXd& x) { return -loglik(x); }, x0, bo);
  gyro = o.gyro_start;
  accel = o.accel_start;
  if (has_g) gyro.set_from_unconstrained(br.x.head(pg));
  if (has_a) accel.set_from_unconstrained(br.x.tail(pa));
  res.gyro = has_g ? gyro : process::Model{};
  res.accel = has_a ? accel : process::Model{};
  res.loglik = -br.f;
  res.iterations = br.iterations;
  res.evaluations = evaluations;
  res.status = br.converged ? Status::ok : Status::not_converged;
  res.message = br.message;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace latent::nav
