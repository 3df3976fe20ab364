// Model selection across replicates by cross-validation over replicate splits (CV-WVIC).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

#include "bootstrap.hpp"
#include "degeneracy.hpp"
#include "latent/core/error.hpp"
#include "latent/core/random.hpp"
#include "latent/gmwm/objective.hpp"
#include "latent/gmwm/select.hpp"
#include "pooled_internal.hpp"
#include "select_internal.hpp"
#include "timing.hpp"

namespace latent::gmwm {
namespace {

using detail::Clock;
using detail::seconds_since;

constexpr std::uint64_t kStreamSplits = 31;
constexpr std::uint64_t kStreamSplitBootstrap = 32;

// The estimation sets: every ⌈S/2⌉-subset of 0..S−1 (lexicographic), or kMaxSplits of them drawn
// without repetition when there are more.
std::vector<std::vector<std::size_t>> estimation_sets(std::size_t S, std::uint64_t seed) {
  const std::size_t k = (S + 1) / 2;
  std::vector<std::vector<std::size_t>> all;
  std::vector<std::size_t> c(k);
  for (std::size_t i = 0; i < k; ++i) c[i] = i;
  double count = 1;  // C(S, k)
  for (std::size_t i = 0; i < k; ++i)
    count = count * static_cast<double>(S - i) / static_cast<double>(i + 1);
  if (count <= static_cast<double>(kMaxSplits)) {
    for (;;) {
      all.push_back(c);
      std::size_t i = k;
      while (i > 0 && c[i - 1] == S - k + (i - 1)) --i;
      if (i == 0) break;
      ++c[i - 1];
      for (std::size_t j = i; j < k; ++j) c[j] = c[j - 1] + 1;
    }
    return all;
  }
  Rng rng(seed, kStreamSplits);
  while (all.size() < kMaxSplits) {
    std::vector<std::size_t> idx(S);
    for (std::size_t i = 0; i < S; ++i) idx[i] = i;
    for (std::size_t i = 0; i < k; ++i) {  // partial Fisher–Yates
      const auto j = i + static_cast<std::size_t>(rng.uniform() * static_cast<double>(S - i));
      std::swap(idx[i], idx[std::min(j, S - 1)]);
    }
    std::vector<std::size_t> set(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(k));
    std::sort(set.begin(), set.end());
    if (std::find(all.begin(), all.end(), set) == all.end()) all.push_back(set);
  }
  return all;
}

}  // namespace

PooledSelection select_pooled(std::span<const SeriesView> reps, const process::Model& maximal,
                              const SelectOptions& opt) {
  const auto t_start = Clock::now();
  if (opt.fit.weights == Weights::user || opt.fit.weights == Weights::bootstrap)
    throw InvalidArgument(
        "gmwm::select_pooled: options.fit.weights = " + std::string(to_string(opt.fit.weights)) +
        "; expected diagonal, optimal, diagonal_eta3, diagonal_ci_width or "
        "identity");
  if (opt.equivalence_draws < 100)
    throw InvalidArgument("gmwm::select_pooled: options.equivalence_draws = " +
                          std::to_string(opt.equivalence_draws) + "; expected at least 100");
  const auto models = sub_models(maximal);
  const detail::PooledData d = detail::prepare_pooled(reps, opt.fit);
  const std::size_t S = d.prep.size();
  PooledSelection out;
  out.settings = opt;
  out.settings.fit.progress = nullptr;
  out.timings.wavelet_variance = d.wv_seconds;

  // The maximal model's pooled fit gives every candidate its Ω_i.
  auto t0 = Clock::now();
  PooledOptions po;
  po.fit = opt.fit;
  po.fit.ci = Intervals::none;
  po.fit.progress = nullptr;
  const PooledFit max_fit = detail::fit_pooled_prepared(d, maximal, po, nullptr);
  const auto& omegas = max_fit.omegas;
  out.timings.maximal = seconds_since(t0);

  const auto sets = estimation_sets(S, opt.fit.seed);
  out.splits = static_cast<int>(sets.size());
  out.estimation = static_cast<int>((S + 1) / 2);

  // The random-walk-equivalence check of select(), on the longest recording's levels.
  std::size_t longest = 0;
  for (std::size_t i = 1; i < S; ++i)
    if (d.prep[i].wv.n > d.prep[longest].wv.n) longest = i;
  std::vector<double> taus_long;
  for (int l = d.first; l <= d.last[longest]; ++l)
    taus_long.push_back(d.wvs[longest]->scales(l - 1));
  const Eigen::VectorXd se_long =
      detail::wv_standard_errors(d.prep[longest].wv, d.first, d.last[longest]);
  bool rw_in_maximal = false;
  for (std::size_t k = 0; k < maximal.size(); ++k) rw_in_maximal |= maximal[k].code() == "RW";

  t0 = Clock::now();
  std::vector<Candidate> cands(models.size());
  std::vector<Eigen::VectorXd> oos(models.size());  // out-of-sample error per split
  std::vector<std::exception_ptr> errors(models.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t m = 0; m < models.size(); ++m) {
    try {
      const PooledFit pf = detail::fit_pooled_prepared(d, models[m], po, &omegas);
      auto& c = cands[m];
      const Fit& f = pf.fit;
      c.model = f.model;
      c.text = models[m].to_string();
      c.parameters = static_cast<int>(f.parameters.size());
      c.objective = f.objective;
      c.optimism = std::numeric_limits<double>::quiet_NaN();
      c.j_test = f.j_test;
      c.status = f.status;
      c.message = f.message;
      c.degenerate = std::any_of(f.parameters.begin(), f.parameters.end(),
                                 [](const ParameterEstimate& p) { return p.at_bound; });
      if (rw_in_maximal && !c.degenerate) {
        const std::string slow = detail::random_walk_like(f.model, taus_long, se_long);
        if (!slow.empty()) {
          c.degenerate = true;
          c.message += (c.message.empty() ? "" : "; ") + slow + " (longest recording)";
        }
      }
      c.eligible = c.status == Status::ok && !c.degenerate;
      std::vector<Eigen::Index> held;
      for (std::size_t i = 0; i < f.parameters.size(); ++i)
        if (f.parameters[i].at_bound) held.push_back(static_cast<Eigen::Index>(i));
      Eigen::VectorXd e(static_cast<Eigen::Index>(sets.size()));
      for (std::size_t k = 0; k < sets.size(); ++k) {
        std::vector<const variance::WaveletVariance*> wv;
        std::vector<Eigen::VectorXd> nu;
        std::vector<Eigen::MatrixXd> om;
        std::vector<int> last;
        for (const auto i : sets[k]) {
          wv.push_back(d.wvs[i]);
          nu.push_back(d.nus[i]);
          om.push_back(omegas[i]);
          last.push_back(d.last[i]);
        }
        const auto st = detail::stack(wv, nu, om, d.first, last);
        const auto best = detail::optimise_from({f.model}, st, opt.fit.max_iterations, held);
        const process::Model& fitted = std::isfinite(best.objective) ? best.model : f.model;
        double err = 0;
        for (std::size_t i = 0; i < S; ++i) {
          if (std::find(sets[k].begin(), sets[k].end(), i) != sets[k].end()) continue;
          std::vector<double> taus;
          for (int l = d.first; l <= d.last[i]; ++l) taus.push_back(d.wvs[i]->scales(l - 1));
          err += weighted_objective(d.nus[i], fitted.wavelet_variance(taus), omegas[i]);
        }
        e(static_cast<Eigen::Index>(k)) = err;
      }
      oos[m] = e;
      c.criterion = e.mean();
      if (!std::isfinite(c.criterion)) c.eligible = false;
    } catch (...) {
      errors[m] = std::current_exception();
    }
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  // Equivalence of two candidates: bootstrap the splits' differences (their mean); a is
  // equivalent to b when the lower α/2 quantile of the mean of a's errors minus b's is ≤ 0.
  const auto K = static_cast<Eigen::Index>(sets.size());
  const int B = opt.equivalence_draws;
  std::vector<std::vector<Eigen::Index>> resample(static_cast<std::size_t>(B));
  for (int b = 0; b < B; ++b) {
    Rng rng = Rng::derive(opt.fit.seed, kStreamSplitBootstrap, static_cast<std::uint64_t>(b));
    for (Eigen::Index k = 0; k < K; ++k)
      resample[static_cast<std::size_t>(b)].push_back(
          std::min<Eigen::Index>(static_cast<Eigen::Index>(rng.uniform() * K), K - 1));
  }
  auto not_worse = [&](const Eigen::VectorXd& diff, double criterion) {
    std::vector<double> means(static_cast<std::size_t>(B));
    for (int r = 0; r < B; ++r) {
      double s = 0;
      for (const auto k : resample[static_cast<std::size_t>(r)]) s += diff(k);
      means[static_cast<std::size_t>(r)] = s / static_cast<double>(K);
    }
    return detail::percentile(std::move(means), opt.fit.alpha / 2) <=
           1e-9 * std::max(1.0, std::abs(criterion));
  };
  auto equivalent = [&](std::size_t a, std::size_t b) {  // before ranking (unranked indices)
    return not_worse(oos[a] - oos[b], cands[b].criterion);
  };
  // A GM/AR1 standing in for the maximal model's WN or RW (select()).
  for (const auto& s : detail::stand_ins(cands, maximal, opt.fit.alpha, taus_long, equivalent)) {
    auto& c = cands[s.candidate];
    c.degenerate = true;
    c.eligible = false;
    c.stands_in_for = cands[s.smaller].text;
    c.message += (c.message.empty() ? "" : "; ") + s.message;
  }

  const auto order = detail::rank_candidates(cands);
  const std::size_t sel = detail::choose_candidate(cands, opt, out.message);
  // Equivalence to the selected candidate (order maps ranks to the unranked oos).
  const double crit_sel = cands[sel].criterion;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (i == sel) {
      cands[i].equivalent = true;
      continue;
    }
    if (!std::isfinite(cands[i].criterion)) continue;
    cands[i].equivalent = not_worse(oos[order[i]] - oos[order[sel]], crit_sel);
  }
  out.timings.candidates = seconds_since(t0);
  out.candidates = std::move(cands);
  out.selected = sel;

  t0 = Clock::now();
  PooledOptions final_opt;
  final_opt.fit = opt.fit;
  out.fit = detail::fit_pooled_prepared(d, process::Model::parse(out.candidates[sel].text),
                                        final_opt, nullptr);
  out.timings.final_fit = seconds_since(t0);
  out.status = out.fit.fit.status;
  if (out.status != Status::ok)
    out.message +=
        (out.message.empty() ? "" : "; ") + std::string("selected model: ") + out.fit.fit.message;
  out.timings.total = seconds_since(t_start);
  return out;
}

}  // namespace latent::gmwm
