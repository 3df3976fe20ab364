#include "latent/gmwm/select.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <string>

#include <omp.h>

#include "bootstrap.hpp"
#include "degeneracy.hpp"
#include "fit_internal.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "optimiser.hpp"
#include "optimism.hpp"
#include "select_internal.hpp"
#include "timing.hpp"

namespace latent::gmwm {
namespace {

using detail::Clock;
using detail::seconds_since;

// Random streams of a selection (fit() uses 1 and 2 for its own).
constexpr std::uint64_t kStreamOptimism = 11;
constexpr std::uint64_t kStreamEquivalence = 12;

void validate(const SelectOptions& o) {
  if (o.optimism == Optimism::bootstrap && o.optimism_replicates < 10)
    throw InvalidArgument("gmwm::select: options.optimism_replicates = " +
                          std::to_string(o.optimism_replicates) + "; expected at least 10");
  if (o.equivalence_draws < 100)
    throw InvalidArgument("gmwm::select: options.equivalence_draws = " +
                          std::to_string(o.equivalence_draws) + "; expected at least 100");
  if (o.fit.weights == Weights::user)
    throw InvalidArgument(
        "gmwm::select: options.fit.weights = user; the candidates share the Ω of the maximal "
        "model's fit, so choose how that fit weights (diagonal, optimal, ...)");
}

// The fit's model in canonical order (so that results do not depend on the order of the
// components, to the last bit), and the indices of its parameters that the fit left free (not at
// a bound, not held).
struct CanonicalFit {
  process::Model model;
  std::vector<Eigen::Index> free, held;
};
CanonicalFit canonical_fit(const Fit& f) {
  CanonicalFit c{f.model.canonical_order(), {}, {}};
  const auto perm = f.model.canonical_permutation();
  Eigen::Index j = 0;
  for (std::size_t k = 0; k < perm.size(); ++k) {
    const auto off = f.model.parameter_offset(perm[k]);
    for (std::size_t i = 0; i < f.model[perm[k]].size(); ++i, ++j)
      (f.parameters[off + i].at_bound ? c.held : c.free).push_back(j);
  }
  return c;
}

struct Scored {
  Candidate c;
  Eigen::MatrixXd H;  // ∂ν(θ̂)/∂ν̂ over the fitted levels
  Eigen::VectorXd r;  // ν̂ − ν(θ̂)
};

}  // namespace

std::string_view to_string(Criterion c) {
  return c == Criterion::wvic ? "wvic" : "smallest-adequate";
}
std::string_view to_string(Optimism o) {
  return o == Optimism::asymptotic ? "asymptotic" : "bootstrap";
}

std::string structure_key(const process::Model& m) {
  const process::Model c = m.canonical_order();
  std::string s;
  for (std::size_t k = 0; k < c.size(); ++k) s += (k ? "+" : "") + std::string(c[k].code());
  return s;
}

std::vector<process::Model> sub_models(const process::Model& maximal) {
  if (maximal.size() < 2)
    throw InvalidArgument("gmwm::select: maximal model '" + maximal.to_string() + "' has " +
                          std::to_string(maximal.size()) +
                          " component; expected at least two (nothing to select among)");
  maximal.require_identifiable();
  // Codes in order of first appearance, with their multiplicities.
  std::vector<std::string> codes;
  std::map<std::string, int> count;
  for (std::size_t k = 0; k < maximal.size(); ++k) {
    const std::string code(maximal[k].code());
    if (count[code]++ == 0) codes.push_back(code);
  }
  double total = 1;
  for (const auto& c : codes) total *= count[c] + 1;
  total -= 1;
  if (total > static_cast<double>(kMaxCandidates))
    throw InvalidArgument("gmwm::select: maximal model '" + maximal.to_string() + "' has " +
                          format_number(total) + " sub-models; expected at most " +
                          std::to_string(kMaxCandidates) + " (use fewer components)");
  std::vector<process::Model> out;
  std::vector<int> take(codes.size(), 0);
  for (;;) {
    // Next combination (mixed radix, last code fastest).
    std::size_t d = codes.size();
    while (d > 0) {
      --d;
      if (take[d] < count[codes[d]]) {
        ++take[d];
        break;
      }
      take[d] = 0;
      if (d == 0) return out;
    }
    // The first take[code] components of each code, in the maximal model's order.
    std::map<std::string, int> used;
    std::string text;
    for (std::size_t k = 0; k < maximal.size(); ++k) {
      const std::string code(maximal[k].code());
      const auto ci =
          static_cast<std::size_t>(std::find(codes.begin(), codes.end(), code) - codes.begin());
      if (used[code] >= take[ci]) continue;
      ++used[code];
      text += (text.empty() ? "" : "+") + code;
    }
    out.push_back(process::Model::parse(text));
  }
}

namespace detail {

// "GM[2] is a random walk over the fitted levels (...)" for the first GM/AR1 of m that
// random_walk_equivalent() calls a RW, "" if none.
std::string random_walk_like(const process::Model& m, std::span<const double> taus,
                             const Eigen::VectorXd& se) {
  int index = 0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const std::string code(m[k].code());
    if (code != "GM" && code != "AR1") continue;
    ++index;
    const auto eq = random_walk_equivalent(m[k], taus, se);
    if (eq.visible && eq.max_deviation <= kWhiteNoiseDeviation)
      return code + "[" + std::to_string(index) +
             "] is a random walk over the fitted levels (its " + "WV within " +
             sci(eq.max_deviation) +
             " standard errors of a RW's at every level): the candidate with a RW in its place "
             "says the same";
  }
  return "";
}

std::vector<StandIn> stand_ins(const std::vector<Candidate>& c, const process::Model& maximal,
                               double alpha, std::span<const double> taus,
                               const std::function<bool(std::size_t, std::size_t)>& equivalent) {
  auto count = [](const process::Model& m) {
    std::map<std::string, int> n;
    for (std::size_t k = 0; k < m.size(); ++k) ++n[std::string(m[k].code())];
    return n;
  };
  const auto n_max = count(maximal);
  std::map<std::string, std::size_t> by_key;
  for (std::size_t i = 0; i < c.size(); ++i) by_key.emplace(structure_key(c[i].model), i);
  // Fewest parameters first, and a stand-in is never the smaller candidate of another: each
  // stand-in names a candidate that is equivalent to it (or adequate) directly. Chains of
  // "equivalent" steps are not transitive; on the ADIS16405 gyros they led, step by step, to
  // candidates 15–22 WVIC units worse than the first and rejected by their J-test.
  std::vector<std::size_t> by_size(c.size());
  std::iota(by_size.begin(), by_size.end(), 0);
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](std::size_t a, std::size_t b) { return c[a].parameters < c[b].parameters; });
  std::vector<bool> flagged(c.size(), false);
  std::vector<StandIn> out;
  for (const std::size_t i : by_size) {
    const process::Model& m = c[i].model;
    if (!c[i].eligible || !std::isfinite(c[i].criterion) || !m.has_values()) continue;
    // The GM/AR1 components by their lag-one correlation φ (a GM's is e^{−βΔt}).
    std::size_t fastest = m.size(), slowest = m.size();
    double phi_fast = 0, phi_slow = 0;
    for (std::size_t k = 0; k < m.size(); ++k) {
      const std::string code(m[k].code());
      if (code != "GM" && code != "AR1") continue;
      const double v = m[k].values()(0);
      const double phi = code == "GM" ? std::exp(-v / m[k].rate_hz()) : v;
      if (fastest == m.size() || std::abs(phi) < std::abs(phi_fast)) fastest = k, phi_fast = phi;
      if (slowest == m.size() || phi > phi_slow) slowest = k, phi_slow = phi;
    }
    if (fastest == m.size()) continue;
    const auto n = count(m);
    for (const auto& [target, k] : {std::pair<std::string, std::size_t>{"WN", fastest},
                                    std::pair<std::string, std::size_t>{"RW", slowest}}) {
      const auto have = n.find(target);
      const auto allowed = n_max.find(target);
      if (allowed == n_max.end() || (have != n.end() && have->second >= allowed->second)) continue;
      std::string text = target;
      for (std::size_t q = 0; q < m.size(); ++q)
        if (q != k) text += "+" + std::string(m[q].code());
      const auto it = by_key.find(structure_key(process::Model::parse(text)));
      if (it == by_key.end()) continue;
      const std::size_t twin = it->second;
      std::size_t j = twin;
      // The smaller candidate may be at a bound with a component collapsed (a DR next to it,
      // say): its fit is then that of the candidate without the collapsed components, which must
      // be in the list and eligible. Otherwise no stand-in is declared (pointing at a candidate
      // that can never be selected would let a chain of them exclude every good candidate).
      if (!c[j].eligible && c[j].status == Status::at_bound && c[j].model.has_values()) {
        const Eigen::MatrixXd wv = c[j].model.wavelet_variance_components(taus);
        const Eigen::VectorXd total = wv.rowwise().sum();
        std::string kept;
        for (std::size_t q = 0; q < c[j].model.size(); ++q) {
          const auto col = wv.col(static_cast<Eigen::Index>(q));
          // As the fit's "negligible at every fitted level (< 1e-6 of the WV)".
          if ((col.array().abs() < 1e-6 * total.array().abs()).all()) continue;
          kept += (kept.empty() ? "" : "+") + std::string(c[j].model[q].code());
        }
        if (kept.empty()) continue;
        const auto r = by_key.find(structure_key(process::Model::parse(kept)));
        if (r == by_key.end()) continue;
        j = r->second;
      }
      if (!c[j].eligible || flagged[j] || !std::isfinite(c[j].criterion)) continue;
      const bool adequate = c[j].j_test.computed && c[j].j_test.p_value > alpha;
      if (!adequate && !equivalent(j, i)) continue;
      const std::string code(m[k].code());
      int index = 0;
      for (std::size_t q = 0; q <= k; ++q) index += m[q].code() == code;
      flagged[i] = true;
      out.push_back({i, j,
                     code + "[" + std::to_string(index) + "] stands in for a " + target +
                         ": the candidate with a " + target + " in its place (" + c[twin].text +
                         ", one parameter fewer" +
                         (j == twin ? std::string() : "; at a bound, it is " + c[j].text) + ") " +
                         (adequate ? "passes the J-test (p = " + sci(c[j].j_test.p_value) + ")"
                                   : std::string("is not distinguishable from this one"))});
      break;
    }
  }
  return out;
}

