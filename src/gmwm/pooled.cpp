#include "latent/gmwm/pooled.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <string>

#include "bootstrap.hpp"
#include "fit_inference.hpp"
#include "fit_internal.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/core/random.hpp"
#include "latent/gmwm/objective.hpp"
#include "optimiser.hpp"
#include "pooled_internal.hpp"
#include "timing.hpp"

namespace latent::gmwm {
namespace {

// Reports one finished iteration of a parallel loop to the progress callback when it goes out of
// scope (whichever `continue` ends the iteration); one report at a time.
class ProgressTick {
 public:
  ProgressTick(const ProgressCallback& cb, std::mutex& m, int& done, int total, const char* stage)
      : cb_(cb), m_(m), done_(done), total_(total), stage_(stage) {}
  ~ProgressTick() {
    if (!cb_) return;
    std::lock_guard<std::mutex> lock(m_);
    cb_(stage_, static_cast<double>(++done_) / total_);
  }
  ProgressTick(const ProgressTick&) = delete;
  ProgressTick& operator=(const ProgressTick&) = delete;

 private:
  const ProgressCallback& cb_;
  std::mutex& m_;
  int& done_;
  int total_;
  const char* stage_;
};

using detail::Clock;
using detail::seconds_since;

// Random streams of a pooled fit (fit() uses 1 and 2, select() 11 and 12).
constexpr std::uint64_t kStreamResample = 21;
constexpr std::uint64_t kStreamStationarity = 22;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string replicate_name(std::size_t i) { return "replicate " + std::to_string(i + 1); }

}  // namespace

namespace detail {

Eigen::MatrixXd block_diagonal(const std::vector<Eigen::MatrixXd>& blocks) {
  Eigen::Index n = 0;
  for (const auto& b : blocks) n += b.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  Eigen::Index o = 0;
  for (const auto& b : blocks) {
    M.block(o, o, b.rows(), b.cols()) = b;
    o += b.rows();
  }
  return M;
}

Stack stack(const std::vector<const variance::WaveletVariance*>& wvs,
            const std::vector<Eigen::VectorXd>& nus, const std::vector<Eigen::MatrixXd>& omegas,
            int first, const std::vector<int>& last) {
  Stack s;
  Eigen::Index n = 0;
  for (std::size_t i = 0; i < wvs.size(); ++i) {
    const int L = last[i] - first + 1;
    s.offset.push_back(n);
    s.length.push_back(L);
    n += L;
  }
  s.nu_hat.resize(n);
  for (std::size_t i = 0; i < wvs.size(); ++i) {
    s.nu_hat.segment(s.offset[i], s.length[i]) = nus[i];
    for (Eigen::Index l = 0; l < s.length[i]; ++l) s.taus.push_back(wvs[i]->scales(first - 1 + l));
  }
  s.omega = block_diagonal(omegas);
  s.R = residual_matrix(s.omega);
  return s;
}

Best optimise_from(const std::vector<process::Model>& starts, const Stack& s, int max_iterations,
                   const std::vector<Eigen::Index>& held) {
  Best b;
  for (const auto& start : starts) {
    process::Model m(start);
    const auto res = optimise(m, s.taus, s.nu_hat, s.R, max_iterations, held);
    const double f = weighted_objective(s.nu_hat, m.wavelet_variance(s.taus), s.omega);
    if (res.usable && f < b.objective) {
      b.objective = f;
      b.model = std::move(m);
      b.res = res;
    }
  }
  return b;
}

PooledData prepare_pooled(std::span<const SeriesView> reps, const Options& opt) {
  const std::size_t S = reps.size();
  if (S < 2)
    throw InvalidArgument("gmwm::fit_pooled: " + std::to_string(S) +
                          " replicate(s); expected at least two recordings of the sensor");
  for (std::size_t i = 1; i < S; ++i) {
    if (!(std::abs(reps[i].rate_hz - reps[0].rate_hz) <= 1e-9 * reps[0].rate_hz))
      throw InvalidArgument("gmwm::fit_pooled: " + replicate_name(i) + " is sampled at " +
                            format_number(reps[i].rate_hz) + " Hz and replicate 1 at " +
                            format_number(reps[0].rate_hz) +
                            " Hz; expected one rate for all replicates (resample first)");
    if (!reps[i].unit.empty() && !reps[0].unit.empty() && reps[i].unit != reps[0].unit)
      throw InvalidArgument("gmwm::fit_pooled: " + replicate_name(i) + " is in '" +
                            std::string(reps[i].unit) + "' and replicate 1 in '" +
                            std::string(reps[0].unit) + "'; expected one unit for all replicates");
  }
  PooledData d;
  const auto t0 = Clock::now();
  d.prep.resize(S);
  for (std::size_t i = 0; i < S; ++i) {
    try {
      d.prep[i] = prepare_series(reps[i], opt);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(replicate_name(i) + ": " + e.what());
    }
  }
  d.wv_seconds = seconds_since(t0);
  d.first = opt.first_level;
  d.last.resize(S);
  for (std::size_t i = 0; i < S; ++i) {
    const int J = d.prep[i].wv.levels();
    d.last[i] = opt.last_level == 0 ? J : std::min(opt.last_level, J);
    if (d.first > d.last[i])
      throw InvalidArgument(replicate_name(i) + ": its " + std::to_string(J) +
                            " WV levels end before the first fitted level " +
                            std::to_string(d.first) + "; expected a longer recording");
    d.wvs.push_back(&d.prep[i].wv);
    d.nus.push_back(d.prep[i].wv.variance.segment(d.first - 1, d.last[i] - d.first + 1));
  }
  return d;
}

}  // namespace detail

PooledFit fit_pooled(std::span<const SeriesView> reps, const process::Model& model,
                     const PooledOptions& opt) {
  if (opt.fit.weights == Weights::user || opt.fit.weights == Weights::bootstrap)
    throw InvalidArgument(
        "gmwm::fit_pooled: options.fit.weights = " + std::string(to_string(opt.fit.weights)) +
        "; expected diagonal, optimal, diagonal_eta3, diagonal_ci_width or "
        "identity (each replicate gets its own Ω)");
  if (opt.stationarity_test && opt.stationarity_replicates < 10)
    throw InvalidArgument("gmwm::fit_pooled: options.stationarity_replicates = " +
                          std::to_string(opt.stationarity_replicates) + "; expected at least 10");
  const auto t_start = Clock::now();
  const detail::PooledData d = detail::prepare_pooled(reps, opt.fit);
  PooledFit out = detail::fit_pooled_prepared(d, model, opt, nullptr);
  out.timings.total = seconds_since(t_start);
  out.fit.timings.total = out.timings.total;
  return out;
}

namespace detail {

PooledFit fit_pooled_prepared(const PooledData& d, const process::Model& model,
                              const PooledOptions& opt,
                              const std::vector<Eigen::MatrixXd>* fixed_omegas) {
  const auto t_start = Clock::now();
  const std::size_t S = d.prep.size();
  const auto& prep = d.prep;
  const int first = d.first;
  const auto& last = d.last;
  const auto& wvs = d.wvs;
  const auto& nus = d.nus;
  PooledFit out;
  out.timings.wavelet_variance = d.wv_seconds;
  auto t0 = Clock::now();
  Options single = opt.fit;
  single.ci = Intervals::none;
  single.progress = nullptr;
  out.replicates.resize(S);
  std::vector<std::exception_ptr> errors(S);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t i = 0; i < S; ++i) {
    try {
      out.replicates[i] = detail::fit_prepared(prep[i], model, single);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  std::vector<process::Model> starts;
  for (std::size_t i = 0; i < S; ++i) {
    if (!errors[i] && out.replicates[i].status != Status::numerical_failure)
      starts.push_back(out.replicates[i].model.canonical_order());
  }
  if (starts.empty()) {
    // No replicate can be fitted alone: say why for the first (a short one, usually).
    for (std::size_t i = 0; i < S; ++i) {
      if (!errors[i]) continue;
      try {
        std::rethrow_exception(errors[i]);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument(replicate_name(i) + ": " + e.what());
      }
    }
    throw InvalidArgument("gmwm::fit_pooled: no replicate could be fitted alone");
  }
  out.timings.replicate_fits = seconds_since(t0);

  // First step: each replicate's own one-step weights (or the Ω_i given, e.g. by select()).
  t0 = Clock::now();
  std::vector<Eigen::MatrixXd> omegas(S);
  for (std::size_t i = 0; i < S; ++i) {
    if (fixed_omegas)
      omegas[i] = (*fixed_omegas)[i];
    else if (opt.fit.weights == Weights::identity)
      omegas[i] = Eigen::MatrixXd::Identity(nus[i].size(), nus[i].size());
    else if (opt.fit.weights == Weights::diagonal_ci_width)
      omegas[i] = ci_width_weights(prep[i].wv, first, last[i]);
    else
      omegas[i] = diagonal_weights(prep[i].wv, first, last[i]);
  }
  Stack st = stack(wvs, nus, omegas, first, last);
  Best best = optimise_from(starts, st, opt.fit.max_iterations);
  Fit& f = out.fit;
  if (!std::isfinite(best.objective)) {
    f.status = Status::numerical_failure;
    f.message = "the optimiser produced no finite pooled objective from any replicate's start";
    best.model = starts.front();
  }
  const double eff = prep[0].wv.robust ? prep[0].wv.efficiency : 1.0;
  auto V_of = [&](const process::Model& m) {
    std::vector<Eigen::MatrixXd> v(S);
    for (std::size_t i = 0; i < S; ++i)
      v[i] = model_wv_covariance(m, prep[i].wv.levels(), prep[i].wv.n, first, last[i], eff);
    return v;
  };
  // Second step (MATHS 4.2), as fit() does: Ω_i from V_i at the first-step pooled fit.
  const bool two_step = !fixed_omegas && (opt.fit.weights == Weights::diagonal ||
                                          opt.fit.weights == Weights::optimal);
  if (two_step && f.status == Status::ok) {
    const auto V1 = V_of(best.model);
    bool ok = true;
    for (std::size_t i = 0; i < S; ++i) {
      const auto iw = opt.fit.weights == Weights::diagonal ? inverse_diagonal_weights(V1[i])
                                                           : inverse_weights(V1[i]);
      ok = ok && iw.ok;
      if (iw.ok) omegas[i] = iw.omega;
    }
    if (ok) {
      st = stack(wvs, nus, omegas, first, last);
      Best second = optimise_from({best.model}, st, opt.fit.max_iterations);
      if (std::isfinite(second.objective)) best = std::move(second);
    } else {
      f.status = Status::not_positive_definite;
      f.message =
          "the covariance of a replicate's WV at the first-step fit has a non-positive "
          "diagonal; kept the first-step weights";
    }
  }
  best.model = best.model.canonical_order();
  out.timings.pooled = seconds_since(t0);

  // The pooled estimate as a Fit, with the longest replicate's WV for plots.
  std::size_t longest = 0;
  for (std::size_t i = 1; i < S; ++i)
    if (prep[i].wv.n > prep[longest].wv.n) longest = i;
  const auto& wl = prep[longest].wv;
  f.settings = opt.fit;
  f.settings.progress = nullptr;
  f.seed = opt.fit.seed;
  f.unit = prep[0].unit;
  f.rate_hz = wl.rate_hz;
  f.wv = wl;
  f.first_level = first;
  f.last_level = last[longest];
  f.omega_kind = opt.fit.weights;
  f.objective = weighted_objective(st.nu_hat, best.model.wavelet_variance(st.taus), st.omega);
  f.omega = st.omega;
  f.diagnostics.iterations = best.res.iterations;
  f.diagnostics.termination = best.res.termination;
  f.diagnostics.starts_tried = static_cast<int>(starts.size());
  if (f.status == Status::ok && !best.res.converged) {
    f.status = Status::not_converged;
    f.message = "the optimiser stopped before convergence: " + best.res.termination;
  }
  const process::Model user = detail::user_model(model, wl.rate_hz, opt.fit);
  variance::WaveletVarianceOptions wo;
  wo.levels = wl.levels();
  wo.robust = wl.robust;
  wo.efficiency = wl.robust ? wl.efficiency : 0.6;
  wo.alpha = wl.alpha;
  Options inf_opt = opt.fit;
  if (inf_opt.ci == Intervals::bootstrap) inf_opt.ci = Intervals::asymptotic;  // then resampled
  const std::vector<detail::Absorbed> none;
  detail::InferenceInput in{best.model, user, st.taus, st.nu_hat,     st.omega, st.R,
                            wl,         wo,   first,   last[longest], inf_opt,  none};
  in.covariance = [&](const process::Model& m) { return block_diagonal(V_of(m)); };
  t0 = Clock::now();
  detail::infer(in, f);
  for (std::size_t i = 0; i < S; ++i) {
    const Eigen::VectorXd r =
        nus[i] - f.model.wavelet_variance(std::span<const double>(
                     st.taus.data() + st.offset[i], static_cast<std::size_t>(st.length[i])));
    out.replicate_objectives.push_back(r.dot(omegas[i] * r));
  }

  // Held parameters (at a bound) stay fixed in every refit below.
  std::vector<Eigen::Index> held;
  for (std::size_t i = 0; i < f.parameters.size(); ++i)
    if (f.parameters[i].at_bound) held.push_back(static_cast<Eigen::Index>(i));

  // Intervals by resampling the replicates (METHODS §1.2): B sets of S replicates drawn with
  // replacement, each refitted from θ̂ with the replicates' Ω_i fixed; percentile intervals.
  if (opt.fit.ci == Intervals::bootstrap && f.status != Status::numerical_failure) {
    const int B = opt.fit.bootstrap_replicates;
    const auto p = static_cast<Eigen::Index>(f.parameters.size());
    Eigen::MatrixXd draws = Eigen::MatrixXd::Constant(B, p, kNaN);
    std::vector<std::vector<double>> eng_draws(static_cast<std::size_t>(B));
    std::mutex progress_mutex;
    int done = 0;
#pragma omp parallel for schedule(dynamic, 1)
    for (int b = 0; b < B; ++b) {
      const ProgressTick tick(opt.fit.progress, progress_mutex, done, B, "bootstrap");
      Rng rng = Rng::derive(opt.fit.seed, kStreamResample, static_cast<std::uint64_t>(b));
      std::vector<const variance::WaveletVariance*> wb(S);
      std::vector<Eigen::VectorXd> nb(S);
      std::vector<Eigen::MatrixXd> ob(S);
      std::vector<int> lb(S);
      for (std::size_t i = 0; i < S; ++i) {
        const auto k = static_cast<std::size_t>(rng.uniform() * static_cast<double>(S)) % S;
        wb[i] = wvs[k];
        nb[i] = nus[k];
        ob[i] = omegas[k];
        lb[i] = last[k];
      }
      const Stack sb = stack(wb, nb, ob, first, lb);
      process::Model m(f.model);
      const auto res = detail::optimise(m, sb.taus, sb.nu_hat, sb.R, opt.fit.max_iterations, held);
      if (!res.usable || !m.values().allFinite()) continue;
      draws.row(b) = m.values().transpose();
      for (std::size_t k = 0; k < m.size(); ++k)
        for (const auto& ev : m[k].engineering(f.unit))
          eng_draws[static_cast<std::size_t>(b)].push_back(ev.value);
    }
    std::vector<Eigen::Index> usable;
    for (int b = 0; b < B; ++b)
      if (draws.row(b).allFinite()) usable.push_back(b);
    out.bootstrap_replicates = static_cast<int>(usable.size());
    if (usable.size() < 2) {
      f.status = Status::numerical_failure;
      f.message +=
          (f.message.empty() ? "" : "; ") + std::string("fewer than 2 usable replicate resamples");
    } else {
      Eigen::MatrixXd X(static_cast<Eigen::Index>(usable.size()), p);
      for (std::size_t r = 0; r < usable.size(); ++r)
        X.row(static_cast<Eigen::Index>(r)) = draws.row(usable[r]);
      f.covariance = detail::sample_covariance(X);
      const double a2 = opt.fit.alpha / 2;
      for (Eigen::Index i = 0; i < p; ++i) {
        auto& pe = f.parameters[static_cast<std::size_t>(i)];
        if (pe.at_bound) continue;
        std::vector<double> v(X.col(i).data(), X.col(i).data() + X.rows());
        pe.se = std::sqrt(std::max(f.covariance(i, i), 0.0));
        pe.ci_low = detail::percentile(v, a2);
        pe.ci_high = detail::percentile(v, 1 - a2);
        pe.profile = false;
      }
      for (std::size_t e = 0; e < f.engineering.size(); ++e) {
        std::vector<double> v;
        for (const auto r : usable) {
          const auto& d = eng_draws[static_cast<std::size_t>(r)];
          if (e < d.size()) v.push_back(d[e]);
        }
        if (v.size() < 2) continue;
        double mean = 0, ss = 0;
        for (const double x : v) mean += x / static_cast<double>(v.size());
        for (const double x : v) ss += (x - mean) * (x - mean);
        f.engineering[e].se = std::sqrt(ss / static_cast<double>(v.size() - 1));
        f.engineering[e].ci_low = detail::percentile(v, a2);
        f.engineering[e].ci_high = detail::percentile(v, 1 - a2);
      }
      if (static_cast<int>(usable.size()) < B)
        f.message += (f.message.empty() ? "" : "; ") +
                     std::to_string(B - static_cast<int>(usable.size())) +
                     " replicate resamples failed and were dropped";
    }
  }
  out.timings.intervals = seconds_since(t0);

  // Near-stationarity test (METHODS §1.3): is Q̂ what one process gives at these lengths?
  t0 = Clock::now();
  if (opt.stationarity_test && f.status != Status::numerical_failure) {
    const int B = opt.stationarity_replicates;
    std::vector<double> q(static_cast<std::size_t>(B), kNaN);
    const process::Model truth = f.model;
    std::mutex progress_mutex;
    int done = 0;
#pragma omp parallel for schedule(dynamic, 1)
    for (int b = 0; b < B; ++b) {
      const ProgressTick tick(opt.fit.progress, progress_mutex, done, B, "stationarity");
      std::vector<variance::WaveletVariance> sim(S);
      std::vector<const variance::WaveletVariance*> wb(S);
      std::vector<Eigen::VectorXd> nb(S);
      bool ok = true;
      for (std::size_t i = 0; i < S && ok; ++i) {
        std::vector<double> x(static_cast<std::size_t>(prep[i].wv.n));
        const std::uint64_t seed =
            Rng::derive(opt.fit.seed, kStreamStationarity, static_cast<std::uint64_t>(b) * S + i)();
        truth.simulate(seed, x);
        variance::WaveletVarianceOptions wi = wo;
        wi.levels = prep[i].wv.levels();
        sim[i] = variance::wavelet_variance(x, wi, wl.rate_hz);
        wb[i] = &sim[i];
        nb[i] = sim[i].variance.segment(first - 1, last[i] - first + 1);
        ok = nb[i].allFinite() && (nb[i].array() > 0).all();
      }
      if (!ok) continue;
      // The statistic as the data's was made: the same weights procedure (one-step Ω_i of this
      // draw's WVs, then the second step at its first fit), so that Q* and Q̂ are alike. With the
      // data's Ω_i fixed instead the test was conservative: 1 rejection in 200 sets under H0 at
      // α = 0.05 (B = 19), since the data's two-step Ω adapts to the data and a fixed one does not.
      std::vector<Eigen::MatrixXd> ob(S);
      for (std::size_t i = 0; i < S; ++i) {
        if (fixed_omegas)
          ob[i] = (*fixed_omegas)[i];
        else if (opt.fit.weights == Weights::identity)
          ob[i] = Eigen::MatrixXd::Identity(nb[i].size(), nb[i].size());
        else if (opt.fit.weights == Weights::diagonal_ci_width)
          ob[i] = ci_width_weights(sim[i], first, last[i]);
        else
          ob[i] = diagonal_weights(sim[i], first, last[i]);
      }
      Stack sb = stack(wb, nb, ob, first, last);
      process::Model m(truth);
      auto res = detail::optimise(m, sb.taus, sb.nu_hat, sb.R, opt.fit.max_iterations, held);
      if (!res.usable) continue;
      if (two_step) {
        const auto V1 = V_of(m);
        bool ok2 = true;
        for (std::size_t i = 0; i < S; ++i) {
          const auto iw = opt.fit.weights == Weights::diagonal ? inverse_diagonal_weights(V1[i])
                                                               : inverse_weights(V1[i]);
          ok2 = ok2 && iw.ok;
          if (iw.ok) ob[i] = iw.omega;
        }
        if (!ok2) continue;
        sb = stack(wb, nb, ob, first, last);
        res = detail::optimise(m, sb.taus, sb.nu_hat, sb.R, opt.fit.max_iterations, held);
        if (!res.usable) continue;
      }
      q[static_cast<std::size_t>(b)] =
          weighted_objective(sb.nu_hat, m.wavelet_variance(sb.taus), sb.omega);
    }
    int usable = 0, above = 0;
    for (const double v : q) {
      if (!std::isfinite(v)) continue;
      ++usable;
      above += v >= f.objective;
    }
    auto& t = out.stationarity;
    t.computed = usable > 0;
    t.statistic = f.objective;
    t.replicates = usable;
    t.p_value = (1.0 + above) / (1.0 + usable);
    t.rejected = t.p_value <= opt.fit.alpha;  // B = 19: exactly 1/20 when no Q* reaches Q̂
  }
  out.timings.stationarity = seconds_since(t0);
  out.timings.total = seconds_since(t_start);
  f.timings.total = out.timings.total;
  out.omegas = omegas;
  return out;
}

}  // namespace detail

}  // namespace latent::gmwm
