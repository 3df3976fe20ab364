#pragma once
// The GMWM estimator (MATHS §4): θ̂ = argmin (ν̂ − ν(θ))ᵀ Ω (ν̂ − ν(θ)) over the Haar WV levels, with
// asymptotic (sandwich, MATHS §4.4) or parametric-bootstrap inference, J-test (MATHS §4.5) and the
// robust variant (MATHS §4.8).
//
// Typical use:
//   auto model = latent::process::Model::parse("WN+RW+2*GM");
//   latent::gmwm::Options opt;  opt.weights = latent::gmwm::Weights::optimal;
//   latent::gmwm::Fit f = latent::gmwm::fit(series.view(), model, opt);
//   if (f.status != latent::Status::ok) { /* f.message says why; estimates are still filled */ }
//
// Everything in Fit is plain data (the CLI formats it). Parameters are per sample (MATHS §1) except
// GM's β [1/s]; `engineering` carries the datasheet quantities in physical units (MATHS §1.4).
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "latent/core/series.hpp"
#include "latent/core/status.hpp"
#include "latent/process/model.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace latent::gmwm {

// Weighting matrix Ω (MATHS §4.2).
enum class Weights {
  diagonal,  // two-step: first Ω = diag(1/Var̂(ν̂_j)), Var̂ = 2ν̂²_j/η_j (η₃ d.o.f., MATHS §2.3),
             // then Ω = diag(V(θ̃))⁻¹ with V the analytic covariance of ν̂ at that first fit;
             // /eff when robust
  diagonal_eta3,  // one-step: the first step of `diagonal` only, Ω = diag(η_j/(2ν̂²_j)) (·eff when
                  // robust); its weights follow ν̂, which biases the fit. NOT the established
                  // implementation's Ω (that is diagonal_ci_width)
  diagonal_ci_width,  // one-step: Ω = diag(1/(ci_high_j − ci_low_j)²) from the WV's own interval
                      // (η₃ χ² at wv.alpha, MATHS §2.3; widened by 1/√eff when robust, §2.5):
                      // the established implementation's Ω (simts 0.2.4, checked against its
                      // shipped Ω to 1e-12), for comparisons with it; biased as diagonal_eta3
  optimal,  // two-step: Ω = V(θ̃)⁻¹, V the full analytic covariance of ν̂ at the first-step fit θ̃
  bootstrap,  // two-step: Ω = V̂⁻¹, V̂ from B parametric-bootstrap series simulated from θ̃
  identity,   // Ω = I (for comparisons only: levels are then weighted by their magnitude)
  user,       // Ω = Options::omega (J × J, symmetric positive definite)
};
std::string_view to_string(Weights w);

// How the parameter intervals are computed (MATHS §4.4).
enum class Intervals {
  asymptotic,  // sandwich covariance + delta method, on the transformed scale for bounded
               // parameters
  bootstrap,   // parametric bootstrap (B replicates, OpenMP, seeded per replicate): basic
               // intervals on the transformed scale (docs/gmwm.md); a parameter at a bound gets
               // the percentile interval, a drift keeps its asymptotic interval
  none,        // point estimates only (fastest)
};
std::string_view to_string(Intervals c);

// Progress report: stage ("wavelet_variance", "starting_values", "optimise", "weights",
// "inference", "bootstrap") and fraction done in [0, 1] within that stage.
using ProgressCallback = std::function<void(std::string_view stage, double fraction)>;

struct Options {
  Weights weights = Weights::diagonal;  // diagonal is fast and robust to a poor first fit
  Eigen::MatrixXd omega;                // only for Weights::user; J × J over the used levels
  Intervals ci = Intervals::asymptotic;
  int bootstrap_replicates = 100;  // B for Weights::bootstrap and Intervals::bootstrap
  double alpha = 0.05;             // intervals at 1 − alpha, two-sided (0.05: 95 %)
  bool robust = false;             // robust WV (MATHS §2.5) and Ω from V/eff (MATHS §4.8)
  double efficiency = 0.6;         // Gaussian efficiency of the robust WV, in (0, 1)
  int levels = 0;          // J: number of WV levels computed; 0 = ⌊log₂N⌋ − 1 (MATHS §2.2)
  int first_level = 1;     // fit only levels first_level..last_level (1-based)
  int last_level = 0;      // 0 = J
  bool use_start = false;  // start from the model's values instead of the automatic start
  std::uint64_t seed = 0;  // for every random stream (bootstrap); results do not depend
                           // on the thread count
  bool imu_constraints = false;  // AR1/MA1 φ, θ in (0, 1) instead of (−1, 1)
  int max_iterations = 500;      // per optimisation (Ceres iterations)
  int threads = 0;               // OpenMP threads for the bootstrap; 0 = OpenMP default
  ProgressCallback progress;     // optional
};

