#pragma once
// One latent process (MATHS §1). Every process type derives from Process and lives in its own file
// (src/process/<code>.cpp); the registry (registry.hpp) maps its text code ("WN", "GM", ...) to it.
//
// Parameters are stored per sample (MATHS §1) in the order of parameter_info(); GM is the exception
// that MATHS §1 makes: its β is in 1/s, and it uses the sampling rate set with set_rate_hz().
// Scales τ and cluster sizes n are in samples.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "latent/core/random.hpp"

namespace latent::process {

// Where a parameter lives; fixes its unconstrained transform (MATHS §4.1).
enum class Domain {
  positive,      // (0, ∞): u = ln(v)
  real,          // ℝ: u = v (drift keeps its sign, MATHS §9)
  correlation,   // (−1, 1): u = atanh(v)
  unit,          // (0, 1): u = logit(v); AR1/MA1 under --imu-constraints
  matern_shape,  // (1/2, 10): u = logit((v − 1/2)/9.5); the Matérn shape α
};

// Bounds of Domain::matern_shape: α > 1/2 for a finite variance; 10 caps the smoothness (beyond
// it the sampled process is numerically indistinguishable from a Gaussian-kernel one).
inline constexpr double kMaternShapeLow = 0.5;
inline constexpr double kMaternShapeHigh = 10.0;

// True if v is finite and inside d; domain_text(d) describes d for messages ("(-1, 1)").
bool in_domain(double v, Domain d);
std::string_view domain_text(Domain d);

struct ParameterInfo {
  std::string name;         // as in the text form: "sigma2", "phi", "beta", ...
  Domain domain;            // fixes the transform
  std::string unit;         // in terms of the signal unit ◇: "◇²", "1", "1/s", "◇/sample"
  std::string description;  // one line for --help and reports
};

// A quantity engineers quote (MATHS §1.4), with its gradient with respect to the per-sample
// parameters (for delta-method intervals, MATHS §4.4).
struct EngineeringValue {
  std::string name;    // e.g. "noise_density", "rate_random_walk", "correlation_time"
  std::string symbol;  // e.g. "N", "K", "T_c"
  double value = 0.0;
  std::string unit;             // with the signal unit substituted, e.g. "deg/s/√Hz"
  Eigen::RowVectorXd gradient;  // ∂value/∂(parameters), same order as values()
};

// State-space block of one process (MATHS §1.3). The process value is H x (+ white noise).
struct ContinuousBlock {
  Eigen::MatrixXd F;          // n×n, ẋ = F x + G w
  Eigen::MatrixXd G;          // n×q
  Eigen::MatrixXd Qc;         // q×q PSD of w
  Eigen::MatrixXd H;          // 1×n
  double white_psd = 0.0;     // PSD of an additive white part (WN: σ²/f), not a state
  Eigen::VectorXd x0;         // initial mean
  Eigen::MatrixXd P0;         // initial covariance (stationary where the process is stationary)
  std::vector<bool> diffuse;  // per state: true = diffuse prior (RW, DR)
};

struct DiscreteBlock {        // one sample step: x_{k+1} = Φ x_k + w_k, X_k = H x_k + v_k
  Eigen::MatrixXd Phi;        // n×n
  Eigen::MatrixXd Q;          // n×n Cov(w_k)
  Eigen::MatrixXd H;          // 1×n
  double R = 0.0;             // Var(v_k): the white part (WN σ²)
  Eigen::VectorXd x0;         // mean of x_1
  Eigen::MatrixXd P0;         // Cov(x_1): stationary distribution where stationary
  std::vector<bool> diffuse;  // per state
};

class Process {
 public:
  virtual ~Process() = default;
  virtual std::unique_ptr<Process> clone() const = 0;

  virtual std::string_view code() const = 0;  // "WN", "QN", "RW", "DR", "AR1", "GM", ...
  virtual std::span<const ParameterInfo> parameter_info() const = 0;
  std::size_t size() const { return parameter_info().size(); }

  // Values: empty until set (a model text without values). set_values validates (InvalidArgument
  // naming process, parameter, value and the expected domain).
  bool has_values() const { return values_.size() == static_cast<Eigen::Index>(size()); }
  // Throws InvalidArgument unless the values are set (names the process and `what`).
  void require_values(std::string_view what) const;
  const Eigen::VectorXd& values() const { return values_; }
  void set_values(const Eigen::VectorXd& v);

