#include "starting_values.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace latent::gmwm::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool is_correlated(const process::Process& p) {
  for (const auto& info : p.parameter_info()) {
    if (info.name == "phi" || info.name == "beta" || info.name == "lambda") return true;
  }
  return false;
}

// ν̂ at scale τ by log–log linear interpolation (clamped to the ends).
double wv_at(std::span<const double> taus, const Eigen::VectorXd& nu, double tau) {
  const auto J = static_cast<Eigen::Index>(taus.size());
  if (tau <= taus[0]) return nu(0);
  if (tau >= taus[J - 1]) return nu(J - 1);
  for (Eigen::Index j = 1; j < J; ++j) {
    if (tau <= taus[j]) {
      const double w = std::log(tau / taus[j - 1]) / std::log(taus[j] / taus[j - 1]);
      return std::exp((1 - w) * std::log(nu(j - 1)) + w * std::log(nu(j)));
    }
  }
  return nu(J - 1);
}

double clamp_corr(double phi, process::Domain d) {
  if (d == process::Domain::unit) return std::clamp(phi, 1e-6, 1.0 - 1e-6);
  return std::clamp(phi, -1.0 + 1e-6, 1.0 - 1e-6);
}

// Sets a correlated component to the bump with stationary variance s2 and parameter φ (MATERN:
// α = 1, the exponential covariance σ² e^{−λ|h|} of an AR1 with φ = e^{−λ}).
void set_correlated(process::Process& p, double phi, double s2, double base) {
  const auto info = p.parameter_info();
  Eigen::VectorXd v(static_cast<Eigen::Index>(info.size()));
  bool has_phi = false;
  for (std::size_t i = 0; i < info.size(); ++i) {
    if (info[i].name == "phi") has_phi = true;
  }
  for (std::size_t i = 0; i < info.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const auto dom = p.domain(i);
    const std::string& n = info[i].name;
    if (n == "phi") {
      v(ii) = clamp_corr(phi, dom);
    } else if (n == "beta") {
      v(ii) = -std::log(std::clamp(phi, 1e-6, 1.0 - 1e-12)) * p.rate_hz();  // MATHS 1 (GM)
    } else if (n == "sigma2_gm") {
      v(ii) = s2;
    } else if (n == "sigma2" && has_phi) {
      const double ph = clamp_corr(phi, dom);
      v(ii) = s2 * (1.0 - ph * ph);  // innovation variance of a stationary AR1
    } else if (n == "lambda") {
      v(ii) = -std::log(std::clamp(phi, 1e-6, 1.0 - 1e-12));
    } else if (n == "alpha") {
      v(ii) = 1.0;
    } else if (n == "sigma2") {
      v(ii) = s2;  // MATERN: σ² is the stationary variance
    } else if (dom == process::Domain::positive) {
      v(ii) = base;
    } else if (dom == process::Domain::real) {
      v(ii) = 0.0;
    } else {
      v(ii) = 0.3;
    }
  }
  p.set_values(v);
}

void set_generic(process::Process& p, double base) {
  const auto info = p.parameter_info();
  Eigen::VectorXd v(static_cast<Eigen::Index>(info.size()));
  for (std::size_t i = 0; i < info.size(); ++i) {
    const auto dom = p.domain(i);
    v(static_cast<Eigen::Index>(i)) = dom == process::Domain::positive ? base
                                      : dom == process::Domain::real   ? 0.0
                                                                       : 0.3;
  }
  p.set_values(v);
}

// Least-squares slope of log ν̂ against log τ over the upper half of the scales (at least two).
double upper_log_slope(std::span<const double> taus, const Eigen::VectorXd& nu) {
  const auto J = static_cast<Eigen::Index>(taus.size());
  const Eigen::Index j0 = std::max<Eigen::Index>(0, std::min(J / 2, J - 2));
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (Eigen::Index j = j0; j < J; ++j) {
    if (!(nu(j) > 0)) continue;
    const double x = std::log(taus[j]), y = std::log(nu(j));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    n += 1;
  }
  const double den = n * sxx - sx * sx;
  return n >= 2 && den > 0 ? (n * sxy - sx * sy) / den : -1.0;
}

// PL / FL: the power law that carries the fraction `frac` of ν̂ at the largest scale, with κ from
// the upper log–log slope (ν_PL ∝ τ^{−1−κ} for τ ≫ 1; FL: κ = −1, a flat WV).
void set_power_law(process::Process& p, std::span<const double> taus, const Eigen::VectorXd& nu,
                   double frac) {
  const auto J = static_cast<Eigen::Index>(taus.size());
  const double tau_top = taus[J - 1];
  Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
  if (p.code() == "PL") {
    v << std::clamp(-1.0 - upper_log_slope(taus, nu), -0.9, 0.9), 1.0;
  } else {
    v << 1.0;
  }
  p.set_values(v);
  const double unit = p.wavelet_variance(tau_top);
  v(v.size() - 1) = std::max(frac * nu(J - 1) / unit, 1e-300);
  p.set_values(v);
}

}  // namespace

