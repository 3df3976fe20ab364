#include "identification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "latent/core/distributions.hpp"
#include "latent/gmwm/objective.hpp"
#include "optimiser.hpp"

namespace latent::gmwm::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Search limits on the transformed scale: |u − û| ≤ 60 is a factor e^60 ≈ 1e26 on a log scale.
constexpr double kMaxSpan = 60.0;
constexpr int kMaxSteps = 40;

std::vector<Eigen::Index> with(std::vector<Eigen::Index> v, Eigen::Index i) {
  if (std::find(v.begin(), v.end(), i) == v.end()) v.push_back(i);
  std::sort(v.begin(), v.end());
  return v;
}

double criterion(const process::Model& m, const CriterionInput& in) {
  const double t = weighted_objective(in.nu_hat, m.wavelet_variance(in.taus), in.omega);
  return std::isfinite(t) ? t : kInf;
}

process::Domain domain_of(const process::Model& m, Eigen::Index i) {
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto off = static_cast<Eigen::Index>(m.parameter_offset(k));
    if (i >= off && i < off + static_cast<Eigen::Index>(m[k].size()))
      return m[k].domain(static_cast<std::size_t>(i - off));
  }
  return process::Domain::real;
}

double value_at(const process::Model& m, Eigen::Index i, double u) {
  process::Model t(m);
  Eigen::VectorXd uu = t.to_unconstrained();
  uu(i) = u;
  t.set_from_unconstrained(uu);
  return t.values()(i);
}

UpperBounds gm_beta_bounds(const process::Model& m) {
  UpperBounds out;
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (m[k].code() != "GM" || !m[k].has_values()) continue;
    const double beta_max = std::max(0.5 * m[k].rate_hz(), 1.5 * m[k].values()(0));
    out.emplace_back(static_cast<Eigen::Index>(m.parameter_offset(k)), std::log(beta_max));
  }
  return out;
}

}  // namespace

double domain_edge(process::Domain d, bool upper) {
  switch (d) {
    case process::Domain::positive:
      return upper ? kInf : 0.0;
    case process::Domain::correlation:
      return upper ? 1.0 : -1.0;
    case process::Domain::unit:
      return upper ? 1.0 : 0.0;
    case process::Domain::matern_shape:
      return upper ? process::kMaternShapeHigh : process::kMaternShapeLow;
    case process::Domain::real:
      break;
  }
  return upper ? kInf : -kInf;
}

std::vector<Removal> removable_components(const CriterionInput& in, double t_min, double alpha) {
  std::vector<Removal> out;
  const process::Model& m0 = in.fitted;
  const Eigen::MatrixXd R = residual_matrix(in.omega);
  for (std::size_t k = 0; k < m0.size(); ++k) {
    const auto& c = m0[k];
    if (c.code() == "DR" || !c.has_values()) continue;
    const auto off = static_cast<Eigen::Index>(m0.parameter_offset(k));
    const auto nk = static_cast<Eigen::Index>(c.size());
    bool any_held = false;
    for (Eigen::Index i = off; i < off + nk; ++i)
      any_held = any_held || std::find(in.held.begin(), in.held.end(), i) != in.held.end();
    if (any_held) continue;
    // At zero: every variance at a negligible value (the correlation parameters are then free to
    // be anything; they are held where they are).
    process::Model trial(m0);
    Eigen::VectorXd v = trial[k].values();
    std::vector<Eigen::Index> fixed = in.held;
    for (Eigen::Index i = 0; i < nk; ++i) {
      if (trial[k].domain(static_cast<std::size_t>(i)) == process::Domain::positive) v(i) = 1e-300;
      fixed = with(std::move(fixed), off + i);
    }
    trial[k].set_values(v);
    const auto res =
        optimise(trial, in.taus, in.nu_hat, R, in.max_iterations, fixed, gm_beta_bounds(m0));
    const double t = res.usable ? criterion(trial, in) : kInf;
    const double critical = chi2_quantile(1 - alpha, static_cast<double>(nk));
    if (t - t_min < critical) out.push_back({k, t - t_min, critical});
  }
  return out;
}

std::vector<Explored> explore_gm_scales(const CriterionInput& in) {
  std::vector<Explored> out;
  const Eigen::MatrixXd R = residual_matrix(in.omega);
  const process::Model& m0 = in.fitted;
  for (std::size_t k = 0; k < m0.size(); ++k) {
    if (m0[k].code() != "GM" || !m0[k].has_values()) continue;
    const auto off = static_cast<Eigen::Index>(m0.parameter_offset(k));
    if (std::find(in.held.begin(), in.held.end(), off) != in.held.end()) continue;
    for (std::size_t j = 0; j < in.taus.size(); j += 2) {
      process::Model trial(m0);
      Eigen::VectorXd v(2);
      v(0) = 2.0 * m0.rate_hz() / in.taus[j];
      v(1) = 0.1 * in.nu_hat(static_cast<Eigen::Index>(j));
      trial[k].set_values(v);
      const auto res =
          optimise(trial, in.taus, in.nu_hat, R, in.max_iterations, in.held, gm_beta_bounds(trial));
      if (!res.usable) continue;
      // In canonical order (several GMs by φ descending), as the centre: a restarted GM that
      // swapped roles with another is the same fit, not another minimum.
      out.push_back({trial.canonical_order().values(), criterion(trial, in)});
    }
  }
  return out;
}

