// Process base: values and domains, unconstrained transforms (MATHS §4.1), default AV, text form.
#include "latent/process/process.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "latent/core/error.hpp"
#include "latent/core/series.hpp"
#include "process/number_text.hpp"

namespace latent::process {

std::string_view domain_text(Domain d) {
  switch (d) {
    case Domain::positive:
      return "(0, inf)";
    case Domain::real:
      return "a finite real number";
    case Domain::correlation:
      return "(-1, 1)";
    case Domain::unit:
      return "(0, 1)";
    case Domain::matern_shape:
      return "(0.5, 10)";
  }
  return "?";
}

bool in_domain(double v, Domain d) {
  if (!std::isfinite(v)) return false;
  switch (d) {
    case Domain::positive:
      return v > 0.0;
    case Domain::real:
      return true;
    case Domain::correlation:
      return v > -1.0 && v < 1.0;
    case Domain::unit:
      return v > 0.0 && v < 1.0;
    case Domain::matern_shape:
      return v > kMaternShapeLow && v < kMaternShapeHigh;
  }
  return false;
}

namespace {

double logistic(double u) { return 1.0 / (1.0 + std::exp(-u)); }

}  // namespace

void Process::set_values(const Eigen::VectorXd& v) {
  const auto info = parameter_info();
  if (v.size() != static_cast<Eigen::Index>(info.size())) {
    throw InvalidArgument(std::string(code()) + ": expected " + std::to_string(info.size()) +
                          " parameter values, got " + std::to_string(v.size()));
  }
  for (std::size_t i = 0; i < info.size(); ++i) {
    const Domain d = domain(i);
    const double x = v[static_cast<Eigen::Index>(i)];
    if (!in_domain(x, d)) {
      throw InvalidArgument(std::string(code()) + " parameter " + info[i].name + " = " +
                            detail::format_double(x) + " is outside its domain; expected " +
                            std::string(domain_text(d)));
    }
  }
  validate(v);
  values_ = v;
}

Domain Process::domain(std::size_t i) const {
  const auto info = parameter_info();
  if (i >= info.size()) {
    throw InvalidArgument(std::string(code()) + ": parameter index " + std::to_string(i) +
                          " out of range; expected < " + std::to_string(info.size()));
  }
  if (i < domain_override_.size() && domain_override_[i]) return *domain_override_[i];
  return info[i].domain;
}

void Process::set_domain(std::size_t i, Domain d) {
  const auto info = parameter_info();
  if (i >= info.size()) {
    throw InvalidArgument(std::string(code()) + ": parameter index " + std::to_string(i) +
                          " out of range; expected < " + std::to_string(info.size()));
  }
  // Only tightening makes sense: a correlation may become (0, 1); nothing else changes domain.
  const Domain base = info[i].domain;
  if (d != base && !(base == Domain::correlation && d == Domain::unit)) {
    throw InvalidArgument(std::string(code()) + " parameter " + info[i].name +
                          ": domain override to " + std::string(domain_text(d)) +
                          " not allowed; only a correlation may be restricted to (0, 1)");
  }
  if (has_values() && !in_domain(values_[static_cast<Eigen::Index>(i)], d)) {
    throw InvalidArgument(std::string(code()) + " parameter " + info[i].name + " = " +
                          detail::format_double(values_[static_cast<Eigen::Index>(i)]) +
                          " is outside the new domain " + std::string(domain_text(d)));
  }
  domain_override_.resize(info.size());
  domain_override_[i] = d;
}

Eigen::VectorXd Process::to_unconstrained() const {
  require_values("to_unconstrained");
  Eigen::VectorXd u(values_.size());
  for (Eigen::Index i = 0; i < values_.size(); ++i) {
    const double v = values_[i];
    switch (domain(static_cast<std::size_t>(i))) {
      case Domain::positive:
        u[i] = std::log(v);
        break;
      case Domain::real:
        u[i] = v;
        break;
      case Domain::correlation:
        u[i] = std::atanh(v);
        break;
      case Domain::unit:
        u[i] = std::log(v) - std::log1p(-v);
        break;
      case Domain::matern_shape:
        u[i] = std::log(v - kMaternShapeLow) - std::log(kMaternShapeHigh - v);
        break;
    }
  }
  return u;
}

void Process::set_from_unconstrained(const Eigen::VectorXd& u) {
  if (u.size() != static_cast<Eigen::Index>(size())) {
    throw InvalidArgument(std::string(code()) + ": expected " + std::to_string(size()) +
                          " unconstrained values, got " + std::to_string(u.size()));
  }
  Eigen::VectorXd v(u.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    switch (domain(static_cast<std::size_t>(i))) {
      case Domain::positive:
        v[i] = std::exp(u[i]);
        break;
      case Domain::real:
        v[i] = u[i];
        break;
      case Domain::correlation:
        v[i] = std::tanh(u[i]);
        break;
      case Domain::unit:
        v[i] = logistic(u[i]);
        break;
      case Domain::matern_shape:
        v[i] = kMaternShapeLow + (kMaternShapeHigh - kMaternShapeLow) * logistic(u[i]);
        break;
    }
  }
  // An extreme u maps onto the boundary in floating point (tanh(20) == 1); set_values then
  // reports it, which is what an optimiser that ran off to infinity deserves.
  set_values(v);
}

Eigen::VectorXd Process::d_values_d_unconstrained() const {
  require_values("d_values_d_unconstrained");
  Eigen::VectorXd d(values_.size());
  for (Eigen::Index i = 0; i < values_.size(); ++i) {
    const double v = values_[i];
    switch (domain(static_cast<std::size_t>(i))) {
      case Domain::positive:
        d[i] = v;  // v = e^u
        break;
      case Domain::real:
        d[i] = 1.0;
        break;
      case Domain::correlation:
        d[i] = (1.0 - v) * (1.0 + v);  // v = tanh u
        break;
      case Domain::unit:
        d[i] = v * (1.0 - v);  // v = logistic u
        break;
      case Domain::matern_shape:  // v = a + (b − a) logistic u
        d[i] =
            (v - kMaternShapeLow) * (kMaternShapeHigh - v) / (kMaternShapeHigh - kMaternShapeLow);
        break;
    }
  }
  return d;
}

void Process::set_rate_hz(double f) {
  require_valid_rate(f, std::string(code()) + " rate_hz");
  rate_hz_ = f;
}

double Process::allan_variance(double n, std::span<double> J) const {
  // MATHS §1.2: AV(n) = 2 ν²(2n) exactly.
  if (!(std::isfinite(n) && n >= 1.0)) {
    throw InvalidArgument(std::string(code()) + " allan_variance: cluster size n = " +
                          detail::format_double(n) + "; expected a finite n >= 1");
  }
  const double av = 2.0 * wavelet_variance(2.0 * n, J);
  for (double& g : J) g *= 2.0;
  return av;
}

double Process::autocovariance(std::int64_t /*h*/) const {
  throw InvalidArgument(std::string(code()) +
                        " is not stationary: it has no autocovariance (use "
                        "increment_autocovariance)");
}

double Process::increment_autocovariance(std::int64_t h) const {
  // ΔX_t = X_t − X_{t−1}: Cov(ΔX_t, ΔX_{t+h}) = 2γ(h) − γ(h−1) − γ(h+1).
  return 2.0 * autocovariance(h) - autocovariance(h - 1) - autocovariance(h + 1);
}

void Process::semivariogram(std::span<double> out) const {
  require_values("semivariogram");
  if (out.empty()) return;
  if (stationary()) {
    const double g0 = autocovariance(0);
    out[0] = 0.0;
    for (std::size_t h = 1; h < out.size(); ++h)
      out[h] = g0 - autocovariance(static_cast<std::int64_t>(h));
    return;
  }
  // V(h) = Var(X_{t+h} − X_t) = Σ_{a,b=1..h} γ_Δ(a − b): V(h) − V(h−1) = γ_Δ(0) + 2 Σ_{m=1}^{h−1}
  // γ_Δ(m).
  out[0] = 0.0;
  const double d0 = increment_autocovariance(0);
  double tail = 0.0, v = 0.0;  // tail = Σ_{m=1}^{h−1} γ_Δ(m)
  for (std::size_t h = 1; h < out.size(); ++h) {
    if (h >= 2) tail += increment_autocovariance(static_cast<std::int64_t>(h - 1));
    v += d0 + 2.0 * tail;
    out[h] = 0.5 * v;
  }
}

std::string Process::to_string() const {
  std::string s(code());
  if (!has_values()) return s;
  const auto info = parameter_info();
  s += '(';
  for (std::size_t i = 0; i < info.size(); ++i) {
    if (i) s += ',';
    s += info[i].name;
    s += '=';
    s += detail::format_double(values_[static_cast<Eigen::Index>(i)]);
  }
  s += ')';
  return s;
}

void Process::require_values(std::string_view what) const {
  if (!has_values()) {
    throw InvalidArgument(std::string(code()) + " " + std::string(what) +
                          ": parameter values are not set; expected set_values() first");
  }
}

void Process::require_scale(double tau) const {
  if (!(std::isfinite(tau) && tau >= 2.0)) {
    throw InvalidArgument(std::string(code()) + " wavelet_variance: scale tau = " +
                          detail::format_double(tau) + "; expected a finite tau >= 2 (samples)");
  }
}

void Process::require_jacobian(std::span<double> J) const {
  if (!J.empty() && J.size() != size()) {
    throw InvalidArgument(std::string(code()) + ": gradient span has " + std::to_string(J.size()) +
                          " elements; expected " + std::to_string(size()));
  }
}

bool engineering_interval_from_parameter(const Process& c, const EngineeringValue& ev,
                                         std::string_view unit, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper, double& lo, double& hi) {
  const Eigen::Index p = c.values().size();
  if (ev.gradient.size() != p || lower.size() != p || upper.size() != p) return false;
  Eigen::Index j = -1;
  for (Eigen::Index i = 0; i < p; ++i) {
    if (ev.gradient(i) == 0.0) continue;
    if (j >= 0) return false;  // depends on more than one parameter
    j = i;
  }
  if (j < 0 || !std::isfinite(lower(j)) || !std::isfinite(upper(j))) return false;
  auto at = [&](double v) {
    try {
      auto q = c.clone();
      Eigen::VectorXd vals = c.values();
      vals(j) = v;
      q->set_values(vals);
      for (const auto& e : q->engineering(unit))
        if (e.name == ev.name) return e.value;
    } catch (const std::exception&) {  // an interval end outside the parameter's domain
    }
    return std::nan("");
  };
  const double a = at(lower(j)), b = at(upper(j));
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  lo = std::min(a, b);
  hi = std::max(a, b);
  return true;
}

}  // namespace latent::process
