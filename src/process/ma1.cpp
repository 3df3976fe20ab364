// MA1: X_t = e_t + θe_{t−1}, e_t ~ N(0, σ²) (MATHS §1).
#include <cmath>

#include "latent/core/error.hpp"
#include "process/factories.hpp"
#include "process/simulation.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

class Ma1 final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<Ma1>(*this); }
  std::string_view code() const override { return "MA1"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"theta", Domain::correlation, "1", "moving-average coefficient per sample"},
        {"sigma2", Domain::positive, "◇²", "innovation variance per sample"}};
    return info;
  }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    const double th = values_[0], s2 = values_[1], t2 = tau * tau;
    const double g = ((1.0 + th) * (1.0 + th) * tau - 6.0 * th) / t2;  // MATHS §1.1
    if (!J.empty()) {
      J[0] = s2 * (2.0 * (1.0 + th) * tau - 6.0) / t2;
      J[1] = g;
    }
    return s2 * g;
  }

  bool stationary() const override { return true; }
  double autocovariance(std::int64_t h) const override {
    require_values("autocovariance");
    const double th = values_[0], s2 = values_[1];
    if (h == 0) return s2 * (1.0 + th * th);
    if (h == 1 || h == -1) return s2 * th;
    return 0.0;
  }

  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    const double th = values_[0], sd = std::sqrt(values_[1]);
    double e_prev = sd * rng.normal();  // e_0: the start is stationary by construction
    detail::for_each_normal_block(rng, out.size(), [&](std::span<const double> z, std::size_t o) {
      for (std::size_t j = 0; j < z.size(); ++j) {
        const double e = sd * z[j];
        out[o + j] += e + th * e_prev;
        e_prev = e;
      }
    });
  }

  ContinuousBlock continuous_block() const override {
    throw InvalidArgument(
        "MA1 has no continuous-time state-space block (it is a discrete-time model); use "
        "discrete_block()");
  }
  DiscreteBlock discrete_block() const override {
    require_values("discrete_block");
    // x_k = [e_k, e_{k−1}], X_k = e_k + θe_{k−1}.
    DiscreteBlock b;
    b.Phi = Eigen::MatrixXd::Zero(2, 2);
    b.Phi(1, 0) = 1.0;
    b.Q = Eigen::MatrixXd::Zero(2, 2);
    b.Q(0, 0) = values_[1];
    b.H.resize(1, 2);
    b.H << 1.0, values_[0];
    b.x0 = Eigen::VectorXd::Zero(2);
    b.P0 = values_[1] * Eigen::MatrixXd::Identity(2, 2);
    b.diffuse = {false, false};
    return b;
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double th = values_[0], s2 = values_[1], v = s2 * (1.0 + th * th), sd = std::sqrt(v);
    Eigen::RowVectorXd g(2);
    g << 0.5 / sd * 2.0 * th * s2, 0.5 / sd * (1.0 + th * th);
    return {{"stationary_sigma", "σ", sd, detail::plain(unit), g}};
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_ma1() { return std::make_unique<Ma1>(); }

}  // namespace latent::process