std::vector<ProfileInterval> profile_intervals(const CriterionInput& in,
                                               const std::vector<Eigen::Index>& params,
                                               const Eigen::VectorXd& step_u, double alpha,
                                               double& t_min, std::vector<Explored>* explored) {
  const Eigen::MatrixXd R = residual_matrix(in.omega);
  const double cut = chi2_quantile(1 - alpha, 1.0);
  const Eigen::VectorXd u0 = in.fitted.to_unconstrained();
  const auto bounds = gm_beta_bounds(in.fitted);
  struct Point {
    double u, t;
  };
  // Curves first (t_min may still drop), crossings after.
  std::vector<std::pair<std::vector<Point>, std::vector<Point>>> curves;
  for (const Eigen::Index c : params) {
    std::pair<std::vector<Point>, std::vector<Point>> curve;
    const auto fixed = with(in.held, c);
    for (const int side : {-1, 1}) {
      auto& pts = side < 0 ? curve.first : curve.second;
      process::Model m(in.fitted);
      const double s = step_u.size() > c ? step_u(c) : std::numeric_limits<double>::quiet_NaN();
      // Half a Wald SE first (the profile of a well-identified parameter crosses after a few
      // steps), growing by 1.5 per step so that a flat profile reaches the search limit in ~20.
      double h = std::isfinite(s) && s > 0 ? std::clamp(0.5 * s, 1e-8, 2.0) : 0.25;
      double u = u0(c);
      double u_max = kInf;  // a GM's β: up to the white-noise bound, then open
      for (const auto& q : bounds)
        if (q.first == c) u_max = q.second;
      for (int it = 0; it < kMaxSteps && std::abs(u - u0(c)) < kMaxSpan; ++it) {
        u += side * h;
        h *= 1.5;
        if (u > u_max) break;
        Eigen::VectorXd uu = m.to_unconstrained();
        uu(c) = u;
        try {
          m.set_from_unconstrained(uu);
        } catch (const std::exception&) {
          break;  // beyond the representable range: treated as the open edge
        }
        UpperBounds b;  // the profiled parameter itself is held, not bounded
        for (const auto& q : bounds)
          if (q.first != c) b.push_back(q);
        const auto res = optimise(m, in.taus, in.nu_hat, R, in.max_iterations, fixed, b);
        const double t = res.usable ? criterion(m, in) : kInf;
        pts.push_back({u, t});
        if (explored && std::isfinite(t)) explored->push_back({m.canonical_order().values(), t});
        if (t < t_min) t_min = t;
        if (!(t - t_min <= cut + 1.0)) break;  // safely outside (or unusable)
      }
    }
    curves.push_back(std::move(curve));
  }
  std::vector<ProfileInterval> out(params.size());
  for (std::size_t p = 0; p < params.size(); ++p) {
    const Eigen::Index c = params[p];
    const auto d = domain_of(in.fitted, c);
    for (const int side : {-1, 1}) {
      const auto& pts = side < 0 ? curves[p].first : curves[p].second;
      double prev_u = u0(c), prev_t = t_min;
      bool crossed = false;
      double bound_u = 0.0;
      for (const auto& q : pts) {
        if (q.t - t_min > cut) {
          // Crossing between the last point inside and this one, interpolated linearly in the
          // signed root r = √(T − T_min), which is linear in u where the profile is quadratic (a
          // linear interpolation of T itself put the bound of a precise WN at a seventh of its
          // distance).
          const double r0 = std::sqrt(std::max(prev_t - t_min, 0.0));
          const double r1 = std::isfinite(q.t) ? std::sqrt(q.t - t_min) : kInf;
          const double f = std::isfinite(r1) && r1 > r0 ? (std::sqrt(cut) - r0) / (r1 - r0) : 0.0;
          bound_u = prev_u + std::clamp(f, 0.0, 1.0) * (q.u - prev_u);
          crossed = true;
          break;
        }
        prev_u = q.u;
        prev_t = std::max(q.t, t_min);
      }
      double v;
      if (crossed) {
        try {
          v = value_at(in.fitted, c, bound_u);
        } catch (const std::exception&) {
          v = domain_edge(d, side > 0);
        }
      } else {
        v = domain_edge(d, side > 0);
      }
      if (side < 0) {
        out[p].low = v;
        out[p].low_open = !crossed;
      } else {
        out[p].high = v;
        out[p].high_open = !crossed;
      }
    }
    if (out[p].low > out[p].high) std::swap(out[p].low, out[p].high);
  }
  return out;
}

}  // namespace latent::gmwm::detail
