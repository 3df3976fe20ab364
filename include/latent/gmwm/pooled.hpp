#pragma once
// One model for several recordings of the same sensor (MGMWM, MATHS §4.7; METHODS §1): one θ
// minimising the sum of the replicates' GMWM objectives,
//   Q(θ) = Σ_i (ν̂_i − ν(θ; τ_i))ᵀ Ω_i (ν̂_i − ν(θ; τ_i)),
// each replicate on its own levels (lengths may differ), with asymptotic intervals (the sandwich
// of the stacked replicates, which are independent) or intervals by resampling the replicates,
// and the near-stationarity test (H0: the same process in every replicate).
//
//   std::vector<latent::SeriesView> reps = {...};
//   latent::gmwm::PooledOptions opt;  opt.stationarity_test = true;
//   latent::gmwm::PooledFit p = latent::gmwm::fit_pooled(reps, model, opt);
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/core/series.hpp"
#include "latent/core/status.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/process/model.hpp"

namespace latent::gmwm {

struct PooledOptions {
  Options fit;  // weights (each replicate's Ω, two-step as in fit()), levels, robust, alpha, seed,
                // threads; fit.ci: asymptotic, bootstrap (resampling the replicates, B =
                // fit.bootstrap_replicates) or none
  bool stationarity_test = false;
  int stationarity_replicates = 100;  // B of the near-stationarity test's parametric bootstrap
};

// Near-stationarity test (METHODS §1.3): B sets of replicates simulated from θ̂ with the recorded
// lengths, each refitted (pooled objective, Ω_i fixed, from θ̂); p = (1 + #{Q*_b ≥ Q̂}) / (B + 1).
struct StationarityTest {
  bool computed = false;
  double statistic = 0.0;  // Q̂, the pooled objective
  int replicates = 0;      // B (usable)
  double p_value = 1.0;
  bool rejected = false;  // p ≤ alpha: the replicates are not one process ("nearly stationary")
};

struct PooledTimings {  // wall-clock seconds
  double wavelet_variance = 0.0;
  double replicate_fits = 0.0;
  double pooled = 0.0;
  double intervals = 0.0;
  double stationarity = 0.0;
  double total = 0.0;
};

struct PooledFit {
  // The pooled estimate in the shape of a single fit: model, parameters with intervals,
  // engineering quantities, objective Q̂, J-test over all replicates' levels (Σ L_i − p dof);
  // wv / fitted_wv are the longest replicate's (the scale grid of plots).
  Fit fit;
  std::vector<Fit> replicates;  // each replicate fitted alone (no intervals): θ̂_i, objectives
  std::vector<double> replicate_objectives;  // replicate i's term of Q at the pooled θ̂
  StationarityTest stationarity;
  std::vector<Eigen::MatrixXd> omegas;  // each replicate's Ω (its fitted levels)
  int bootstrap_replicates = 0;         // usable replicate resamples behind bootstrap intervals
  PooledTimings timings;
};

// Throws InvalidArgument for fewer than two replicates, replicates at different rates or in
// different units (a unit is compared when both are known), and what fit() refuses in any of
// them (the message names the replicate).
PooledFit fit_pooled(std::span<const SeriesView> replicates, const process::Model& model,
                     const PooledOptions& options = {});

}  // namespace latent::gmwm
