#pragma once
// Weak identification of a GMWM fit (internal, issue 17): which components the data do not need,
// and profile intervals where the sandwich (Wald) ones do not cover.
//
// Both use the criterion T(θ) = (ν̂ − ν(θ))ᵀ V̂⁻¹ (ν̂ − ν(θ)) of the J-test (MATHS 4.5), whose
// differences are asymptotically χ² whatever Ω the point estimate used (the GMM distance test):
//  * a component k is *removable* when fixing it at zero (its variance → 0) raises min T by less
//    than χ²_{p_k, 1−α}: then the split between it and its neighbours (a slow GM next to a RW,
//    two GMs) is not determined by the data at this N, and the sandwich intervals, which assume a
//    well-separated optimum, do not cover (issue 17: RW coverage 61 % of ok fits at N = 2¹⁷);
//  * the profile interval of θ_i is {v : min_{θ₋ᵢ} T(θ | θ_i = v) − min T ≤ χ²_{1, 1−α}}, traced
//    on the transformed scale u of MATHS 4.1 with warm starts, so that the other parameters follow
//    the valley (the RW taking over the GM's slow part as β → 0).
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"

namespace latent::gmwm::detail {

// The edge of a domain, the limit of its transform's u → ±∞ (positive: 0 / ∞, correlation: ±1,
// unit: 0 / 1, real: ±∞).
double domain_edge(process::Domain d, bool upper);

struct CriterionInput {
  const process::Model& fitted;  // canonical order, fitted values
  std::span<const double> taus;
  const Eigen::VectorXd& nu_hat;
  const Eigen::MatrixXd& omega;    // V̂⁻¹ (the J-test's weights)
  std::vector<Eigen::Index> held;  // canonical parameters held fixed (at a bound, absorbed)
  int max_iterations;
};
// In both checks a GM's β is kept at βΔt ≤ max(0.5, 1.5 β̂Δt) (φ ≥ 0.61): otherwise a GM freed by
// the check turns into white noise and trades with the WN (a flat direction absorb_degenerate_gms()
// already resolves), and every WN + GM model would look weakly identified.

struct Removal {
  std::size_t component = 0;  // canonical index
  double increase = 0.0;      // min T with the component at zero − min T
  double critical = 0.0;      // χ²_{p_k, 1−α}
};

// Components (not held, not DR: a drift's size is a one-sided question with its own interval)
// whose removal raises min T by less than its χ² critical value χ²_{p_k, 1−α}. (A GM's β is not
// identified without it, so the improvement it brings is a maximum over scales and exceeds χ²₂
// more often than α (Davies 1987); a Bonferroni critical value χ²₁(1 − α/L) changed nothing in
// the identifiability Monte Carlo and flagged AR1 fits at N = 1000 that the sandwich handles.)
// t_min: min T of the full model.
std::vector<Removal> removable_components(const CriterionInput& in, double t_min, double alpha);

// A point the checks evaluated: the parameters (canonical) and the criterion there.
struct Explored {
  Eigen::VectorXd theta;
  double t = 0.0;
};

// Other minima of T: each free GM restarted at β = 2f/τ_j for every other fitted level (its WV a
// tenth of ν̂_j there), the other components where they are, everything free re-optimised. A GM
// fitted at the wrong scale (the record's noise fitted at short scales while a weak slow
// correlation goes unseen) has another minimum within the χ² cut of this one; the local sandwich
// and profile cannot see it.
std::vector<Explored> explore_gm_scales(const CriterionInput& in);

// Points of T with a component the fit holds at ~0 (negligible, absorbed into the WN, a random
// constant) brought back: for each of `components` (canonical indices) its variances are held at
// the values of a grid (see the definition), a GM's β started at a slow level's scale, and the
// others re-optimised from where they are and with each other free GM restarted. These are
// profile points in the component's variance, not minima. A slow GM fitted where the RW is (or
// the reverse) leaves the other at ~0, and the criterion with it held cannot see the valley in
// which both are present (issue 17: at N = 2²⁰ with WN + RW + GM, the GM fitted at 6 times the
// true correlation time carried the RW, and the fit's intervals excluded the truth).
// Values are in the fit's order, with the GMs matched to the fit's by β.
// t_cut, cut: the criterion's minimum so far and the joint set's critical value (a row of the
// grid stops once it has left the set).
std::vector<Explored> explore_released(const CriterionInput& in,
                                       const std::vector<std::size_t>& components, double t_cut,
                                       double cut);

struct ProfileInterval {
  double low = 0.0, high = 0.0;
  bool low_open = false;   // the criterion stayed below the cut to the edge of the search
  bool high_open = false;  // (the parameter is not bounded on that side at this N)
};

// Profile intervals at 1 − alpha of the canonical parameters `params`; step_u: a scale for the
// first step on the transformed scale (the Wald standard error there, or NaN). t_min is updated
// when the profile finds a lower criterion than the one passed. dof[p]: the degrees of freedom
// of the cut χ²_{dof, 1−α} for params[p] (1 where absent: the usual profile interval; more for
// the projection of a joint set, the weakly identified parameters of fit_inference.cpp).
std::vector<ProfileInterval> profile_intervals(const CriterionInput& in,
                                               const std::vector<Eigen::Index>& params,
                                               const Eigen::VectorXd& step_u, double alpha,
                                               double& t_min,
                                               std::vector<Explored>* explored = nullptr,
                                               const std::vector<double>& dof = {});

}  // namespace latent::gmwm::detail
