#include "latent/gmwm/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "bootstrap.hpp"
#include "fit_inference.hpp"
#include "fit_internal.hpp"
#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/gmwm/objective.hpp"
#include "latent/variance/biweight.hpp"
#include "optimiser.hpp"
#include "starting_values.hpp"
#include "timing.hpp"

namespace latent::gmwm {

std::string_view to_string(Weights w) {
  switch (w) {
    case Weights::diagonal:
      return "diagonal";
    case Weights::diagonal_eta3:
      return "diagonal-eta3";
    case Weights::diagonal_ci_width:
      return "diagonal-ci-width";
    case Weights::optimal:
      return "optimal";
    case Weights::bootstrap:
      return "bootstrap";
    case Weights::identity:
      return "identity";
    case Weights::user:
      return "user";
  }
  return "unknown";
}

std::string_view to_string(Intervals c) {
  switch (c) {
    case Intervals::asymptotic:
      return "asymptotic";
    case Intervals::bootstrap:
      return "bootstrap";
    case Intervals::none:
      return "none";
  }
  return "unknown";
}

namespace {

using detail::Clock;
using detail::seconds_since;

// Independent random streams of one fit (Rng::derive(seed, stream, b)).
constexpr std::uint64_t kStreamWeights = 1;  // kStreamIntervals = 2 in fit_inference.cpp

void report(const Options& opt, std::string_view stage, double f) {
  if (opt.progress) opt.progress(stage, f);
}

void validate_options(const Options& opt) {
  if (!(opt.alpha > 0.0 && opt.alpha < 1.0)) {
    throw InvalidArgument("gmwm::fit: options.alpha = " + std::to_string(opt.alpha) +
                          "; expected a value in (0, 1)");
  }
  if (opt.robust && !variance::biweight_efficiency_accepted(opt.efficiency)) {
    throw InvalidArgument("gmwm::fit: robust Gaussian efficiency (options.efficiency) = " +
                          format_number(opt.efficiency) + "; expected a value in [" +
                          format_number(variance::kBiweightMinEfficiency) + ", " +
                          format_number(variance::kBiweightMaxEfficiency) +
                          "], where the biweight estimator is consistent");
  }
  const bool needs_b = opt.weights == Weights::bootstrap || opt.ci == Intervals::bootstrap;
  if (needs_b && opt.bootstrap_replicates < 2) {
    throw InvalidArgument("gmwm::fit: options.bootstrap_replicates = " +
                          std::to_string(opt.bootstrap_replicates) + "; expected at least 2");
  }
  if (opt.max_iterations < 1) {
    throw InvalidArgument("gmwm::fit: options.max_iterations = " +
                          std::to_string(opt.max_iterations) + "; expected at least 1");
  }
}

// Sign of the least-squares slope of x on t: DR's sign, which the WV cannot see (MATHS 9: keep it).
// One vectorised pass over the series instead of four (finiteness, constancy, mean, trend sign):
// at N = 1e7 the separate passes cost half as much as the wavelet variance itself.
struct SeriesScreen {
  bool finite = true;
  bool constant = true;
  double drift_sign = 1.0;  // sign of the least-squares slope (MATHS 4.3: DR keeps its sign)
};

SeriesScreen screen_series(std::span<const double> x) {
  const std::size_t n = x.size();
  const double x0 = x[0];
  const double tbar = (static_cast<double>(n) - 1) / 2;
  // Slope numerator Σ(t − t̄)(x_t − x̄) = Σ(t − t̄)(x_t − x₀) because Σ(t − t̄) = 0; subtracting x₀
  // keeps a large mean from swamping the sum. Only its sign is used.
  double s = 0;
  int bad = 0, differs = 0;
  const double* p = x.data();
#pragma omp simd reduction(+ : s) reduction(| : bad, differs)
  for (std::size_t t = 0; t < n; ++t) {
    const double v = p[t];
    bad |= !(std::abs(v) <= std::numeric_limits<double>::max());
    differs |= v != x0;
    s += (static_cast<double>(t) - tbar) * (v - x0);
  }
  SeriesScreen out;
  out.finite = bad == 0;
  out.constant = differs == 0;
  out.drift_sign = s < 0 ? -1.0 : 1.0;
  return out;
}

// On the log ω² scale of the optimiser a drift that collapsed towards 0 cannot come back
// (∂ν/∂(log ω²) = ω²·ν_DR(1) vanishes), although a non-zero ω may have the lower objective: the
// relative-criterion refinement of a start can collapse it on the way (QN + WN + RW + DR, N = 1e5:
// on 4–6 of 200 series the automatic fit ended above a start at the truth). For each
// weak drift of the fitted (canonical) model, restart it at fractions of the largest ω the WV
// allows (DR alone ≤ ν̂ at every level), the other parameters where they are, and keep a lower
// objective.
void revive_collapsed_drifts(process::Model& m, const std::vector<double>& taus,
                             const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& omega,
                             const Eigen::MatrixXd& R, int max_iterations, double drift_sign,
                             detail::OptimiseResult& result) {
  const auto fixed = detail::held_parameters(m);
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (m[k].code() != "DR" || m[k].size() != 1 || !m[k].has_values()) continue;
    const double w = m[k].values()(0);
    // Weak (< 1 % of ν̂ at every level), not only collapsed (< 1e-6): where the optimiser stops on
    // the way to the collapse depends on the last bits (an ASan build stopped short of the 1e-6
    // level on a series where Release collapsed fully), and a restart that does not lower the
    // objective is simply discarded.
    double w_max = 0;
    if (!(detail::drift_share(m[k], taus, nu_hat, &w_max) < 1e-2) || !std::isfinite(w_max))
      continue;
    double best = weighted_objective(nu_hat, m.wavelet_variance(taus), omega);
    const double sign = w < 0 ? -1.0 : (w > 0 ? 1.0 : drift_sign);
    for (const double frac : {0.3, 0.1, 0.03}) {
      process::Model trial(m);
      Eigen::VectorXd v(1);
      v(0) = sign * frac * w_max;
      trial[k].set_values(v);
      const auto res = detail::optimise(trial, taus, nu_hat, R, max_iterations, fixed);
      const double f = weighted_objective(nu_hat, trial.wavelet_variance(taus), omega);
      if (res.usable && f < best * (1 - 1e-12)) {
        best = f;
        m = std::move(trial);
        result = res;
      }
    }
  }
}

// GMs/AR1s that are white noise over the fitted levels, or share an earlier GM's β
// (degeneracy.hpp): move their variance, then re-optimise the others with them held, so that the
// optimiser does not walk the flat direction (β of a white-noise GM) to the iteration limit and
// the receiving component's value is the optimum of the reduced model. Repeated while the refit
// makes another component degenerate.
void absorb_and_refit(process::Model& m, const std::vector<double>& taus,
                      const Eigen::VectorXd& nu_hat, const Eigen::VectorXd& se,
                      const Eigen::MatrixXd& omega, const Eigen::MatrixXd& R, int max_iterations,
                      double drift_sign, detail::OptimiseResult& result,
                      std::vector<detail::Absorbed>& absorbed) {
  for (std::size_t round = 0; round < m.size(); ++round) {
    const auto now = detail::absorb_degenerate_gms(m, taus, se);
    if (now.empty()) return;
    absorbed.insert(absorbed.end(), now.begin(), now.end());
    process::Model trial(m);
    auto res =
        detail::optimise(trial, taus, nu_hat, R, max_iterations, detail::held_parameters(trial));
    if (!res.usable) {
      // Keep the absorbed point: ν(θ) is within the tolerance of the unabsorbed optimum.
      result.converged = true;
      result.termination = "degenerate components absorbed; refit unusable, absorbed point kept";
      return;
    }
    revive_collapsed_drifts(trial, taus, nu_hat, omega, R, max_iterations, drift_sign, res);
    m = std::move(trial);
    result = res;
  }
}

// A GM absorbed into the WN is a free component again: the start that made it mimic the white
// noise may have kept it from a slow correlation the record does show (WN + RW + 2 GM at N = 2²⁰:
// the absorbed fit put the slow GM's share into the RW, objective 11.56 against 11.48 from a start
// at the truth). Restart it at slow correlation times across the fitted scales (β = 2f/τ_j, its
// WV a tenth of ν̂_j there), the others where they are, and keep a lower objective (the estimator
// is the argmin; a GM the data do not need is then caught by the weak-identification check); the
// result is screened for degeneracies again.
void revive_absorbed_gms(process::Model& m, const std::vector<double>& taus,
                         const Eigen::VectorXd& nu_hat, const Eigen::VectorXd& se,
                         const Eigen::MatrixXd& omega, const Eigen::MatrixXd& R, int max_iterations,
                         double drift_sign, detail::OptimiseResult& result,
                         std::vector<detail::Absorbed>& absorbed) {
  double best = weighted_objective(nu_hat, m.wavelet_variance(taus), omega);
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (m[k].code() != "GM" || !m[k].has_values() ||
        m[k].values()(1) > 1e3 * detail::kAbsorbedVariance) {
      continue;
    }
    const auto into = std::find_if(absorbed.begin(), absorbed.end(), [&](const auto& a) {
      return a.gm == k && a.into != k && m[a.into].code() == "WN";
    });
    if (into == absorbed.end()) continue;
    process::Model best_m;
    detail::OptimiseResult best_res;
    std::vector<detail::Absorbed> best_abs;
    bool improved = false;
    for (std::size_t j = taus.size() / 3; j < taus.size(); j += 2) {
      process::Model trial(m);
      Eigen::VectorXd v(2);
      v(0) = 2.0 * m.rate_hz() / taus[j];
      v(1) = 0.1 * nu_hat(static_cast<Eigen::Index>(j));
      trial[k].set_values(v);
      Eigen::VectorXd w = trial[into->into].values();  // give back the variance it had absorbed
      w(0) = std::max(w(0) - into->variance, 0.5 * w(0));
      trial[into->into].set_values(w);
      auto res =
          detail::optimise(trial, taus, nu_hat, R, max_iterations, detail::held_parameters(trial));
      if (!res.usable) continue;
      std::vector<detail::Absorbed> abs;
      absorb_and_refit(trial, taus, nu_hat, se, omega, R, max_iterations, drift_sign, res, abs);
      const double f = weighted_objective(nu_hat, trial.wavelet_variance(taus), omega);
      if (f < best * (1 - 1e-9) && trial[k].values()(1) > 1e3 * detail::kAbsorbedVariance) {
        best = f;
        best_m = std::move(trial);
        best_res = res;
        best_abs = std::move(abs);
        improved = true;
      }
    }
    if (!improved) continue;
    m = std::move(best_m);
    result = best_res;
    absorbed.erase(into);
    absorbed.insert(absorbed.end(), best_abs.begin(), best_abs.end());
  }
}

