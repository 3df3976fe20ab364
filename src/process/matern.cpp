// MATERN: stationary Matérn process sampled once per sample (Lilly et al. 2017),
//   γ(h) = 2σ²/(Γ(α − ½) 2^{α−½}) |λh|^{α−½} K_{α−½}(|λh|),  γ(0) = σ²,
// λ > 0 per sample (range 1/λ samples), shape α ∈ (½, 10) (α = 1: γ = σ² e^{−λ|h|}, an AR1 with
// φ = e^{−λ}). PSD of the continuous process ∝ (λ² + ω²)^{−α}.
#include <algorithm>
#include <cmath>
#include <vector>

#include <boost/math/special_functions/bessel.hpp>

#include "latent/core/error.hpp"
#include "process/circulant.hpp"
#include "process/factories.hpp"
#include "process/lag_sums.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

// γ(h)/σ² at x = λ|h| ≥ 0 for order ν = α − ½ > 0; x^ν K_ν(x) → Γ(ν)2^{ν−1} as x → 0.
// Boost's K_ν, not libstdc++'s std::cyl_bessel_k: the latter is wrong by up to 1 % for x < 2 at
// orders within 1e-15 of an integer (K_{2+4e-16}(1) = 1.6353 against 1.6248; GCC 12), which an
// optimiser or a finite difference in α lands on.
double unit_matern(double x, double nu) {
  if (x == 0.0) return 1.0;
  if (x > 700.0) return 0.0;  // < e^{−690}: below any contribution to a sum of O(1) terms
  return std::exp((1.0 - nu) * std::log(2.0) - std::lgamma(nu) + nu * std::log(x)) *
         boost::math::cyl_bessel_k(nu, x);
}

// Unit-variance Haar WV (lag_sums.hpp, stationary form). γ is positive and decreasing in h, so
// the sum stops once γ(h) ≤ 1e-17·λ: the rest, ≤ 2m Σ_{h' > h} γ(h') ≲ 2m γ(h)/λ, is below
// 1e-16 of the leading γ(0)/τ·τ² = 2m term.
double unit_wv(double lambda, double alpha, long m) {
  const double nu = alpha - 0.5, tau = 2.0 * static_cast<double>(m);
  double s = 0.0;
  for (long h = 1; h < 2 * m; ++h) {
    const double g = unit_matern(lambda * static_cast<double>(h), nu);
    s += g * detail::haar_lag_weight(m, h);
    if (g <= 1e-17 * std::min(lambda, 1.0)) break;
  }
  return 1.0 / tau + 2.0 * s / (tau * tau);
}

class Matern final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<Matern>(*this); }
  std::string_view code() const override { return "MATERN"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"sigma2", Domain::positive, "◇²", "stationary variance"},
        {"lambda", Domain::positive, "1/sample", "inverse range per sample (range 1/lambda)"},
        {"alpha", Domain::matern_shape, "1", "shape (smoothness + 1/2), in (0.5, 10)"}};
    return info;
  }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    const long m = detail::half_scale(code(), tau);
    const double s2 = values_[0], la = values_[1], al = values_[2];
    const double w = unit_wv(la, al, m);
    if (!J.empty()) {
      J[0] = w;
      // λ and α by finite differences (K_ν's order derivative has no convenient closed form):
      // Richardson-extrapolated central differences D = (4D(h/2) − D(h))/3, truncation O(h⁴),
      // with h = 1e-3·λ and h = 1e-3·min(1, α − ½, 10 − α). The step is not smaller because at
      // small λ the WV at small τ is a difference 1 − γ(1)/σ² ≈ λ²/(4(α − 3/2)) that has lost up
      // to ~5 digits: rounding/h ≈ 1e-11/1e-3 keeps the derivative to ~1e-8 relative.
      auto richardson = [&](auto&& f, double h) {
        const double d1 = (f(h) - f(-h)) / (2.0 * h);
        const double d2 = (f(0.5 * h) - f(-0.5 * h)) / h;
        return (4.0 * d2 - d1) / 3.0;
      };
      J[1] = s2 * richardson([&](double d) { return unit_wv(la + d, al, m); }, 1e-3 * la);
      const double ha = 1e-3 * std::min({1.0, al - kMaternShapeLow, kMaternShapeHigh - al});
      J[2] = s2 * richardson([&](double d) { return unit_wv(la, al + d, m); }, ha);
    }
    return s2 * w;
  }

  bool stationary() const override { return true; }
  double autocovariance(std::int64_t h) const override {
    require_values("autocovariance");
    const double a = static_cast<double>(h < 0 ? -h : h);
    return values_[0] * unit_matern(values_[1] * a, values_[2] - 0.5);
  }

  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    detail::simulate_circulant_add(
        rng, out,
        [&](std::span<double> c) {
          for (std::size_t h = 0; h < c.size(); ++h)
            c[h] = autocovariance(static_cast<std::int64_t>(h));
        },
        code());
  }

  ContinuousBlock continuous_block() const override {
    throw detail::no_state_space(code(), "Matérn process");
  }
  DiscreteBlock discrete_block() const override {
    throw detail::no_state_space(code(), "Matérn process");
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double sd = std::sqrt(values_[0]), la = values_[1];
    Eigen::RowVectorXd gs(3), gr(3);
    gs << 0.5 / sd, 0.0, 0.0;
    gr << 0.0, -1.0 / (la * la), 0.0;
    return {{"stationary_sigma", "σ", sd, detail::plain(unit), gs},
            {"range", "1/λ", 1.0 / la, "sample", gr}};
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_matern() { return std::make_unique<Matern>(); }

}  // namespace latent::process