std::vector<std::size_t> rank_candidates(std::vector<Candidate>& c) {
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::string> keys(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) keys[i] = structure_key(c[i].model);
  // By criterion (a non-finite one last), ties by structure.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double ca = c[a].criterion, cb = c[b].criterion;
    const bool fa = std::isfinite(ca), fb = std::isfinite(cb);
    if (fa != fb) return fa;
    if (fa && ca != cb) return ca < cb;
    return keys[a] < keys[b];
  });
  std::vector<Candidate> ranked;
  ranked.reserve(c.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    ranked.push_back(std::move(c[order[r]]));
    ranked.back().rank = static_cast<int>(r + 1);
  }
  c = std::move(ranked);
  return order;
}

std::size_t choose_candidate(const std::vector<Candidate>& ranked, const SelectOptions& opt,
                             std::string& message) {
  // A stand-in is replaced by the smaller candidate it stands in for (followed while that one is
  // a stand-in too; each step has fewer parameters, so the chain ends).
  auto follow = [&](std::size_t i) {
    for (std::size_t step = 0; step < ranked.size() && !ranked[i].stands_in_for.empty(); ++step) {
      const auto it = std::find_if(ranked.begin(), ranked.end(), [&](const Candidate& c) {
        return c.text == ranked[i].stands_in_for;
      });
      if (it == ranked.end()) break;
      i = static_cast<std::size_t>(it - ranked.begin());
    }
    return i;
  };
  std::size_t sel = ranked.size();
  for (std::size_t i = 0; i < ranked.size() && sel == ranked.size(); ++i) {
    if (ranked[i].eligible) sel = i;
    if (!ranked[i].stands_in_for.empty() && ranked[follow(i)].eligible) sel = follow(i);
  }
  if (sel == ranked.size()) {
    sel = 0;
    message += std::string(message.empty() ? "" : "; ") +
               "no candidate fitted without a degeneracy or a failure; the smallest criterion (" +
               ranked[0].text + ") is reported";
  }
  if (opt.criterion == Criterion::smallest_adequate) {
    std::size_t best = ranked.size();
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      const auto& c = ranked[i];
      if (!c.eligible || !c.j_test.computed || !(c.j_test.p_value > opt.fit.alpha)) continue;
      if (best == ranked.size() || c.parameters < ranked[best].parameters) best = i;
    }
    if (best != ranked.size()) {
      sel = best;
    } else {
      message += std::string(message.empty() ? "" : "; ") +
                 "no candidate passes the J-test at α = " + format_number(opt.fit.alpha) +
                 "; selected by the criterion instead";
    }
  }
  return sel;
}

}  // namespace detail

