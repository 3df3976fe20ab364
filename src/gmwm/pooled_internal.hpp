#pragma once
// The pooled (MGMWM) criterion's pieces (internal), shared by fit_pooled() and select() over
// replicates: the replicates' levels stacked into one criterion, and the pooled fit on prepared
// series with given weights.
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "fit_internal.hpp"
#include "latent/gmwm/pooled.hpp"
#include "optimiser.hpp"

namespace latent::gmwm::detail {

// ν(θ; τ) depends on τ only, so the pooled objective is the single-series one over the
// concatenated scales with block-diagonal Ω.
struct Stack {
  std::vector<double> taus;
  Eigen::VectorXd nu_hat;
  Eigen::MatrixXd omega, R;
  std::vector<Eigen::Index> offset, length;  // replicate i's segment
};
Eigen::MatrixXd block_diagonal(const std::vector<Eigen::MatrixXd>& blocks);
Stack stack(const std::vector<const variance::WaveletVariance*>& wvs,
            const std::vector<Eigen::VectorXd>& nus, const std::vector<Eigen::MatrixXd>& omegas,
            int first, const std::vector<int>& last);

// Minimises the stacked criterion from each start (the parameters `held` fixed); the best by
// objective (NaN-safe).
struct Best {
  process::Model model;
  OptimiseResult res;
  double objective = std::numeric_limits<double>::infinity();
};
Best optimise_from(const std::vector<process::Model>& starts, const Stack& s, int max_iterations,
                   const std::vector<Eigen::Index>& held = {});

// The replicates checked (one rate, one unit, each a valid series) and their WVs.
struct PooledData {
  std::vector<PreparedSeries> prep;
  int first = 1;
  std::vector<int> last;  // each replicate's last fitted level
  std::vector<const variance::WaveletVariance*> wvs;
  std::vector<Eigen::VectorXd> nus;  // fitted levels' ν̂
  double wv_seconds = 0.0;
};
PooledData prepare_pooled(std::span<const SeriesView> replicates, const Options& opt);

// fit_pooled() on prepared replicates; with fixed_omegas, those Ω_i (one step) instead of the
// replicates' own two-step weights.
PooledFit fit_pooled_prepared(const PooledData& d, const process::Model& model,
                              const PooledOptions& opt,
                              const std::vector<Eigen::MatrixXd>* fixed_omegas);

}  // namespace latent::gmwm::detail
