#pragma once
// Linear regression with latent (coloured) noise: y = Xβ + ε, ε a sum of latent processes with
// parameters γ (MATHS §7; Cucci et al. 2023, "The GMWMX", J. Geodesy 97:14).
//
//   Method::gmwmx  — OLS β̂; GMWM for γ on the Haar WV of the OLS residuals (zero on missing days),
//                    matched to the *expected* WV of those residuals under γ: the projection
//                    (I − H) and the observed pattern of missing days enter exactly (not through a
//                    Markov model of the gaps); Var(β̂) = (XᵀX)⁻¹XᵀΣ(γ̂)X(XᵀX)⁻¹ (sandwich).
//   Method::gmwmx2 — the same γ̂, then one GLS round β̂ = (XᵀΣ̂⁻¹X)⁻¹XᵀΣ̂⁻¹y with Var = (XᵀΣ̂⁻¹X)⁻¹
//                    (Σ̂ on the observed days; preconditioned conjugate gradients, FFT products).
//   Method::ols    — OLS with the white-noise standard errors s²(XᵀX)⁻¹, for comparison only: under
//                    coloured noise they are several times too small.
//   Method::mle    — the exact Gaussian likelihood of the observed days, β by GLS, started from
//                    the GMWMX estimate: the baseline. With a non-stationary component (RW, FL) it
//                    is the likelihood of the contrasts y_i − y_0 (the intercept then by GLS given
//                    the others). One evaluation costs O(n² + p n log n + k³) for n grid days with
//                    k missing (mle.cpp).
//
// Noise parameters are per sample of the grid (per day for daily series; MATHS §1), in the series'
// unit. The noise may hold non-stationary components with stationary increments (RW, FL): the
// intercept then refers to the process's value at the first grid day.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/design.hpp"
#include "latent/variance/wavelet_variance.hpp"

namespace latent::regression {

enum class Method { ols, gmwmx, gmwmx2, mle };
std::string_view to_string(Method m);
Method parse_method(std::string_view text);  // InvalidArgument naming the value and the choices

struct Options {
  Method method = Method::gmwmx;
  double alpha = 0.05;  // intervals at 1 − alpha, two-sided
  int levels = 0;       // WV levels; 0 = ⌊log₂ n⌋ − 1 of the grid length n
  int max_iterations = 200;
};

struct Estimate {
  std::string name;
  std::string unit;
  double value = 0.0;
  double se = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
};

struct Timings {
  double design = 0.0, ols = 0.0, wavelet_variance = 0.0, projection = 0.0, gmwm = 0.0,
         covariance = 0.0, gls = 0.0, mle = 0.0, total = 0.0;  // wall-clock seconds
};

struct Result {
  Status status = Status::ok;
  std::string message;
  Method method = Method::gmwmx;

  std::vector<Estimate> coefficients;  // one per design column (Design::names)
  std::vector<Estimate> derived;       // seasonal amplitude and phase (delta method)
  Eigen::VectorXd beta;
  Eigen::MatrixXd beta_covariance;
  Eigen::VectorXd beta_ols_white_se;  // the naive white-noise standard errors (every method)

  process::Model noise;  // fitted (empty for Method::ols)
  std::vector<Estimate> noise_parameters;
  double objective = 0.0;  // GMWM criterion at γ̂

  variance::WaveletVariance residual_wv;  // of the OLS residuals, zero on missing days
  Eigen::VectorXd fitted_wv;              // expected WV of those residuals at γ̂
  Eigen::MatrixXd fitted_wv_components;   // levels × noise components

  Eigen::VectorXd fitted;     // Xβ̂ on the grid
  Eigen::VectorXd residuals;  // y − Xβ̂ on the grid, NaN where missing
  std::size_t n_grid = 0, n_observed = 0;
  double missing_fraction = 0.0;
  int cg_iterations = 0;           // gmwmx2: the largest number of CG iterations of one solve
  double log_likelihood = 0.0;     // mle: at the maximum
  int likelihood_evaluations = 0;  // mle
  Timings timings;
};

// Throws InvalidArgument for a noise model it cannot use (a drift: the trend is a coefficient; a
// process without a variance parameter; no values needed), too few observed days for the levels and
// parameters, and inconsistent options.
Result regress(const Design& design, const process::Model& noise, const Options& options = {});

}  // namespace latent::regression