  // Domains may be tightened (AR1/MA1 to (0, 1) under --imu-constraints).
  Domain domain(std::size_t i) const;
  void set_domain(std::size_t i, Domain d);

  // Unconstrained transform (MATHS §4.1), element-wise: u_i = t_i(v_i).
  Eigen::VectorXd to_unconstrained() const;
  void set_from_unconstrained(const Eigen::VectorXd& u);
  Eigen::VectorXd d_values_d_unconstrained() const;  // diagonal of ∂v/∂u at the current values

  // Sampling rate [Hz]; only processes with physical-unit parameters (GM) depend on it.
  double rate_hz() const { return rate_hz_; }
  virtual void set_rate_hz(double f);

  // Theoretical Haar WV at scale τ samples (MATHS §1.1). If J is non-empty (size()), it receives
  // ∂ν²/∂(parameters).
  virtual double wavelet_variance(double tau, std::span<double> J = {}) const = 0;
  // Theoretical AV at cluster size n samples (MATHS §1.2); default 2·ν²(2n).
  virtual double allan_variance(double n, std::span<double> J = {}) const;

  // Stationary processes give their autocovariance γ(h).
  virtual bool stationary() const = 0;
  virtual double autocovariance(std::int64_t h) const;  // throws InvalidArgument if !stationary()
  // Autocovariance of the increments ΔX_t = X_t − X_{t−1} (stationary for every process here, so
  // the covariance of the Haar WV estimator, MATHS §2.4, follows for any sum), and their mean (DR:
  // ω).
  // Default (stationary X): 2γ(h) − γ(h−1) − γ(h+1).
  virtual double increment_autocovariance(std::int64_t h) const;
  virtual double increment_mean() const { return 0.0; }
  // Semivariogram g(h) = ½ Var(X_{t+h} − X_t) for h = 0 .. out.size() − 1 (every process here has
  // stationary increments, so g exists for the non-stationary ones too). Any zero-sum combination
  // aᵀX has Var(aᵀX) = −Σ_{i,l} a_i a_l g(|i − l|): the regression module (GMWMX) works with g.
  // Default: γ(0) − γ(h) for a stationary process, else from increment_autocovariance; processes
  // whose γ(h) costs O(h) override it with an O(n) recursion.
  virtual void semivariogram(std::span<double> out) const;

  // Exact simulation with stationary start (MATHS §1); ADDS the process to `out` (out[i] += x_i,
  // x_i never depends on the previous content of out, so summing components is order-exact).
  // Throws InvalidArgument if the values are not set.
  virtual void simulate_add(Rng& rng, std::span<double> out) const = 0;

  virtual ContinuousBlock continuous_block() const = 0;  // uses rate_hz()
  virtual DiscreteBlock discrete_block() const = 0;

  // Datasheet quantities (MATHS §1.4); `unit` is the signal unit (may be empty).
  virtual std::vector<EngineeringValue> engineering(std::string_view unit) const = 0;

  // Text form "CODE(name=value,...)" with full precision (round-trips), or "CODE" without values.
  std::string to_string() const;

 protected:
  Process() = default;
  Process(const Process&) = default;
  Process& operator=(const Process&) = default;
  // Hook for extra checks beyond the domain (e.g. none by default).
  virtual void validate(const Eigen::VectorXd& /*v*/) const {}
  // Throws InvalidArgument unless τ is finite and ≥ 2 (names the process and the value).
  void require_scale(double tau) const;
  // Throws InvalidArgument unless J is empty or has size() elements.
  void require_jacobian(std::span<double> J) const;

  Eigen::VectorXd values_;
  std::vector<std::optional<Domain>> domain_override_;
  double rate_hz_ = 1.0;
};

// Interval of an engineering quantity `ev` of process `c` that depends on one parameter only (its
// gradient has a single non-zero entry j): the image of that parameter's interval [lower_j,
// upper_j] under the quantity, ordered. The parameter interval already lies in its domain, so the
// image stays in the quantity's own (GM φ < 1, T_c > 0). False when the quantity depends on several
// parameters or an end is not finite; then the caller uses the delta method. lower/upper: c's
// parameters.
bool engineering_interval_from_parameter(const Process& c, const EngineeringValue& ev,
                                         std::string_view unit, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper, double& lo, double& hi);

}  // namespace latent::process