// Re-indexes absorption records after m.canonical_order() (perm = m.canonical_permutation()).
void reindex(std::vector<detail::Absorbed>& absorbed, const std::vector<std::size_t>& perm) {
  auto pos = [&](std::size_t k) {
    return static_cast<std::size_t>(std::find(perm.begin(), perm.end(), k) - perm.begin());
  };
  for (auto& a : absorbed) {
    a.gm = pos(a.gm);
    a.into = pos(a.into);
  }
}

Fit fit_impl(const variance::WaveletVariance& wv, const process::Model& model_in,
             const Options& opt, double drift_sign, std::string unit, Clock::time_point t_start,
             double wv_seconds) {
  validate_options(opt);
  if (model_in.size() == 0) throw InvalidArgument("gmwm::fit: model is empty; expected a process");
  model_in.require_identifiable();
  const int J = wv.levels();
  const int first = opt.first_level;
  const int last = opt.last_level == 0 ? J : opt.last_level;
  if (first < 1 || last > J || first > last) {
    throw InvalidArgument("gmwm::fit: levels " + std::to_string(first) + ".." +
                          std::to_string(last) +
                          " requested; expected 1 ≤ first ≤ last ≤ J = " + std::to_string(J));
  }
  const int L = last - first + 1;
  const auto p = static_cast<int>(model_in.parameter_count());
  if (p > L) {
    throw InvalidArgument("gmwm::fit: model '" + model_in.to_string() + "' has " +
                          std::to_string(p) + " parameters but only " + std::to_string(L) +
                          " WV levels are fitted (series of " + std::to_string(wv.n) +
                          " samples); expected at most " + std::to_string(L) +
                          " parameters: use a longer series or a smaller model");
  }
  const Eigen::VectorXd nu_hat = wv.variance.segment(first - 1, L);
  if (!nu_hat.allFinite() || (nu_hat.array() <= 0.0).any()) {
    if ((nu_hat.array() == 0.0).all()) {
      throw InvalidArgument("gmwm::fit: the series is constant (every wavelet variance is 0)");
    }
    throw InvalidArgument(
        "gmwm::fit: the wavelet variance has a zero or non-finite level; "
        "expected positive values at every fitted level");
  }
  if (opt.use_start && !model_in.has_values()) {
    throw InvalidArgument("gmwm::fit: options.use_start is set but model '" + model_in.to_string() +
                          "' has no values");
  }
  if (opt.weights == Weights::user &&
      (opt.omega.rows() != L || opt.omega.cols() != L || !opt.omega.allFinite())) {
    throw InvalidArgument("gmwm::fit: options.omega is " + std::to_string(opt.omega.rows()) + "x" +
                          std::to_string(opt.omega.cols()) + "; expected a finite " +
                          std::to_string(L) + "x" + std::to_string(L) + " matrix");
  }
  const bool full_two_step = opt.weights == Weights::optimal || opt.weights == Weights::bootstrap;
  if ((full_two_step || opt.ci == Intervals::bootstrap) && wv.n < 4) {
    throw InvalidArgument("gmwm::fit: wv.n = " + std::to_string(wv.n) +
                          "; the series length is needed for the optimal/bootstrap weights and "
                          "bootstrap intervals");
  }

  Fit out;
  out.settings = opt;
  out.settings.progress = nullptr;
  out.seed = opt.seed;
  out.unit = std::move(unit);
  out.rate_hz = wv.rate_hz;
  out.wv = wv;
  out.first_level = first;
  out.last_level = last;
  out.omega_kind = opt.weights;
  out.timings.wavelet_variance = wv_seconds;

  const process::Model user = detail::user_model(model_in, wv.rate_hz, opt);
  const process::Model canonical0 = user.canonical_order();

  std::vector<double> taus(static_cast<std::size_t>(L));
  for (int i = 0; i < L; ++i) taus[static_cast<std::size_t>(i)] = wv.scales(first - 1 + i);

  // First-step weights.
  auto t0 = Clock::now();
  Eigen::MatrixXd omega;
  switch (opt.weights) {
    case Weights::identity:
      omega = Eigen::MatrixXd::Identity(L, L);
      break;
    case Weights::user:
      omega = 0.5 * (opt.omega + opt.omega.transpose());
      break;
    case Weights::diagonal_ci_width:
      omega = ci_width_weights(wv, first, last);
      break;
    default:
      omega = diagonal_weights(wv, first, last);
  }
  Eigen::MatrixXd R = detail::residual_matrix(omega);
  out.timings.weights += seconds_since(t0);

  // Starting values (MATHS 4.3): refine each candidate on the relative criterion, then keep the
  // best few by the weighted objective and optimise those.
  t0 = Clock::now();
  report(opt, "starting_values", 0.0);
  std::vector<process::Model> starts;
  if (opt.use_start) {
    starts.push_back(canonical0);
  } else {
    const Eigen::MatrixXd R_rel = nu_hat.cwiseInverse().asDiagonal();
    auto cands = detail::starting_candidates(canonical0, taus, nu_hat, drift_sign);
    for (auto& c : cands) {
      process::Model refined(c);
      detail::optimise(refined, taus, nu_hat, R_rel, 200);
      starts.push_back(std::move(refined));
      starts.push_back(std::move(c));
    }
  }
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    const double f = weighted_objective(nu_hat, starts[s].wavelet_variance(taus), omega);
    ranked.emplace_back(std::isfinite(f) ? f : std::numeric_limits<double>::infinity(), s);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  out.diagnostics.starts_tried = static_cast<int>(starts.size());
  out.timings.starting_values = seconds_since(t0);

  t0 = Clock::now();
  report(opt, "optimise", 0.0);
  const std::size_t n_polish = std::min<std::size_t>(ranked.size(), 3);
  process::Model best;
  detail::OptimiseResult best_res;
  double best_f = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < n_polish; ++r) {
    process::Model m(starts[ranked[r].second]);
    const auto res = detail::optimise(m, taus, nu_hat, R, opt.max_iterations);
    const double f = weighted_objective(nu_hat, m.wavelet_variance(taus), omega);
    if (res.usable && f < best_f) {
      best_f = f;
      best = std::move(m);
      best_res = res;
      out.diagnostics.start_objective = ranked[r].first;
    }
  }
  if (!std::isfinite(best_f)) {
    out.status = Status::numerical_failure;
    out.message = "the optimiser produced no finite objective from any start";
    best = starts[ranked.front().second];
  } else {
    revive_collapsed_drifts(best, taus, nu_hat, omega, R, opt.max_iterations, drift_sign, best_res);
  }
  best = best.canonical_order();
  // Standard errors of ν̂ at the fitted levels: the yardstick of the white-noise test.
  const Eigen::VectorXd se = detail::wv_standard_errors(wv, first, last);
  std::vector<detail::Absorbed> absorbed;
  if (out.status == Status::ok) {
    absorb_and_refit(best, taus, nu_hat, se, omega, R, opt.max_iterations, drift_sign, best_res,
                     absorbed);
  }
  out.timings.optimise += seconds_since(t0);

  // Second step (MATHS 4.2): Ω = V̂⁻¹ at the first-step fit, then re-estimate. The diagonal Ω
  // takes the diagonal of the analytic V̂ at the first-step fit (MATHS 4.2 allows either source):
  // the first step's η₃ weights 1/Var̂ = η/(2ν̂²) are correlated with ν̂ itself, so the levels that
  // came out low get more weight and the fit is pulled down. With WN + AR1(φ = 0.99) at N = 1e5
  // (R = 200) that one-step bias is 0.5 SD of φ̂ and its interval covers 0.89; two-step: bias
  // 0.2 SD, coverage 0.94 (docs/validation.md). A WV without its series length (wv.n < 4) keeps
  // the one-step weights.
  const bool two_step = full_two_step || (opt.weights == Weights::diagonal && wv.n >= 4);
  const double eff = wv.robust ? wv.efficiency : 1.0;
  variance::WaveletVarianceOptions wv_opt;
  wv_opt.levels = J;
  wv_opt.robust = wv.robust;
  wv_opt.efficiency = wv.robust ? wv.efficiency : 0.6;
  wv_opt.alpha = wv.alpha;
  if (two_step && out.status == Status::ok) {
    t0 = Clock::now();
    report(opt, "weights", 0.0);
    Eigen::MatrixXd V1;
    if (opt.weights != Weights::bootstrap) {  // optimal and diagonal: analytic V at θ̃
      V1 = model_wv_covariance(best, J, wv.n, first, last, eff);
    } else {
      const auto draws = detail::parametric_bootstrap(
          best, opt.bootstrap_replicates, opt.seed, kStreamWeights, wv.n, wv_opt, first, last,
          nullptr, opt.max_iterations, opt.threads, opt.progress, "weights");
      V1 = detail::sample_covariance(draws.wv);
    }
    const auto iw =
        opt.weights == Weights::diagonal ? inverse_diagonal_weights(V1) : inverse_weights(V1);
    out.diagnostics.omega_regularised = iw.regularised;
    out.diagnostics.omega_condition = iw.condition;
    if (!iw.ok) {
      out.status = Status::not_positive_definite;
      out.message =
          "the covariance of the WV at the first-step fit has a non-positive diagonal; "
          "kept the first-step (η₃) diagonal weights";
    } else {
      omega = iw.omega;
      R = detail::residual_matrix(omega);
    }
    out.timings.weights += seconds_since(t0);
    t0 = Clock::now();
    if (iw.ok) {
      process::Model m(best);
      auto res =
          detail::optimise(m, taus, nu_hat, R, opt.max_iterations, detail::held_parameters(m));
      if (res.usable) {
        revive_collapsed_drifts(m, taus, nu_hat, omega, R, opt.max_iterations, drift_sign, res);
        reindex(absorbed, m.canonical_permutation());
        best = m.canonical_order();
        best_res = res;
      }
    }
    out.timings.optimise += seconds_since(t0);
  }
  // A GM that is white noise over the fitted levels, or a second GM with the same β: only the sum
  // of the variances is identified, so give it to the other component and refit the rest.
  if (out.status == Status::ok || out.status == Status::not_positive_definite) {
    t0 = Clock::now();
    absorb_and_refit(best, taus, nu_hat, se, omega, R, opt.max_iterations, drift_sign, best_res,
                     absorbed);
    revive_absorbed_gms(best, taus, nu_hat, se, omega, R, opt.max_iterations, drift_sign, best_res,
                        absorbed);
    reindex(absorbed, best.canonical_permutation());
    best = best.canonical_order();
    out.timings.optimise += seconds_since(t0);
  }
  out.objective = weighted_objective(nu_hat, best.wavelet_variance(taus), omega);
  out.omega = omega;
  out.diagnostics.iterations = best_res.iterations;
  out.diagnostics.termination = best_res.termination;
  if (out.status == Status::ok && !best_res.converged) {
    out.status = Status::not_converged;
    out.message = "the optimiser stopped before convergence: " + best_res.termination;
  }

  // Inference (MATHS 4.4, 4.5).
  t0 = Clock::now();
  report(opt, "inference", 0.0);
  detail::InferenceInput in{best, user,   taus,  nu_hat, omega, R,
                            wv,   wv_opt, first, last,   opt,   absorbed};
  detail::infer(in, out);
  out.timings.inference = seconds_since(t0);
  out.timings.total = seconds_since(t_start);
  report(opt, "inference", 1.0);
  return out;
}

}  // namespace