// One parameter of the model, in the user's component order.
struct ParameterEstimate {
  std::string name;     // "GM[2].beta", "WN.sigma2", ... (Model::parameter_names())
  std::string unit;     // per-sample unit with the signal unit substituted ("" = unknown unit)
  double value = 0.0;   // per-sample form (GM β in 1/s)
  double se = 0.0;      // standard error (asymptotic; bootstrap SD with bootstrap intervals)
  double ci_low = 0.0;  // two-sided 1 − alpha interval
  double ci_high = 0.0;
  bool at_bound = false;   // at (numerically) the edge of its domain, or its component negligible
  bool profile = false;    // ci is a profile interval (weak-identification check, docs/gmwm.md)
  bool identified = true;  // false: the data do not bound it at this N (its profile interval is
                           // open or spans more than two decades; Status::weakly_identified)
  // A component with a parameter at a bound is held fixed for the intervals: all its parameters
  // get NaN se/ci (and NaN rows in Fit::covariance); the others' intervals are conditional on it.
  // GM degeneracies (Fit::message names them): β·Δt < 1e-3/N (correlation time > 1e3 × record:
  // a random constant / RW); white noise: its WV within one standard error of ν̂ of a white
  // noise's at every fitted level (its variance then goes into the model's WN, both parameters
  // held; without a WN the GM is the white noise: β held at the white-noise limit, σ²_gm keeps
  // its interval and the component also reports noise_density); σ²_gm negligible; or the same β
  // as an earlier GM (only the sum of their σ² is identified).
};

// A datasheet quantity (MATHS §1.4) of one component, with its interval: the image of the
// parameter's interval for a quantity of one parameter (GM φ, T_c, AR1 β: stays in its domain),
// otherwise the delta method, on the log scale for positive quantities; with bootstrap intervals,
// the basic bootstrap on the same scale.
struct EngineeringEstimate {
  std::size_t component = 0;  // index in the user's model
  std::string name;           // "noise_density", "correlation_time", ...
  std::string symbol;         // "N", "T_c", ...
  std::string unit;           // physical unit
  double value = 0.0;
  double se = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
};

// J-test of the model (MATHS §4.5): T = min_θ (ν̂ − ν(θ))ᵀ V̂⁻¹ (ν̂ − ν(θ)) ~ χ²_{J−p}.
struct JTest {
  bool computed = false;   // false when J − p < 1 or V̂ is not positive definite
  double statistic = 0.0;  // T
  int dof = 0;             // J − p
  double p_value = 1.0;    // P(χ²_dof > T)
};

struct Timings {  // wall-clock seconds
  double wavelet_variance = 0.0;
  double starting_values = 0.0;
  double optimise = 0.0;  // all optimisations, including the second step and the J-test refit
  double weights = 0.0;   // building Ω (analytic covariance or bootstrap)
  double inference = 0.0;
  double total = 0.0;
};

struct Diagnostics {
  int iterations = 0;              // Ceres iterations of the final optimisation
  int starts_tried = 0;            // candidate starting points evaluated
  double start_objective = 0.0;    // weighted objective at the chosen start
  std::string termination;         // Ceres termination message of the final optimisation
  double omega_condition = 0.0;    // condition number estimate of Ω (after regularisation)
  bool omega_regularised = false;  // V̂ was ill-conditioned and got a ridge
};

struct Fit {
  Status status = Status::ok;  // ok, not_converged, at_bound, not_positive_definite, ...
  std::string message;         // human-readable explanation when status != ok

  process::Model model;        // the user's model (user's component order) with fitted values
  Eigen::VectorXd theta;       // fitted parameters, concatenated in the user's order
  Eigen::MatrixXd covariance;  // Cov(θ̂), p × p (sandwich; bootstrap with Intervals::bootstrap)
  std::vector<ParameterEstimate> parameters;     // p entries
  std::vector<EngineeringEstimate> engineering;  // all components' datasheet quantities
  double objective = 0.0;  // (ν̂ − ν(θ̂))ᵀ Ω (ν̂ − ν(θ̂)) with the Ω below
  JTest j_test;

  variance::WaveletVariance wv;  // empirical WV (all computed levels) with its CI
  int first_level = 1;           // levels used by the fit: first_level..last_level (1-based)
  int last_level = 0;
  Eigen::VectorXd fitted_wv;             // ν(θ̂) at every level of wv
  Eigen::MatrixXd fitted_wv_components;  // levels × components (user's order)
  Eigen::MatrixXd omega;                 // Ω used (over the fitted levels)
  Eigen::MatrixXd wv_covariance;         // V used for inference (over the fitted levels)
  Weights omega_kind = Weights::diagonal;

  Options settings;  // as used (progress callback dropped)
  std::uint64_t seed = 0;
  std::string unit;  // signal unit ("" = unknown)
  double rate_hz = 1.0;
  Timings timings;
  Diagnostics diagnostics;
};

// Fits `model` (values ignored unless opt.use_start) to a series. Throws InvalidArgument for bad
// input: non-finite or constant samples, an unknown or non-identifiable model, more parameters
// than fitted levels, a series too short for the model, inconsistent options.
Fit fit(const SeriesView& x, const process::Model& model, const Options& opt = {});
Fit fit(std::span<const double> x, const process::Model& model, const Options& opt = {},
        double rate_hz = 1.0);
// Fits to a wavelet variance computed elsewhere (robustness is taken from wv.robust). Weights::
// optimal and bootstrap use N = wv.n.
Fit fit(const variance::WaveletVariance& wv, const process::Model& model, const Options& opt = {});

}  // namespace latent::gmwm
