#include "latent/statespace/em.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/statespace/process_state_space.hpp"
#include "latent/statespace/rts_smoother.hpp"
#include "statespace/series_prep.hpp"
#include "statespace/start_values.hpp"

namespace latent::statespace {
namespace {

// Expected complete-data log-likelihood of a stationary AR1 block, profiled over σ²:
// with a = E[x_0²], S00 = Σ_{t≥1} E[x_t²], S10 = Σ E[x_t x_{t−1}], S11 = Σ_{t≤T−2} E[x_t²],
// σ²(φ) = [a(1 − φ²) + S00 − 2φ S10 + φ² S11] / T and
// Q(φ) = −(T/2) ln σ²(φ) + ½ ln(1 − φ²) (+ const).
struct Ar1Stats {
  double a = 0, S00 = 0, S10 = 0, S11 = 0;
  double T = 0;
  double sigma2(double phi) const {
    return (a * (1 - phi * phi) + S00 - 2 * phi * S10 + phi * phi * S11) / T;
  }
  double q(double phi) const {
    return -0.5 * T * std::log(sigma2(phi)) + 0.5 * std::log1p(-phi * phi);
  }
};

// Golden-section maximisation of Q on (lo, hi); Q is smooth and unimodal in practice.
double maximise_phi(const Ar1Stats& s, double lo, double hi) {
  const double g = 0.6180339887498949;
  double a = lo, b = hi;
  double c = b - g * (b - a), d = a + g * (b - a);
  double qc = s.q(c), qd = s.q(d);
  for (int it = 0; it < 200 && b - a > 1e-15; ++it) {
    if (qc > qd) {
      b = d, d = c, qd = qc;
      c = b - g * (b - a), qc = s.q(c);
    } else {
      a = c, c = d, qc = qd;
      d = a + g * (b - a), qd = s.q(d);
    }
  }
  return 0.5 * (a + b);
}

// One EM map θ ↦ M(θ) (MATHS 5.4): E-step (filter + RTS smoother at θ, giving L(θ)), then the
// closed-form M-step. `ok` false (with status/message) if the filter, the smoother or the M-step
// fails.
struct EmStep {
  Status status = Status::ok;
  std::string message;
  double loglik = 0.0;  // L(θ) of the input
  process::Model next;  // M(θ)
};

struct EmContext {
  std::span<const double> y;
  FilterOptions fo;
  bool has_dr = false;
};

EmStep em_step(const EmContext& cx, const process::Model& model) {
  EmStep out;
  const std::span<const double> y = cx.y;
  const std::size_t T = y.size();
  const ProcessStateSpace s = process_state_space(model);
  const Eigen::MatrixXd Z = detrended_observations(y, s.drift);
  const FilterResult f = kalman_filter(s.model, Z, cx.fo);
  if (f.status != Status::ok) {
    out.status = f.status;
    out.message = "E-step: " + f.message;
    return out;
  }
  out.loglik = f.loglik;
  const SmootherResult sm = rts_smoother(f);
  if (sm.status != Status::ok) {
    out.status = sm.status;
    out.message = "E-step: " + sm.message;
    return out;
  }
  out.next = model;
  // M-step. Mean of the observation given the smoothed states: H x^s_t.
  const Eigen::RowVectorXd& H = s.model.system.H;
  double omega = s.drift;
  if (cx.has_dr) {
    double num = 0, den = 0;
    for (std::size_t t = 0; t < T; ++t) {
      if (std::isnan(y[t])) continue;
      const double tt = static_cast<double>(t + 1);
      num += tt * (y[t] - H.dot(sm.x[t]));
      den += tt * tt;
    }
    omega = num / den;
  }
  for (std::size_t k = 0; k < out.next.size(); ++k) {
    process::Process& p = out.next[k];
    const std::string_view c = p.code();
    const Eigen::Index o = s.state_offset[k];
    Eigen::VectorXd v = p.values();
    if (c == "DR") {
      v[0] = omega;
    } else if (c == "WN") {
      double sum = 0, n = 0;
      for (std::size_t t = 0; t < T; ++t) {
        if (std::isnan(y[t])) continue;
        const double e = y[t] - omega * static_cast<double>(t + 1) - H.dot(sm.x[t]);
        sum += e * e + H.dot(sm.P[t] * H.transpose());
        n += 1;
      }
      v[0] = sum / n;
    } else if (c == "RW") {
      double sum = 0;
      for (std::size_t t = 0; t + 1 < T; ++t) {
        const double d = sm.x[t + 1][o] - sm.x[t][o];
        sum += d * d + sm.P[t + 1](o, o) + sm.P[t](o, o) - 2 * sm.P_lag[t](o, o);
      }
      v[0] = sum / static_cast<double>(T - 1);
    } else {  // AR1 or GM
      Ar1Stats st;
      st.T = static_cast<double>(T);
      st.a = sm.x[0][o] * sm.x[0][o] + sm.P[0](o, o);
      for (std::size_t t = 0; t + 1 < T; ++t) {
        const double x1 = sm.x[t + 1][o], x0 = sm.x[t][o];
        st.S00 += x1 * x1 + sm.P[t + 1](o, o);
        st.S10 += x1 * x0 + sm.P_lag[t](o, o);
        st.S11 += x0 * x0 + sm.P[t](o, o);
      }
      const bool gm = c == "GM";
      const double lo = gm || p.domain(0) == process::Domain::unit ? 1e-12 : -1 + 1e-12;
      const double phi = maximise_phi(st, lo, 1 - 1e-12);
      const double s2 = st.sigma2(phi);
      if (gm) {
        v[0] = -std::log(phi) * p.rate_hz();  // β [1/s]
        v[1] = s2 / (1 - phi * phi);          // σ²_gm
      } else {
        v[0] = phi;
        v[1] = s2;
      }
    }
    try {
      p.set_values(v);
    } catch (const InvalidArgument& e) {
      out.status = Status::at_bound;
      out.message = fmt::format("M-step left the domain of {}: {}", c, e.what());
      return out;
    }
  }
  return out;
}

// Relative log-likelihood change |ΔL| / (|L| + 1): scale-free in N (L grows like N, so an
// absolute threshold is far stricter at N = 1e5 than at N = 1e3).
double relative_change(double l_new, double l_old) {
  return std::abs(l_new - l_old) / (std::abs(l_new) + 1.0);
}

}  // namespace

EmResult fit_em(const SeriesView& series, const process::Model& model_in,
                const EmOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  if (model_in.size() == 0)
    throw InvalidArgument("fit_em: model is empty, expected e.g. \"RW+WN\"");
  if (!(options.tolerance > 0))
    throw InvalidArgument(fmt::format("fit_em: tolerance = {}, expected > 0", options.tolerance));
  if (options.max_iterations < 1)
    throw InvalidArgument(
        fmt::format("fit_em: max_iterations = {}, expected >= 1", options.max_iterations));
  model_in.require_identifiable();
  bool has_wn = false, has_dr = false;
  for (std::size_t k = 0; k < model_in.size(); ++k) {
    const std::string_view c = model_in[k].code();
    if (c != "WN" && c != "RW" && c != "DR" && c != "AR1" && c != "GM")
      throw InvalidArgument(fmt::format(
          "fit_em: component {} is {}, expected one of WN, RW, DR, AR1, GM (no closed-form M-step)",
          k, c));
    has_wn = has_wn || c == "WN";
    has_dr = has_dr || c == "DR";
  }
  if (has_dr && !has_wn)
    throw InvalidArgument("fit_em: model has DR without WN; the EM needs WN with a drift");

  process::Model model = model_in;
  model.set_rate_hz(series.rate_hz);
  const detail::PreparedSeries prep = detail::prepare_series(series, model_in, "fit_em");
  model = detail::with_start_values(model, detail::moments(prep.y));
  EmContext cx;
  cx.y = prep.y;
  cx.fo.initialisation = options.initialisation;
  cx.fo.store = true;
  cx.has_dr = has_dr;

  EmResult res;
  res.names = model.parameter_names();
  res.mean_removed = prep.mean_removed;
  res.removed_mean = prep.mean;
  auto finish = [&](const process::Model& m) {
    res.message += (res.message.empty() ? "" : "; ") + prep.note;
    res.model = m;
    res.theta = m.values();
    res.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return res;
  };
  auto fail = [&](const EmStep& st) {
    res.status = st.status;
    res.message = st.message;
  };
  double prev = std::numeric_limits<double>::quiet_NaN();
  // Convergence test on L(θ) of the current base point, evaluated by the E-step at the start of
  // each iteration.
  auto converged = [&](double l) {
    res.loglik_trace.push_back(l);
    res.loglik = l;
    if (std::isnan(prev)) return false;
    const double rel = relative_change(l, prev);
    if (rel < options.tolerance) {
      res.message = fmt::format("converged: relative log-likelihood change {:.3g} < {:.3g}", rel,
                                options.tolerance);
      return true;
    }
    return false;
  };

  for (res.iterations = 0; res.iterations < options.max_iterations; ++res.iterations) {
    EmStep s0 = em_step(cx, model);
    ++res.em_steps;
    if (s0.status != Status::ok) {
      fail(s0);
      return finish(model);
    }
    if (converged(s0.loglik)) return finish(model);
    prev = s0.loglik;
    if (!options.accelerate) {
      model = std::move(s0.next);
      continue;
    }
    // SQUAREM (Varadhan & Roland 2008, scheme S3) on the unconstrained parameters: two EM maps
    // θ1 = M(θ0), θ2 = M(θ1); r = θ1 − θ0, v = θ2 − 2θ1 + θ0, α = −‖r‖/‖v‖ (≤ −1),
    // θ' = θ0 − 2αr + α²v, then one stabilising EM map from θ'. Monotone: θ' is kept only if
    // L(θ') ≥ L(θ0), so L(M(θ')) ≥ L(θ0); otherwise the plain EM point θ2 (EM never decreases L).
    EmStep s1 = em_step(cx, s0.next);
    ++res.em_steps;
    if (s1.status != Status::ok) {
      // θ1 = M(θ0) is still a valid EM iterate; stop there with the reason.
      fail(s1);
      return finish(s0.next);
    }
    const Eigen::VectorXd u0 = model.to_unconstrained();
    const Eigen::VectorXd u1 = s0.next.to_unconstrained();
    const Eigen::VectorXd u2 = s1.next.to_unconstrained();
    const Eigen::VectorXd r = u1 - u0;
    const Eigen::VectorXd v = u2 - u1 - r;
    const double nv = v.norm();
    double alpha = nv > 0 ? -r.norm() / nv : -1.0;
    alpha = std::min(alpha, -1.0);
    process::Model next = s1.next;  // fallback θ2
    // Backtracking α ← (α − 1)/2 towards −1 (θ' → θ2) while θ' is not evaluable or
    // L(θ') < L(θ0) (Varadhan & Roland's monotone safeguard); at most a few halvings.
    for (int halving = 0; halving < 6 && alpha < -1.0 && std::isfinite(alpha); ++halving) {
      const Eigen::VectorXd u = u0 - 2 * alpha * r + alpha * alpha * v;
      process::Model trial = model;
      bool valid = u.allFinite();
      if (valid) {
        try {
          trial.set_from_unconstrained(u);
        } catch (const InvalidArgument&) {
          valid = false;
        }
      }
      if (valid) {
        EmStep st = em_step(cx, trial);
        ++res.em_steps;
        if (st.status == Status::ok && st.loglik >= s0.loglik) {
          next = std::move(st.next);
          ++res.accelerated;
          break;
        }
      }
      alpha = 0.5 * (alpha - 1.0);
    }
    model = std::move(next);
  }
  res.status = Status::not_converged;
  res.message = fmt::format("iteration limit {} reached", options.max_iterations);
  return finish(model);
}

}  // namespace latent::statespace
