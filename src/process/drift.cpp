// DR: X_t = ω t, t = 1..N (MATHS §1); ω keeps its sign (MATHS §9).
#include <cmath>

#include "latent/core/error.hpp"
#include "process/factories.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

class Drift final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<Drift>(*this); }
  std::string_view code() const override { return "DR"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"omega", Domain::real, "◇/sample", "drift (rate ramp) slope per sample"}};
    return info;
  }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    const double w = values_[0];
    if (!J.empty()) J[0] = w * tau * tau / 8.0;  // ∂/∂ω of MATHS §1.1 ω²τ²/16
    return w * w * tau * tau / 16.0;
  }
  double allan_variance(double n, std::span<double> J) const override {
    require_values("allan_variance");
    require_scale(2.0 * n);
    require_jacobian(J);
    const double w = values_[0];
    if (!J.empty()) J[0] = w * n * n;  // MATHS §1.2: ω² n²/2
    return 0.5 * w * w * n * n;
  }

  bool stationary() const override { return false; }
  double increment_autocovariance(std::int64_t /*h*/) const override {
    require_values("increment_autocovariance");
    return 0.0;  // ΔX_t = ω, deterministic
  }
  double increment_mean() const override {
    require_values("increment_mean");
    return values_[0];
  }

  void simulate_add(Rng& /*rng*/, std::span<double> out) const override {
    require_values("simulate");
    const double w = values_[0];
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += w * static_cast<double>(i + 1);
  }

  ContinuousBlock continuous_block() const override {
    require_values("continuous_block");
    // States [X, rate]: Ẋ = rate, rate constant (MATHS §1.3). X(0) = 0, rate = ω f [◇/s].
    ContinuousBlock b;
    b.F = Eigen::MatrixXd::Zero(2, 2);
    b.F(0, 1) = 1.0;
    b.G.resize(2, 0);
    b.Qc.resize(0, 0);
    b.H.resize(1, 2);
    b.H << 1.0, 0.0;
    b.x0.resize(2);
    b.x0 << 0.0, values_[0] * rate_hz_;
    b.P0 = Eigen::MatrixXd::Zero(2, 2);
    b.diffuse = {false, true};  // the rate is unknown to a filter on real data
    return b;
  }
  DiscreteBlock discrete_block() const override {
    require_values("discrete_block");
    DiscreteBlock b;
    b.Phi.resize(2, 2);
    b.Phi << 1.0, 1.0, 0.0, 1.0;
    b.Q = Eigen::MatrixXd::Zero(2, 2);
    b.H.resize(1, 2);
    b.H << 1.0, 0.0;
    b.x0.resize(2);
    b.x0 << values_[0], values_[0];  // X_1 = ω, rate ω per sample
    b.P0 = Eigen::MatrixXd::Zero(2, 2);
    b.diffuse = {false, true};
    return b;
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    // MATHS §1.4: rate ramp ω·f.
    EngineeringValue r{"rate_ramp", "R", values_[0] * rate_hz_, detail::per_second(unit),
                       Eigen::RowVectorXd(1)};
    r.gradient[0] = rate_hz_;
    return {r};
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_drift() { return std::make_unique<Drift>(); }

}  // namespace latent::process
