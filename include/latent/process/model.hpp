#pragma once
// A composite model: the sum of independent latent processes (MATHS §1), with its text form
// ("WN+RW+3*GM", "WN(1e-4)+GM(beta=0.01,sigma2_gm=1e-6)"). WV, AV, autocovariance, simulation and
// state-space blocks are those of the components, summed.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "latent/process/process.hpp"

namespace latent::process {

class Model {
 public:
  Model() = default;
  Model(const Model& other);
  Model& operator=(const Model& other);
  Model(Model&&) noexcept = default;
  Model& operator=(Model&&) noexcept = default;

  // Parses the text form (MATHS §1 "Text form"); throws InvalidArgument naming the position, the
  // offending token and what was expected. Values may be omitted, positional or named.
  static Model parse(std::string_view text);

  // Appends a component (throws InvalidArgument if null); its sampling rate becomes the model's.
  void add(std::unique_ptr<Process> p);
  std::size_t size() const { return components_.size(); }  // number of components
  const Process& operator[](std::size_t k) const { return *components_[k]; }
  Process& operator[](std::size_t k) { return *components_[k]; }

  // Identifiability (MATHS §1): at most one each of WN, QN, RW, DR. Throws InvalidArgument.
  void require_identifiable() const;

  bool has_values() const;
  std::size_t parameter_count() const;
  Eigen::VectorXd values() const;                 // concatenated per-sample parameters
  void set_values(const Eigen::VectorXd& theta);  // concatenated
  Eigen::VectorXd to_unconstrained() const;
  void set_from_unconstrained(const Eigen::VectorXd& u);
  Eigen::VectorXd d_values_d_unconstrained() const;
  std::vector<std::string> parameter_names() const;  // "GM[2].beta", "WN.sigma2", ...
  // Index of component k's first parameter in values() (k == size() gives parameter_count()).
  std::size_t parameter_offset(std::size_t k) const;

  // Order-independent form for estimators (MATHS §4.3): components sorted by code, AR1 and GM
  // (separately) by φ descending (GM: φ = e^{−β/f}); within a code, components without values
  // follow those with values and keep their relative order. canonical_permutation()[i] is the index
  // in *this of component i of canonical_order().
  std::vector<std::size_t> canonical_permutation() const;
  Model canonical_order() const;

  void set_rate_hz(double f);
  double rate_hz() const { return rate_hz_; }

  // Theoretical WV at scales τ (samples): returns ν(θ); if J != nullptr it is resized to
  // (taus.size() × parameter_count()) and receives ∂ν/∂θᵀ.
  Eigen::VectorXd wavelet_variance(std::span<const double> taus,
                                   Eigen::MatrixXd* J = nullptr) const;
  // Per-component theoretical WV: (taus.size() × size()).
  Eigen::MatrixXd wavelet_variance_components(std::span<const double> taus) const;
  Eigen::VectorXd allan_variance(std::span<const double> n, Eigen::MatrixXd* J = nullptr) const;

  bool stationary() const;
  double autocovariance(std::int64_t h) const;
  double increment_autocovariance(std::int64_t h) const;
  double increment_mean() const;
  // Sum of the components' semivariograms (Process::semivariogram), h = 0 .. out.size() − 1.
  void semivariogram(std::span<double> out) const;

  // Simulates the sum into `out` (overwritten), each component from stream (seed, component index),
  // so the result is the same whatever the thread count. If `components` is non-null it receives
  // each component (size() vectors of out.size()).
  void simulate(std::uint64_t seed, std::span<double> out,
                std::vector<std::vector<double>>* components = nullptr) const;

  // Text form; with values at full precision (parses back to the same numbers). Consecutive
  // components of one code without values print as "k*CODE".
  std::string to_string() const;

 private:
  std::vector<std::unique_ptr<Process>> components_;
  double rate_hz_ = 1.0;
};

}  // namespace latent::process
