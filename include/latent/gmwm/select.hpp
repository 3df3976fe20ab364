#pragma once
// Model selection among the sub-models of a maximal model (MATHS §4.6): every distinct sub-model
// is fitted by the GMWM on one wavelet variance, all with the Ω of the maximal model's fit, and
// ranked by the wavelet-variance information criterion
//   WVIC = objective(θ̂) + optimism,
// an estimate of the out-of-sample WV prediction error ‖ν̃ − ν(θ̂)‖²_Ω for an independent ν̃.
//
// Typical use:
//   auto maximal = latent::process::Model::parse("QN+WN+RW+DR+3*GM");
//   latent::gmwm::SelectOptions opt;
//   latent::gmwm::Selection s = latent::gmwm::select(series.view(), maximal, opt);
//   const auto& best = s.candidates[s.selected];  // s.fit: the selected model, fitted as fit()
//   does
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "latent/core/series.hpp"
#include "latent/core/status.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/pooled.hpp"
#include "latent/process/model.hpp"

namespace latent::gmwm {

enum class Criterion {
  wvic,               // the candidate with the smallest WVIC
  smallest_adequate,  // among candidates whose J-test p-value exceeds alpha, the one with fewest
                      // parameters; ties by WVIC (the course's rule, METHODS §3)
};
std::string_view to_string(Criterion c);

enum class Optimism {
  asymptotic,  // 2 tr(Ω H V), H = ∂ν(θ̂)/∂ν̂ by the implicit-function theorem (docs/gmwm.md);
               // ≥ 0 by construction
  bootstrap,  // 2 tr(Cov(ν̂*, ν(θ̂*)) Ω) over B series simulated from the maximal model's fit
};
std::string_view to_string(Optimism o);

// The most candidates select() accepts (a maximal model with more distinct sub-models is refused).
inline constexpr std::size_t kMaxCandidates = 1024;

struct SelectOptions {
  Options fit;  // the GMWM settings: weights (for the maximal model's Ω), WV levels, robust,
                // alpha (intervals and J-test level), seed, threads; fit.ci applies to the
                // selected model's final fit only (candidates are fitted without intervals)
  Criterion criterion = Criterion::wvic;
  Optimism optimism = Optimism::asymptotic;
  int optimism_replicates = 100;  // B for Optimism::bootstrap (≥ 10)
  int equivalence_draws = 2000;   // Gaussian draws of ν̂ for the equivalence check (≥ 100)
};

// The distinct sub-models of `maximal` (values dropped): for each process code present k times,
// 0..k copies ("3*GM" gives 0..3 GMs; the same candidate is never listed twice), at least one
// component in all; components in the maximal model's order, so each is a "first k of each
// code" sub-model. Throws InvalidArgument for a model with fewer than two components (nothing to
// select) or more than kMaxCandidates sub-models.
std::vector<process::Model> sub_models(const process::Model& maximal);

// A model's structure, independent of component order and values ("DR+GM+GM+RW+WN"): canonical
// codes joined by '+'. Two candidates with the same key are the same candidate.
std::string structure_key(const process::Model& m);

struct Candidate {
  process::Model model;  // fitted values, the maximal model's component order
  std::string text;      // the structure as the user writes it ("WN+RW+2*GM")
  int parameters = 0;
  double objective = 0.0;  // (ν̂ − ν(θ̂))ᵀ Ω (ν̂ − ν(θ̂)), Ω of the maximal model
  double optimism = 0.0;
  double criterion = 0.0;  // WVIC = objective + optimism
  JTest j_test;            // with V at the candidate's own fit, as fit() computes it
  Status status = Status::ok;
  std::string message;
  // A component collapsed (negligible), turned into white noise or duplicated another: the fit is
  // that of a smaller candidate, which is never selected against it.
  bool degenerate = false;
  // A GM/AR1 of this candidate stands in for the maximal model's WN or RW (docs/gmwm.md): the text
  // of the smaller candidate, with the WN/RW in its place, that WVIC selects instead of this one.
  std::string stands_in_for;
  bool eligible = false;    // status ok and not degenerate: can be selected
  bool equivalent = false;  // not distinguishable from the selected one (docs/gmwm.md)
  int rank = 0;             // 1 = smallest WVIC (all candidates ranked)
};

struct SelectTimings {  // wall-clock seconds
  double wavelet_variance = 0.0;
  double maximal = 0.0;     // fit of the maximal model (Ω, V)
  double candidates = 0.0;  // all candidate fits, J-tests and optimism
  double final_fit = 0.0;   // the selected model with intervals
  double total = 0.0;
};

struct Selection {
  Status status = Status::ok;  // ok, or the selected model's fit status
  std::string message;
  std::vector<Candidate> candidates;  // by rank (WVIC ascending; ties by structure_key)
  std::size_t selected = 0;           // index into candidates
  Fit fit;                            // the selected model fitted by fit() with options.fit
  Fit maximal;                        // the maximal model's fit (source of Ω and V)
  Eigen::MatrixXd omega;              // Ω shared by all candidates (fitted levels)
  Eigen::MatrixXd wv_covariance;      // V of ν̂ at the maximal fit (fitted levels)
  SelectOptions settings;             // as used (progress callback dropped)
  SelectTimings timings;
};

// Throws InvalidArgument for bad input (as gmwm::fit, plus the sub_models() conditions and
// inconsistent options). Candidates run in parallel (OpenMP, options.fit.threads; results do not
// depend on the thread count).
Selection select(const SeriesView& x, const process::Model& maximal,
                 const SelectOptions& options = {});

// Selection across several recordings of one sensor by cross-validation over replicate splits
// (CV-WVIC, METHODS §1.4): every candidate is fitted to all replicates (pooled, with the Ω_i of the
// maximal model's pooled fit); for each split of the replicates into ⌈S/2⌉ for estimation and the
// rest for validation (all of them, or kMaxSplits drawn at random when there are more) it is
// refitted on the estimation replicates, from the pooled estimate, and its pooled objective on
// the validation replicates is the split's out-of-sample error. CV-WVIC = the mean over splits.
// A candidate is equivalent to the selected one when the lower alpha/2 quantile of the mean
// difference of their out-of-sample errors, bootstrapped over splits (equivalence_draws
// resamples), is ≤ 0.
inline constexpr std::size_t kMaxSplits = 200;

struct PooledSelection {
  Status status = Status::ok;
  std::string message;
  // criterion = CV-WVIC; objective = the pooled objective on all replicates; optimism = NaN;
  // j_test over all replicates' levels.
  std::vector<Candidate> candidates;
  std::size_t selected = 0;
  PooledFit fit;       // the selected model, pooled with options.fit (as fit_pooled() fits it)
  int splits = 0;      // estimation/validation splits used
  int estimation = 0;  // replicates per estimation set (⌈S/2⌉)
  SelectOptions settings;
  SelectTimings timings;
};

// Throws InvalidArgument for fewer than two replicates and what select() and fit_pooled() refuse.
// options.optimism is not used (the cross-validation is the out-of-sample estimate).
PooledSelection select_pooled(std::span<const SeriesView> replicates, const process::Model& maximal,
                              const SelectOptions& options = {});

}  // namespace latent::gmwm
