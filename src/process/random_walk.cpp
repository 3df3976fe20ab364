// RW: X_t = X_{t−1} + e_t, e_t iid N(0, γ²), X_0 = 0, so X_1 = e_1 (MATHS §1).
#include <cmath>

#include "latent/core/error.hpp"
#include "process/factories.hpp"
#include "process/scalar_blocks.hpp"
#include "process/simulation.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

class RandomWalk final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<RandomWalk>(*this); }
  std::string_view code() const override { return "RW"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"gamma2", Domain::positive, "◇²", "random-walk innovation variance per sample"}};
    return info;
  }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    // MATHS §1.1: γ²(τ² + 2)/(12τ)
    return detail::linear_in_parameter((tau * tau + 2.0) / (12.0 * tau), values_[0], J);
  }
  double allan_variance(double n, std::span<double> J) const override {
    require_values("allan_variance");
    require_scale(2.0 * n);
    require_jacobian(J);
    // MATHS §1.2: (2n² + 1)γ²/(6n)
    return detail::linear_in_parameter((2.0 * n * n + 1.0) / (6.0 * n), values_[0], J);
  }

  bool stationary() const override { return false; }
  double increment_autocovariance(std::int64_t h) const override {
    require_values("increment_autocovariance");
    return h == 0 ? values_[0] : 0.0;  // ΔX_t = e_t
  }
  void semivariogram(std::span<double> out) const override {
    require_values("semivariogram");
    for (std::size_t h = 0; h < out.size(); ++h) out[h] = 0.5 * values_[0] * static_cast<double>(h);
  }

  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    const double sd = std::sqrt(values_[0]);
    double x = 0.0;  // X_0 = 0
    detail::for_each_normal_block(rng, out.size(), [&](std::span<const double> z, std::size_t o) {
      for (std::size_t j = 0; j < z.size(); ++j) {
        x += sd * z[j];
        out[o + j] += x;
      }
    });
  }

  ContinuousBlock continuous_block() const override {
    require_values("continuous_block");
    // MATHS §1.3: q = γ² f; X(0) = 0 by convention, diffuse: a filter on real data does not know
    // the start level.
    return detail::scalar_continuous_block(0.0, values_[0] * rate_hz_, 0.0, true);
  }
  DiscreteBlock discrete_block() const override {
    require_values("discrete_block");
    return detail::scalar_discrete_block(1.0, values_[0], values_[0], true);  // x_1 = e_1
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double g2 = values_[0], f = rate_hz_;
    // MATHS §1.4: rate random walk K = γ√f.
    EngineeringValue k{"rate_random_walk", "K", std::sqrt(g2 * f), detail::times(unit, "√Hz"),
                       Eigen::RowVectorXd(1)};
    k.gradient[0] = 0.5 * std::sqrt(f / g2);
    return {k};
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_random_walk() { return std::make_unique<RandomWalk>(); }

}  // namespace latent::process