std::vector<process::Model> starting_candidates(const process::Model& canonical,
                                                std::span<const double> taus,
                                                const Eigen::VectorXd& nu_hat, double drift_sign) {
  const auto J = static_cast<Eigen::Index>(taus.size());
  // Upper bounds: every component's WV is positive, so each parameter is at most what the
  // empirical WV allows at every scale (MATHS 1.1 inverted).
  double ub_wn = kInf, ub_qn = kInf, ub_rw = kInf, ub_dr = kInf;
  for (Eigen::Index j = 0; j < J; ++j) {
    const double t = taus[j], v = nu_hat(j);
    ub_wn = std::min(ub_wn, v * t);
    ub_qn = std::min(ub_qn, v * t * t / 6.0);
    ub_rw = std::min(ub_rw, 12.0 * v * t / (t * t + 2.0));
    ub_dr = std::min(ub_dr, 4.0 * std::sqrt(v) / t);
  }
  const double base = nu_hat(0) * taus[0] * 0.1;

  int n_corr = 0;
  process::Domain corr_domain = process::Domain::correlation;
  for (std::size_t k = 0; k < canonical.size(); ++k) {
    if (is_correlated(canonical[k])) {
      ++n_corr;
      const auto info = canonical[k].parameter_info();
      for (std::size_t i = 0; i < info.size(); ++i) {
        if (info[i].name == "phi") corr_domain = canonical[k].domain(i);
      }
    }
  }

  // Peak-scale configurations for the correlated components, in log₂τ (MATHS 4.3: "a bump whose
  // peak scale gives φ"). The WV of an AR1 with correlation time T peaks near τ ≈ 3.79 T
  // (AV peak at 1.893 T_c, MATHS 1.2, and AV(n) = 2ν²(2n)), with ν²_peak ≈ 0.19 σ²_gm.
  struct Config {
    std::vector<double> phi;
    std::vector<double> log2tau;
  };
  std::vector<Config> configs;
  const double lo = std::log2(taus[0]);
  const double hi = std::log2(taus[J - 1]);
  if (n_corr == 0) {
    configs.push_back({});
  } else {
    for (double s : {0.5, 0.15, 0.85}) {
      Config c;
      for (int m = 0; m < n_corr; ++m) c.log2tau.push_back(lo + (m + s) / n_corr * (hi - lo));
      configs.push_back(c);
    }
    // The fastest one nearly white (small φ), and, when allowed, negative.
    for (double phi0 : {0.1, -0.5}) {
      if (phi0 < 0 && corr_domain == process::Domain::unit) continue;
      Config c;
      c.phi.push_back(phi0);
      for (int m = 1; m < n_corr; ++m)
        c.log2tau.push_back(lo + (m - 0.5) / (n_corr - 0.5) * (hi - lo));
      configs.push_back(c);
    }
  }

  std::vector<process::Model> out;
  for (const auto& cfg : configs) {
    for (double frac : {0.7, 0.1}) {
      process::Model m(canonical);
      int corr_index = 0;
      const std::size_t n_fixed_phi = cfg.phi.size();
      for (std::size_t k = 0; k < m.size(); ++k) {
        auto& p = m[k];
        const std::string code(p.code());
        Eigen::VectorXd v(1);
        if (code == "WN") {
          v(0) = frac * ub_wn;
          p.set_values(v);
        } else if (code == "QN") {
          v(0) = frac * ub_qn;
          p.set_values(v);
        } else if (code == "RW") {
          v(0) = frac * ub_rw;
          p.set_values(v);
        } else if (code == "DR") {
          v(0) = drift_sign * std::sqrt(frac) * ub_dr;
          p.set_values(v);
        } else if (code == "PL" || code == "FL") {
          set_power_law(p, taus, nu_hat, frac);
        } else if (is_correlated(p)) {
          const auto ci = static_cast<std::size_t>(corr_index++);
          double phi, s2;
          if (ci < n_fixed_phi) {
            phi = cfg.phi[ci];
            // Nearly white: its variance is bounded by the WN-like upper bound.
            s2 = frac * ub_wn;
          } else {
            const double tau_star = std::exp2(cfg.log2tau[ci - n_fixed_phi]);
            phi = std::exp(-3.79 / tau_star);
            s2 = frac * wv_at(taus, nu_hat, tau_star) / 0.19;
          }
          set_correlated(p, phi, s2, base);
        } else {
          set_generic(p, base);
        }
      }
      out.push_back(std::move(m));
    }
  }
  return out;
}

}  // namespace latent::gmwm::detail
