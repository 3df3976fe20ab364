// PL: stationary power-law (fractionally differenced) noise X = (1 − B)^{κ/2} e, e ~ WN(σ²),
// PSD σ²|2 sin πf|^κ (f in cycles/sample), κ ∈ (−1, 1); Hosking's d = −κ/2, spectral index −κ.
//   γ(0) = σ² Γ(1 + κ)/Γ(1 + κ/2)²,  γ(h) = γ(h − 1)(h − 1 − κ/2)/(h + κ/2)   (Hosking 1981).
// Long memory for κ < 0 (γ(h) ~ h^{−1−κ}), anti-persistent for κ > 0; κ = 0 is white noise.
#include <cmath>
#include <vector>

#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include "latent/core/error.hpp"
#include "process/circulant.hpp"
#include "process/factories.hpp"
#include "process/lag_sums.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

// γ(0)/σ² and its κ-derivative (digamma: d ln Γ(x)/dx = ψ(x)).
double unit_variance(double k) {
  return std::exp(std::lgamma(1.0 + k) - 2.0 * std::lgamma(1.0 + 0.5 * k));
}
double dlog_unit_variance(double k) {
  return boost::math::digamma(1.0 + k) - boost::math::digamma(1.0 + 0.5 * k);
}

// The recursion γ(h) = γ(h − 1)ρ_h, ρ_h = (h − 1 − κ/2)/(h + κ/2), with its κ-derivative by the
// product rule: γ'(h) = γ'(h − 1)ρ_h + γ(h − 1)ρ'_h, ρ'_h = −(h − ½)/(h + κ/2)².
struct UnitAcov {
  double k, g, dg;
  long h = 0;
  explicit UnitAcov(double kappa) : k(kappa) {
    g = unit_variance(k);
    dg = g * dlog_unit_variance(k);
  }
  void next() {
    ++h;
    const double hd = static_cast<double>(h), den = hd + 0.5 * k;
    const double rho = (hd - 1.0 - 0.5 * k) / den, drho = -(hd - 0.5) / (den * den);
    dg = dg * rho + g * drho;
    g *= rho;
  }
};

class PowerLaw final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<PowerLaw>(*this); }
  std::string_view code() const override { return "PL"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"kappa", Domain::correlation, "1",
         "power-law exponent: PSD ∝ |2 sin πf|^kappa (spectral index −kappa, d = −kappa/2)"},
        {"sigma2", Domain::positive, "◇²", "innovation variance per sample"}};
    return info;
  }

  double kappa() const { return values_[0]; }
  double sigma2() const { return values_[1]; }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    const long m = detail::half_scale(code(), tau);
    // lag_sums.hpp, stationary form: ν = γ(0)/τ + (2/τ²) Σ γ(h) r(h), per unit σ².
    UnitAcov a(kappa());
    double s = 0.0, ds = 0.0;
    for (long h = 1; h < 2 * m; ++h) {
      a.next();
      const double r = detail::haar_lag_weight(m, h);
      s += a.g * r;
      ds += a.dg * r;
    }
    UnitAcov a0(kappa());
    const double t2 = tau * tau;
    const double w = a0.g / tau + 2.0 * s / t2, dw = a0.dg / tau + 2.0 * ds / t2;
    if (!J.empty()) {
      J[0] = sigma2() * dw;
      J[1] = w;
    }
    return sigma2() * w;
  }

  bool stationary() const override { return true; }
  double autocovariance(std::int64_t h) const override {
    require_values("autocovariance");
    const double k = kappa(), d = -0.5 * k, g0 = sigma2() * unit_variance(k);
    if (h == 0) return g0;
    if (k == 0.0) return 0.0;
    // Closed form of the recursion (O(1)): ρ(h) = Γ(h + d)Γ(1 − d)/(Γ(h + 1 − d)Γ(d)), with
    // 1/Γ(d) = d/Γ(1 + d) and Γ(h + d)/Γ(h + d + 1 − 2d) from tgamma_delta_ratio (no overflow).
    const double a = static_cast<double>(h < 0 ? -h : h);
    return g0 * d * boost::math::tgamma_ratio(1.0 - d, 1.0 + d) *
           boost::math::tgamma_delta_ratio(a + d, 1.0 - 2.0 * d);
  }

  void semivariogram(std::span<double> out) const override {
    require_values("semivariogram");
    if (out.empty()) return;
    UnitAcov a(kappa());
    const double g0 = a.g;
    out[0] = 0.0;
    for (std::size_t h = 1; h < out.size(); ++h) {
      a.next();
      out[h] = sigma2() * (g0 - a.g);
    }
  }

  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    detail::simulate_circulant_add(
        rng, out,
        [&](std::span<double> c) {
          UnitAcov a(kappa());
          for (std::size_t h = 0; h < c.size(); ++h) {
            if (h) a.next();
            c[h] = sigma2() * a.g;
          }
        },
        code());
  }

  ContinuousBlock continuous_block() const override {
    throw detail::no_state_space(code(), "power-law noise");
  }
  DiscreteBlock discrete_block() const override {
    throw detail::no_state_space(code(), "power-law noise");
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double k = kappa(), v = sigma2() * unit_variance(k), sd = std::sqrt(v);
    Eigen::RowVectorXd gs(2), gi(2);
    gs << 0.5 * sd * dlog_unit_variance(k), 0.5 * sd / sigma2();
    gi << -1.0, 0.0;
    return {{"stationary_sigma", "σ", sd, detail::plain(unit), gs},
            {"spectral_index", "α", -k, "1", gi}};
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_power_law() { return std::make_unique<PowerLaw>(); }

}  // namespace latent::process
