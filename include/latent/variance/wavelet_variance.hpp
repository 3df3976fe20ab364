#pragma once
// Haar MODWT wavelet variance (MATHS §2): classical and robust, η₃ intervals, covariance of the
// estimator vector. One O(N·J) pass with O(N) memory; the N×J coefficient matrix is never stored.
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "latent/core/status.hpp"
#include "latent/variance/biweight.hpp"

namespace latent::variance {

struct WaveletVarianceOptions {
  int levels = 0;           // J; 0 = default ⌊log₂N⌋ − 1 (MATHS §2.2)
  bool robust = false;      // Tukey biweight M-estimator of scale (MATHS §2.5)
  double efficiency = 0.6;  // requested Gaussian efficiency of the robust estimator, in (0, 1)
  double alpha = 0.05;      // 1 − confidence level of the intervals (0.05: 95 %)
  // > 0 overrides the constant derived from `efficiency` (only to reproduce other tools' outputs;
  // the reported efficiency is then the true one of this c).
  double tuning_constant = 0.0;
};

struct WaveletVariance {
  Eigen::VectorXd scales;    // τ_j = 2^j [samples], j = 1..J
  Eigen::VectorXd variance;  // ν̂²_j
  Eigen::VectorXd ci_low;    // interval at 1 − alpha (MATHS §2.3 / §2.5)
  Eigen::VectorXd ci_high;
  Eigen::VectorXd edf;             // η_j (equivalent degrees of freedom)
  Eigen::VectorXi n_coefficients;  // M_j = N − τ_j + 1
  std::int64_t n = 0;              // series length
  double rate_hz = 1.0;            // to report scales in seconds (τ_j / f)
  bool robust = false;
  double efficiency = 1.0;  // 1 for classical
  double alpha = 0.05;
  std::string estimator;              // "classical" or "robust(eff=0.6, c=4.400)"
  double tuning_constant = 0.0;       // c of the biweight (robust only)
  Eigen::VectorXi robust_iterations;  // passes over the coefficients per level (robust only)
  Status status = Status::ok;
  std::string message;
  int levels() const { return static_cast<int>(scales.size()); }
};

// Throws InvalidArgument for fewer than 4 samples, non-finite samples, levels too large for N, or
// efficiency outside (0, 1).
WaveletVariance wavelet_variance(std::span<const double> x, const WaveletVarianceOptions& opt = {},
                                 double rate_hz = 1.0);

// Biweight tuning constant: see biweight.hpp (biweight_tuning_constant(efficiency)).

// Default number of levels ⌊log₂N⌋ − 1 (MATHS 2.2); the largest allowed is ⌊log₂N⌋ (M_J ≥ 1).
int default_wavelet_levels(std::int64_t n);

// Estimated covariance of ν̂ from the data (MATHS §2.4): cross-autocovariances of the coefficient
// series of every pair of levels, summed up to lag `max_lag` (0 = automatic).
Eigen::MatrixXd wavelet_variance_covariance(std::span<const double> x, int levels,
                                            std::int64_t max_lag = 0);

// Covariance of ν̂ for a Gaussian process given the autocovariance of its increments ΔX
// (MATHS §2.4 "exactly from a fitted model"): the Haar MODWT filter of level j applied to X equals
// a filter applied to ΔX. `mean_increment` is E[ΔX] (drift). n = series length.
Eigen::MatrixXd wavelet_variance_covariance_model(
    const std::function<double(std::int64_t)>& increment_autocovariance, double mean_increment,
    int levels, std::int64_t n);

}  // namespace latent::variance
