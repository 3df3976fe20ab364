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

// γ(h)/σ² for h = 1, 2, … and, optionally, its λ-derivative from d/dx[x^ν K_ν(x)] =
// −x^ν K_{ν−1}(x) (K_{−μ} = K_μ), up to the lag where γ is negligible. γ is positive and
// decreasing in h, so the sequence stops once γ(h) ≤ 1e-17·λ: the rest of a Haar sum, ≤ 2m
// Σ_{h' > h} γ(h') ≲ 2m γ(h)/λ, is below 1e-16 of its leading γ(0)/τ·τ² = 2m term.
struct LagSequence {
  double lambda = 0.0, nu = 0.0;
  bool with_derivative = false;
  bool complete = false;      // reached the cutoff: no further lag contributes
  std::vector<double> g, dg;  // index h − 1
};

// Cached per thread (a few (λ, ν) pairs, most recent last): a model's WV at J scales, and the
// α differences, reuse one sequence instead of recomputing min(τ_j, H) Bessel functions per
// scale. The numbers are those of a fresh computation (each term is computed the same way), so
// results do not depend on the cache or the thread.
const LagSequence& lag_sequence(double lambda, double nu, bool derivative, long hmax) {
  constexpr std::size_t kEntries = 8;
  thread_local std::vector<LagSequence> cache;
  auto it = std::find_if(cache.begin(), cache.end(), [&](const LagSequence& q) {
    return q.lambda == lambda && q.nu == nu && (q.with_derivative || !derivative);
  });
  if (it == cache.end()) {
    if (cache.size() == kEntries) cache.erase(cache.begin());
    cache.push_back({lambda, nu, derivative, false, {}, {}});
  } else {
    std::rotate(it, it + 1, cache.end());
  }
  LagSequence& q = cache.back();
  const double c = std::exp((1.0 - nu) * std::log(2.0) - std::lgamma(nu));
  while (!q.complete && static_cast<long>(q.g.size()) < hmax) {
    const double h = static_cast<double>(q.g.size() + 1), x = lambda * h;
    const double g = unit_matern(x, nu);
    q.g.push_back(g);
    if (q.with_derivative) {
      q.dg.push_back(x <= 700.0 ? -c * std::exp(nu * std::log(x)) *
                                      boost::math::cyl_bessel_k(std::abs(nu - 1.0), x) * h
                                : 0.0);
    }
    if (g <= 1e-17 * std::min(lambda, 1.0)) q.complete = true;
  }
  return q;
}

// Unit-variance Haar WV (lag_sums.hpp, stationary form) and, if dw_dlambda is non-null, its
// λ-derivative.
double unit_wv(double lambda, double alpha, long m, double* dw_dlambda = nullptr) {
  const double tau = 2.0 * static_cast<double>(m);
  const LagSequence& q = lag_sequence(lambda, alpha - 0.5, dw_dlambda != nullptr, 2 * m - 1);
  const long H = std::min(2 * m - 1, static_cast<long>(q.g.size()));
  double s = 0.0, ds = 0.0;
  for (long h = 1; h <= H; ++h) {
    const double r = detail::haar_lag_weight(m, h);
    s += q.g[static_cast<std::size_t>(h - 1)] * r;
    if (dw_dlambda) ds += q.dg[static_cast<std::size_t>(h - 1)] * r;
  }
  if (dw_dlambda) *dw_dlambda = 2.0 * ds / (tau * tau);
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
    double dw_dla = 0.0;
    const double w = unit_wv(la, al, m, J.empty() ? nullptr : &dw_dla);
    if (!J.empty()) {
      J[0] = w;
      J[1] = s2 * dw_dla;
      // α by finite differences (K_ν's order derivative has no convenient closed form):
      // Richardson-extrapolated central differences D = (4D(h/2) − D(h))/3, truncation O(h⁴),
      // h = 1e-3·min(1, α − ½, 10 − α). The step is not smaller because at small λ the WV at
      // small τ is a difference 1 − γ(1)/σ² ≈ λ²/(4(α − 3/2)) that has lost up to ~5 digits:
      // rounding/h ≈ 1e-11/1e-3 keeps the derivative to ~1e-8 relative.
      auto at = [&](double d) { return unit_wv(la, al + d, m); };
      const double ha = 1e-3 * std::min({1.0, al - kMaternShapeLow, kMaternShapeHigh - al});
      const double d1 = (at(ha) - at(-ha)) / (2.0 * ha), d2 = (at(0.5 * ha) - at(-0.5 * ha)) / ha;
      J[2] = s2 * (4.0 * d2 - d1) / 3.0;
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
        code(), min_embedding());
  }

  // An embedding whose half-size reaches λh = 50 + 3(α − ½) (γ < 1e-20 there for every α < 10):
  // the smooth Matérn's circulant is then non-negative definite to rounding whatever n. Capped
  // at 2^24.
  std::size_t min_embedding() const {
    const double half = (50.0 + 3.0 * (values_[2] - 0.5)) / values_[1];
    return half < static_cast<double>(1u << 23) ? 2 * static_cast<std::size_t>(std::ceil(half)) : 0;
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
