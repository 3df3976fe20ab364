// WN: X_t iid N(0, σ²) (MATHS §1).
#include <algorithm>
#include <cmath>

#include "latent/core/error.hpp"
#include "process/factories.hpp"
#include "process/simulation.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

class WhiteNoise final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<WhiteNoise>(*this); }
  std::string_view code() const override { return "WN"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"sigma2", Domain::positive, "◇²", "white-noise variance per sample"}};
    return info;
  }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    if (!J.empty()) J[0] = 1.0 / tau;  // MATHS §1.1: σ²/τ
    return values_[0] / tau;
  }
  double allan_variance(double n, std::span<double> J) const override {
    require_values("allan_variance");
    require_scale(2.0 * n);
    require_jacobian(J);
    if (!J.empty()) J[0] = 1.0 / n;  // MATHS §1.2: σ²/n
    return values_[0] / n;
  }

  bool stationary() const override { return true; }
  double autocovariance(std::int64_t h) const override {
    require_values("autocovariance");
    return h == 0 ? values_[0] : 0.0;
  }
  void semivariogram(std::span<double> out) const override {
    require_values("semivariogram");
    std::fill(out.begin(), out.end(), values_[0]);  // g(h) = σ² for h ≥ 1
    if (!out.empty()) out[0] = 0.0;
  }

  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    const double sd = std::sqrt(values_[0]);
    detail::for_each_normal_block(rng, out.size(), [&](std::span<const double> z, std::size_t o) {
      for (std::size_t j = 0; j < z.size(); ++j) out[o + j] += sd * z[j];
    });
  }

  ContinuousBlock continuous_block() const override {
    require_values("continuous_block");
    ContinuousBlock b;
    b.F.resize(0, 0);
    b.G.resize(0, 0);
    b.Qc.resize(0, 0);
    b.H.resize(1, 0);
    b.white_psd = values_[0] / rate_hz_;  // MATHS §1.3: q = σ²/f
    b.x0.resize(0);
    b.P0.resize(0, 0);
    return b;
  }
  DiscreteBlock discrete_block() const override {
    require_values("discrete_block");
    DiscreteBlock b;
    b.Phi.resize(0, 0);
    b.Q.resize(0, 0);
    b.H.resize(1, 0);
    b.R = values_[0];
    b.x0.resize(0);
    b.P0.resize(0, 0);
    return b;
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double s2 = values_[0], f = rate_hz_;
    EngineeringValue n{"noise_density", "N", std::sqrt(s2 / f), detail::per_sqrt_hz(unit),
                       Eigen::RowVectorXd(1)};
    n.gradient[0] = 0.5 / std::sqrt(s2 * f);  // MATHS §1.4: σ/√f
    EngineeringValue sd{"sigma", "σ", std::sqrt(s2), detail::plain(unit), Eigen::RowVectorXd(1)};
    sd.gradient[0] = 0.5 / std::sqrt(s2);
    return {n, sd};
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_white_noise() { return std::make_unique<WhiteNoise>(); }

}  // namespace latent::process
