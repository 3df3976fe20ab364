// FL: flicker noise X = (1 − B)^{−1/2} e, e ~ WN(σ²) — PL at κ = −1, where the PL variance
// diverges. X is not stationary; its increments ΔX = (1 − B)^{1/2} e are, with the PL
// recursion at κ = +1, which has the closed form (Γ ratios with d = −½)
//   γ_Δ(0) = 4σ²/π,  γ_Δ(h) = γ_Δ(h − 1)(h − 3/2)/(h + 1/2) = −(4σ²/π)/(4h² − 1).
// Σ_{k≥h} 1/(4k² − 1) = 1/(2(2h − 1)) (telescoping) gives the semivariogram exactly:
//   g(h) = ½ Σ_{a,b=1..h} γ_Δ(a − b) = (2σ²/π) Σ_{j=1}^{h} 1/(2j − 1)   (grows like (σ²/π) ln h).
#include <cmath>
#include <numbers>
#include <vector>

#include "latent/core/error.hpp"
#include "process/circulant.hpp"
#include "process/factories.hpp"
#include "process/lag_sums.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

constexpr double kFourOverPi = 4.0 / std::numbers::pi;

class Flicker final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<Flicker>(*this); }
  std::string_view code() const override { return "FL"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"sigma2", Domain::positive, "◇²", "innovation variance per sample"}};
    return info;
  }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    const long m = detail::half_scale(code(), tau);
    // lag_sums.hpp: ν = −(2/τ²) Σ g(h) r(h), per unit σ².
    double g = 0.0, s = 0.0;
    for (long h = 1; h < 2 * m; ++h) {
      g += 0.5 * kFourOverPi / static_cast<double>(2 * h - 1);
      s += g * detail::haar_lag_weight(m, h);
    }
    const double w = -2.0 * s / (tau * tau);
    if (!J.empty()) J[0] = w;
    return values_[0] * w;
  }

  bool stationary() const override { return false; }
  double increment_autocovariance(std::int64_t h) const override {
    require_values("increment_autocovariance");
    const double a = static_cast<double>(h);
    return -values_[0] * kFourOverPi / (4.0 * a * a - 1.0);
  }

  void semivariogram(std::span<double> out) const override {
    require_values("semivariogram");
    double g = 0.0;
    for (std::size_t h = 0; h < out.size(); ++h) {
      if (h) g += 0.5 * kFourOverPi / static_cast<double>(2 * h - 1);
      out[h] = values_[0] * g;
    }
  }

  // The increments are simulated exactly (circulant embedding of γ_Δ; every γ_Δ(h ≥ 1) < 0, so
  // the embedding is non-negative definite) and cumulated from X_1 = 0: the level of a flicker
  // process is not defined, only its increments are.
  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    if (out.size() < 2) return;
    std::vector<double> dx(out.size() - 1, 0.0);
    const double s2 = values_[0];
    detail::simulate_circulant_add(
        rng, dx,
        [&](std::span<double> c) {
          for (std::size_t h = 0; h < c.size(); ++h) {
            const double a = static_cast<double>(h);
            c[h] = -s2 * kFourOverPi / (4.0 * a * a - 1.0);
          }
        },
        code());
    double x = 0.0;
    for (std::size_t i = 1; i < out.size(); ++i) {
      x += dx[i - 1];
      out[i] += x;
    }
  }

  ContinuousBlock continuous_block() const override {
    throw detail::no_state_space(code(), "flicker noise");
  }
  DiscreteBlock discrete_block() const override {
    throw detail::no_state_space(code(), "flicker noise");
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double sd = std::sqrt(values_[0]);
    Eigen::RowVectorXd g(1);
    g << 0.5 / sd;
    return {{"innovation_sigma", "σ", sd, detail::plain(unit), g}};
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_flicker() { return std::make_unique<Flicker>(); }

}  // namespace latent::process
