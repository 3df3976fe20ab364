// ARMA11: X_t = φX_{t−1} + e_t + θe_{t−1}, e_t ~ N(0, σ²), stationary start (MATHS §1).
#include <cmath>

#include "latent/core/error.hpp"
#include "process/ar1_math.hpp"
#include "process/factories.hpp"
#include "process/number_text.hpp"
#include "process/simulation.hpp"
#include "process/unit_text.hpp"

namespace latent::process {
namespace {

class Arma11 final : public Process {
 public:
  std::unique_ptr<Process> clone() const override { return std::make_unique<Arma11>(*this); }
  std::string_view code() const override { return "ARMA11"; }
  std::span<const ParameterInfo> parameter_info() const override {
    static const ParameterInfo info[] = {
        {"phi", Domain::correlation, "1", "autoregressive coefficient per sample"},
        {"theta", Domain::correlation, "1", "moving-average coefficient per sample"},
        {"sigma2", Domain::positive, "◇²", "innovation variance per sample"}};
    return info;
  }

  double phi() const { return values_[0]; }
  double theta() const { return values_[1]; }
  double sigma2() const { return values_[2]; }
  double one_minus_phi2() const { return (1.0 - phi()) * (1.0 + phi()); }

  double wavelet_variance(double tau, std::span<double> J) const override {
    require_values("wavelet_variance");
    require_scale(tau);
    require_jacobian(J);
    return phi() > 0.5 ? wv_stable(tau, J) : wv_direct(tau, J);
  }

  bool stationary() const override { return true; }
  double autocovariance(std::int64_t h) const override {
    require_values("autocovariance");
    const double p = phi(), t = theta(), s2 = sigma2(), a = one_minus_phi2();
    const std::int64_t k = h < 0 ? -h : h;
    if (k == 0) return s2 * (1.0 + 2.0 * t * p + t * t) / a;
    return s2 * (1.0 + t * p) * (p + t) * std::pow(p, static_cast<double>(k - 1)) / a;
  }

  void simulate_add(Rng& rng, std::span<double> out) const override {
    require_values("simulate");
    const double p = phi(), t = theta(), sd = std::sqrt(sigma2());
    // Stationary (X_0, e_0): X_0 − e_0 = φX_{−1} + θe_{−1} is independent of e_0 with variance
    // γ(0) − σ² = σ²(φ + θ)²/(1 − φ²).
    double e_prev = sd * rng.normal();
    double x = e_prev + sd * std::abs(p + t) / std::sqrt(one_minus_phi2()) * rng.normal();
    detail::for_each_normal_block(rng, out.size(), [&](std::span<const double> z, std::size_t o) {
      for (std::size_t j = 0; j < z.size(); ++j) {
        const double e = sd * z[j];
        x = p * x + e + t * e_prev;
        e_prev = e;
        out[o + j] += x;
      }
    });
  }

  ContinuousBlock continuous_block() const override {
    throw InvalidArgument(
        "ARMA11 has no continuous-time state-space block here (a discrete-time model); use "
        "discrete_block()");
  }
  DiscreteBlock discrete_block() const override {
    require_values("discrete_block");
    // x_k = [X_k, e_k]: X_{k+1} = φX_k + θe_k + e_{k+1}, w_k = e_{k+1}[1, 1]ᵀ.
    const double p = phi(), t = theta(), s2 = sigma2();
    DiscreteBlock b;
    b.Phi.resize(2, 2);
    b.Phi << p, t, 0.0, 0.0;
    b.Q = Eigen::MatrixXd::Constant(2, 2, s2);
    b.H.resize(1, 2);
    b.H << 1.0, 0.0;
    b.x0 = Eigen::VectorXd::Zero(2);
    b.P0.resize(2, 2);
    b.P0 << autocovariance(0), s2, s2, s2;
    b.diffuse = {false, false};
    return b;
  }