Fit fit(const variance::WaveletVariance& wv, const process::Model& model, const Options& opt) {
  const auto t0 = Clock::now();
  if (wv.levels() < 1 || wv.variance.size() != wv.levels()) {
    throw InvalidArgument("gmwm::fit: the wavelet variance has " +
                          std::to_string(wv.variance.size()) + " values for " +
                          std::to_string(wv.levels()) + " scales; expected at least one level");
  }
  return fit_impl(wv, model, opt, 1.0, "", t0, 0.0);
}

namespace detail {

process::Model user_model(const process::Model& model, double rate_hz, const Options& opt) {
  process::Model user(model);
  user.set_rate_hz(rate_hz);
  if (opt.imu_constraints) {
    for (std::size_t k = 0; k < user.size(); ++k) {
      const auto info = user[k].parameter_info();
      for (std::size_t i = 0; i < info.size(); ++i) {
        if ((info[i].name == "phi" || info[i].name == "theta") &&
            user[k].domain(i) == process::Domain::correlation) {
          user[k].set_domain(i, process::Domain::unit);
        }
      }
    }
  }
  return user;
}

PreparedSeries prepare_series(const SeriesView& x, const Options& opt) {
  const auto t0 = Clock::now();
  require_valid_rate(x.rate_hz, "gmwm::fit: series rate_hz");
  if (x.samples.size() < 4) {
    require_finite(x.samples, "gmwm::fit: series");
    throw InvalidArgument("gmwm::fit: series has " + std::to_string(x.samples.size()) +
                          " samples; expected at least 4 (and enough levels for the model)");
  }
  const SeriesScreen screen = screen_series(x.samples);
  if (!screen.finite) require_finite(x.samples, "gmwm::fit: series");  // throws, naming the sample
  if (screen.constant) {
    throw InvalidArgument("gmwm::fit: series is constant (every sample = " +
                          std::to_string(x.samples[0]) + "); expected a varying signal");
  }
  validate_options(opt);
  variance::WaveletVarianceOptions wo;
  wo.levels = opt.levels;
  wo.robust = opt.robust;
  wo.efficiency = opt.efficiency;
  wo.alpha = opt.alpha;
  report(opt, "wavelet_variance", 0.0);
  PreparedSeries s;
  s.wv = variance::wavelet_variance(x.samples, wo, x.rate_hz);
  s.drift_sign = screen.drift_sign;
  s.unit = std::string(x.unit);
  s.wv_seconds = seconds_since(t0);
  return s;
}

Fit fit_prepared(const PreparedSeries& s, const process::Model& model, const Options& opt) {
  const auto t0 = Clock::now() - std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(s.wv_seconds));
  return fit_impl(s.wv, model, opt, s.drift_sign, s.unit, t0, s.wv_seconds);
}

}  // namespace detail

Fit fit(const SeriesView& x, const process::Model& model, const Options& opt) {
  return detail::fit_prepared(detail::prepare_series(x, opt), model, opt);
}

Fit fit(std::span<const double> x, const process::Model& model, const Options& opt,
        double rate_hz) {
  SeriesView v;
  v.samples = x;
  v.rate_hz = rate_hz;
  return fit(v, model, opt);
}

}  // namespace latent::gmwm