Selection select(const SeriesView& x, const process::Model& maximal, const SelectOptions& opt) {
  const auto t_start = Clock::now();
  validate(opt);
  const auto models = sub_models(maximal);
  Selection out;
  out.settings = opt;
  out.settings.fit.progress = nullptr;
  auto report = [&](std::string_view stage, double f) {
    if (opt.fit.progress) opt.fit.progress(stage, f);
  };

  const detail::PreparedSeries prep = detail::prepare_series(x, opt.fit);
  out.timings.wavelet_variance = prep.wv_seconds;

  // The maximal model gives Ω (shared by every candidate, so that their objectives compare) and V.
  auto t0 = Clock::now();
  Options max_opt = opt.fit;
  max_opt.ci = Intervals::none;
  max_opt.progress = nullptr;
  out.maximal = detail::fit_prepared(prep, maximal, max_opt);
  out.omega = out.maximal.omega;
  out.wv_covariance = out.maximal.wv_covariance;
  out.timings.maximal = seconds_since(t0);
  const int first = out.maximal.first_level, last = out.maximal.last_level;
  // J/dof > 20: far beyond what a correct model gives even at N = 1e6 with a slightly wrong
  // catalogue model (J/dof ≈ 2–10 for the ADIS16405 gyros, docs/validation.md).
  if (const auto& jt = out.maximal.j_test; jt.computed && jt.statistic > 20.0 * jt.dof)
    out.message = "the maximal model misses the data (J = " + format_number(jt.statistic) + " on " +
                  std::to_string(jt.dof) +
                  " dof): every candidate is ranked against a model that does not fit; check the "
                  "WV plot, the levels (--levels) or the maximal model";
  const int L = last - first + 1;
  if (out.wv_covariance.rows() != L)
    throw InvalidArgument("gmwm::select: the maximal model's fit gave no WV covariance (" +
                          std::string(latent::to_string(out.maximal.status)) +
                          "); expected a usable fit of '" + maximal.to_string() + "'");
  const Eigen::VectorXd nu_hat = prep.wv.variance.segment(first - 1, L);
  std::vector<double> taus(static_cast<std::size_t>(L));
  for (int i = 0; i < L; ++i) taus[static_cast<std::size_t>(i)] = prep.wv.scales(first - 1 + i);

  // Bootstrap optimism: the same B series (from the maximal fit) for every candidate.
  t0 = Clock::now();
  Eigen::MatrixXd nu_star;
  if (opt.optimism == Optimism::bootstrap) {
    variance::WaveletVarianceOptions wo;
    wo.levels = prep.wv.levels();
    wo.robust = prep.wv.robust;
    wo.efficiency = prep.wv.robust ? prep.wv.efficiency : 0.6;
    wo.alpha = prep.wv.alpha;
    nu_star = detail::parametric_bootstrap(
                  out.maximal.model.canonical_order(), opt.optimism_replicates, opt.fit.seed,
                  kStreamOptimism, prep.wv.n, wo, first, last, nullptr, opt.fit.max_iterations,
                  opt.fit.threads, opt.fit.progress, "optimism_bootstrap")
                  .wv;
  }
  const Eigen::MatrixXd R = detail::residual_matrix(out.omega);

  // A GM/AR1 that a RW matches at every fitted level (degeneracy.hpp) makes its candidate the
  // same as the one with a RW in its place, when the maximal model has a RW.
  const Eigen::VectorXd se = detail::wv_standard_errors(prep.wv, first, last);
  bool rw_in_maximal = false;
  for (std::size_t k = 0; k < maximal.size(); ++k) rw_in_maximal |= maximal[k].code() == "RW";

  Options cand_opt = opt.fit;
  cand_opt.weights = Weights::user;
  cand_opt.omega = out.omega;
  cand_opt.ci = Intervals::none;
  cand_opt.progress = nullptr;
  std::vector<Scored> scored(models.size());
  std::vector<std::exception_ptr> errors(models.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  const int threads = opt.fit.threads > 0 ? opt.fit.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t i = 0; i < models.size(); ++i) {
    try {
      auto& s = scored[i];
      const Fit f = detail::fit_prepared(prep, models[i], cand_opt);
      auto& c = s.c;
      c.model = f.model;
      c.text = models[i].to_string();
      c.parameters = static_cast<int>(f.parameters.size());
      c.objective = f.objective;
      c.j_test = f.j_test;
      c.status = f.status;
      c.message = f.message;
      c.degenerate = std::any_of(f.parameters.begin(), f.parameters.end(),
                                 [](const ParameterEstimate& p) { return p.at_bound; });
      if (rw_in_maximal && !c.degenerate) {
        const std::string slow = detail::random_walk_like(f.model, taus, se);
        if (!slow.empty()) {
          c.degenerate = true;
          c.message += (c.message.empty() ? "" : "; ") + slow;
        }
      }
      c.eligible = c.status == Status::ok && !c.degenerate;
      const CanonicalFit cf = canonical_fit(f);
      s.H = detail::hat_matrix(cf.model, taus, nu_hat, out.omega, cf.free).H;
      s.r = nu_hat - cf.model.wavelet_variance(taus);
      if (opt.optimism == Optimism::asymptotic) {
        c.optimism = detail::asymptotic_optimism(s.H, out.omega, out.wv_covariance);
      } else {
        const auto B = nu_star.rows();
        Eigen::MatrixXd fitted_star(B, L);
        for (Eigen::Index b = 0; b < B; ++b) {
          process::Model m(cf.model);
          const Eigen::VectorXd nu_b = nu_star.row(b).transpose();
          detail::optimise(m, taus, nu_b, R, opt.fit.max_iterations, cf.held);
          fitted_star.row(b) = m.wavelet_variance(taus).transpose();
        }
        c.optimism = detail::bootstrap_optimism(nu_star, fitted_star, out.omega);
      }
      c.criterion = c.objective + c.optimism;
      if (!std::isfinite(c.criterion)) c.eligible = false;
    } catch (...) {
      errors[i] = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    report("candidates", static_cast<double>(done) / static_cast<double>(models.size()));
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);

  // Equivalence of two candidates: resample ν̂ ~ N(ν̂, V), each candidate's objective linearised
  // at its estimate; candidate a is equivalent to b when the lower α/2 quantile of a's WVIC minus
  // b's is ≤ 0.
  const Eigen::MatrixXd E = detail::gaussian_draws(out.wv_covariance, opt.equivalence_draws,
                                                   opt.fit.seed, kStreamEquivalence);
  std::vector<Eigen::VectorXd> lin(models.size());
  auto linearised = [&](std::size_t i) -> const Eigen::VectorXd& {
    if (lin[i].size() == 0)
      lin[i] = detail::linearised_objectives(scored[i].r, scored[i].H, out.omega, E);
    return lin[i];
  };
  auto equivalent = [&](std::size_t a, std::size_t b) {
    const Candidate &ca = scored[a].c, &cb = scored[b].c;
    const Eigen::VectorXd d = (linearised(a) - linearised(b)).array() + (ca.optimism - cb.optimism);
    std::vector<double> dv(d.data(), d.data() + d.size());
    // A tolerance of 1e-9 of the criterion: candidates that are the same fit (a degenerate one and
    // the smaller one it equals) differ by rounding only.
    return detail::percentile(std::move(dv), opt.fit.alpha / 2) <=
           1e-9 * std::max(1.0, std::abs(cb.criterion));
  };

  // A GM/AR1 standing in for the maximal model's WN or RW makes its candidate degenerate when the
  // candidate with the WN/RW in its place is equivalent to it.
  {
    std::vector<Candidate> view;
    view.reserve(scored.size());
    for (const auto& sc : scored) view.push_back(sc.c);
    for (const auto& s : detail::stand_ins(view, maximal, opt.fit.alpha, taus, equivalent)) {
      auto& c = scored[s.candidate].c;
      c.degenerate = true;
      c.eligible = false;
      c.stands_in_for = scored[s.smaller].c.text;
      c.message += (c.message.empty() ? "" : "; ") + s.message;
    }
  }

  // Rank the candidates in place; their hat matrices and residuals follow the same permutation.
  std::vector<Candidate> cands;
  for (auto& sc : scored) cands.push_back(sc.c);
  const auto order = detail::rank_candidates(cands);
  out.timings.candidates = seconds_since(t0);

  // The selected model, fitted as fit() fits it (the user's weights and intervals). A candidate
  // whose fit with those options fails (not converged, NaN) cannot be the answer: the choice is
  // made again without it, at most kRefits times.
  constexpr int kRefits = 3;
  t0 = Clock::now();
  report("final_fit", 0.0);
  std::size_t sel = detail::choose_candidate(cands, opt, out.message);
  for (int attempt = 0;; ++attempt) {
    out.fit = detail::fit_prepared(prep, process::Model::parse(cands[sel].text), opt.fit);
    const bool failed =
        out.fit.status == Status::not_converged || out.fit.status == Status::numerical_failure;
    if (!failed || attempt + 1 >= kRefits) break;
    auto& c = cands[sel];
    c.eligible = false;
    c.degenerate = true;
    c.message += std::string(c.message.empty() ? "" : "; ") + "its fit with the options (" +
                 std::string(latent::to_string(out.fit.status)) + ") failed: not selected";
    out.message += std::string(out.message.empty() ? "" : "; ") + c.text +
                   " would be selected, but its fit with the options failed (" +
                   std::string(latent::to_string(out.fit.status)) + "): chosen without it";
    std::string unused;
    sel = detail::choose_candidate(cands, opt, unused);
  }
  out.timings.final_fit = seconds_since(t0);

  // Equivalence to the selected candidate.
  for (std::size_t i = 0; i < cands.size(); ++i) {
    auto& c = cands[i];
    if (i == sel) {
      c.equivalent = true;
      continue;
    }
    if (!std::isfinite(c.criterion)) continue;
    c.equivalent = equivalent(order[i], order[sel]);
  }
  out.candidates = std::move(cands);
  out.selected = sel;
  out.status = out.fit.status;
  if (out.fit.status != Status::ok)
    out.message +=
        (out.message.empty() ? "" : "; ") + std::string("selected model: ") + out.fit.message;
  out.timings.total = seconds_since(t_start);
  return out;
}

}  // namespace latent::gmwm