  std::vector<EngineeringValue> engineering(std::string_view unit) const override {
    require_values("engineering");
    const double p = phi(), t = theta(), s2 = sigma2(), a = one_minus_phi2();
    const double num = 1.0 + 2.0 * t * p + t * t, v = s2 * num / a, sd = std::sqrt(v);
    Eigen::RowVectorXd g(3);
    g << 0.5 / sd * s2 * (2.0 * t * a + num * 2.0 * p) / (a * a),
        0.5 / sd * s2 * (2.0 * p + 2.0 * t) / a, 0.5 / sd * num / a;
    return {{"stationary_sigma", "σ", sd, detail::plain(unit), g}};
  }

 private:
  // φ > 1/2: γ(h) = Aφ^|h| + Bδ_h0 with A = σ²(1 + θφ)(φ + θ)/(φ(1 − φ²)), B = −σ²θ/φ, so
  // ν = A·w_AR1(φ) + B/τ with the stable unit AR(1) WV.
  double wv_stable(double tau, std::span<double> J) const {
    const double p = phi(), t = theta(), s2 = sigma2();
    const auto u = detail::ar1_unit_wv(p, tau);
    const double P = (1.0 + t * p) * (p + t), D = p * one_minus_phi2();
    const double A = s2 * P / D, B = -s2 * t / p;
    const double nu = A * u.w + B / tau;
    if (!J.empty()) {
      const double P_phi = t * (p + t) + (1.0 + t * p), P_th = p * (p + t) + (1.0 + t * p);
      const double D_phi = 1.0 - 3.0 * p * p;
      const double A_phi = s2 * (P_phi * D - P * D_phi) / (D * D), A_th = s2 * P_th / D;
      const double B_phi = s2 * t / (p * p), B_th = -s2 / p;
      J[0] = A_phi * u.w + A * u.dw_dparam + B_phi / tau;
      J[1] = A_th * u.w + B_th / tau;
      J[2] = nu / s2;
    }
    return nu;
  }

  // MATHS §1.1 as printed: ν = −2σ²K/Dn.
  double wv_direct(double tau, std::span<double> J) const {
    const double p = phi(), t = theta(), s2 = sigma2(), m = 0.5 * tau;
    if (p < 0.0 && m != std::floor(m)) {
      throw InvalidArgument(
          "ARMA11 wavelet variance: phi = " + detail::format_double(p) +
          " < 0 needs an even integer scale; got tau = " + detail::format_double(tau));
    }
    const double pt = std::pow(p, tau), pm = std::pow(p, m);
    const double G = pt - 4.0 * pm + 3.0;
    const double P = (t + p) * (1.0 + t * p);
    const double K = -P * G - 0.5 * (1.0 + t) * (1.0 + t) * (p * p - 1.0) * tau;
    const double om = p - 1.0;
    const double Dn = om * om * om * (p + 1.0) * tau * tau;
    const double nu = -2.0 * s2 * K / Dn;
    if (!J.empty()) {
      const double dG = tau * std::pow(p, tau - 1.0) - 4.0 * m * std::pow(p, m - 1.0);
      const double P_phi = (1.0 + t * p) + (t + p) * t, P_th = (1.0 + t * p) + (t + p) * p;
      const double K_phi = -P_phi * G - P * dG - (1.0 + t) * (1.0 + t) * p * tau;
      const double K_th = -P_th * G - (1.0 + t) * (p * p - 1.0) * tau;
      const double Dn_phi = tau * tau * om * om * (4.0 * p + 2.0);
      J[0] = -2.0 * s2 * (K_phi * Dn - K * Dn_phi) / (Dn * Dn);
      J[1] = -2.0 * s2 * K_th / Dn;
      J[2] = nu / s2;
    }
    return nu;
  }
};

}  // namespace

std::unique_ptr<Process> detail::make_arma11() { return std::make_unique<Arma11>(); }

}  // namespace latent::process
