#include "latent/statespace/em.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "latent/core/error.hpp"
#include "latent/statespace/process_state_space.hpp"
#include "latent/statespace/rts_smoother.hpp"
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

}  // namespace

EmResult fit_em(const SeriesView& series, const process::Model& model_in,
                const EmOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  if (series.size() < 3)
    throw InvalidArgument(
        fmt::format("fit_em: series has {} samples, expected at least 3", series.size()));
  for (std::size_t k = 0; k < series.size(); ++k)
    if (std::isinf(series.samples[k]))
      throw InvalidArgument(
          fmt::format("fit_em: series sample {} is {}, expected a finite value or NaN (missing)", k,
                      series.samples[k]));
  if (model_in.size() == 0)
    throw InvalidArgument("fit_em: model is empty, expected e.g. \"RW+WN\"");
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
  model = detail::with_start_values(model, detail::moments(series.samples));
  FilterOptions fo;
  fo.initialisation = options.initialisation;
  fo.store = true;
  const std::span<const double> y = series.samples;
  const std::size_t T = y.size();

  EmResult res;
  res.names = model.parameter_names();
  double prev = -std::numeric_limits<double>::infinity();
  for (res.iterations = 0; res.iterations < options.max_iterations; ++res.iterations) {
    // E-step.
    const ProcessStateSpace s = process_state_space(model);
    const Eigen::MatrixXd Z = detrended_observations(y, s.drift);
    const FilterResult f = kalman_filter(s.model, Z, fo);
    if (f.status != Status::ok) {
      res.status = f.status;
      res.message = "E-step: " + f.message;
      break;
    }
    res.loglik_trace.push_back(f.loglik);
    res.loglik = f.loglik;
    if (f.loglik - prev < options.tolerance && res.iterations > 0) {
      res.message = fmt::format("converged: log-likelihood gain {:.3g} < {:.3g}", f.loglik - prev,
                                options.tolerance);
      break;
    }
    prev = f.loglik;
    const SmootherResult sm = rts_smoother(f);
    if (sm.status != Status::ok) {
      res.status = sm.status;
      res.message = "E-step: " + sm.message;
      break;
    }
    // M-step. Mean of the observation given the smoothed states: H x^s_t.
    const Eigen::RowVectorXd& H = s.model.system.H;
    double omega = s.drift;
    if (has_dr) {
      double num = 0, den = 0;
      for (std::size_t t = 0; t < T; ++t) {
        if (std::isnan(y[t])) continue;
        const double tt = static_cast<double>(t + 1);
        num += tt * (y[t] - H.dot(sm.x[t]));
        den += tt * tt;
      }
      omega = num / den;
    }
    for (std::size_t k = 0; k < model.size(); ++k) {
      process::Process& p = model[k];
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
        res.status = Status::at_bound;
        res.message = fmt::format("M-step left the domain of {}: {}", c, e.what());
        break;
      }
    }
    if (res.status != Status::ok) break;
  }
  if (res.status == Status::ok && res.iterations >= options.max_iterations) {
    res.status = Status::not_converged;
    res.message = fmt::format("iteration limit {} reached", options.max_iterations);
  }
  res.model = model;
  res.theta = model.values();
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace latent::statespace
