#include "identification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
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

std::vector<Explored> explore_released(const CriterionInput& in,
                                       const std::vector<std::size_t>& components, double t_cut,
                                       double cut) {
  std::vector<Explored> out;
  const Eigen::MatrixXd R = residual_matrix(in.omega);
  const process::Model& m0 = in.fitted;
  // The free GMs other than the released one: each is also restarted at every fourth level's
  // scale (one at a time), since the valley in which both are present usually has the GM at
  // another scale than the fit's (a slow GM that carried the RW is fast again beside it).
  std::vector<std::size_t> gms;
  for (std::size_t g = 0; g < m0.size(); ++g) {
    if (m0[g].code() != "GM" || !m0[g].has_values()) continue;
    const auto og = static_cast<Eigen::Index>(m0.parameter_offset(g));
    if (std::find(in.held.begin(), in.held.end(), og) != in.held.end()) continue;
    gms.push_back(g);
  }
  for (const std::size_t k : components) {
    if (k >= m0.size() || !m0[k].has_values()) continue;
    // Components whose WV is linear in their positive parameters other than a GM's β.
    const std::string_view code = m0[k].code();
    if (code != "WN" && code != "QN" && code != "RW" && code != "GM" && code != "AR1") continue;
    const auto off = static_cast<Eigen::Index>(m0.parameter_offset(k));
    const auto nk = static_cast<Eigen::Index>(m0[k].size());
    const bool gm = code == "GM";
    // A released GM's β up to the white-noise bound βΔt ≤ 0.5 (the fit's β of a GM absorbed
    // into the WN is far beyond it: freed there, it would trade with the WN).
    UpperBounds bounds = gm_beta_bounds(m0);
    for (auto& b : bounds)
      if (gm && b.first == off) b.second = std::log(0.5 * m0.rate_hz());
    auto variance = [&](Eigen::Index i) {
      return m0[k].domain(static_cast<std::size_t>(i)) == process::Domain::positive &&
             !(gm && i == 0);
    };
    // Held: in.held without component k's parameters, with k's variances (the profile's values).
    std::vector<Eigen::Index> free_held;
    for (const auto i : in.held)
      if (i < off || i >= off + nk) free_held.push_back(i);
    for (Eigen::Index i = 0; i < nk; ++i)
      if (variance(i)) free_held.push_back(off + i);
    std::sort(free_held.begin(), free_held.end());
    // Starting points of component k: (β index of the level, or none) × the variances' scale.
    // The scale is a fraction 2^{-q} of the largest one at which k alone would fill ν̂ at some
    // fitted level: for a RW (one variance) a 1-D profile with steps of a factor 2 down to 1e-6
    // of that; for a GM a coarser one at each other level's β.
    // Each (β) row ascending in the scale, up to 64 times that largest one (the coarsest
    // levels' ν̂ have a few degrees of freedom: a draw a tenth of its mean is common), stopped
    // once every start at a point lies outside the joint set by a margin.
    struct Start {
      double beta, scale;
      bool row_start;
    };
    std::vector<Start> grid;
    auto largest = [&](double beta) {
      process::Model t(m0);
      Eigen::VectorXd v = t[k].values();
      if (gm) v(0) = beta;
      for (Eigen::Index i = 0; i < nk; ++i)
        if (variance(i)) v(i) = 1.0;
      t[k].set_values(v);
      double lo = kInf;
      for (std::size_t j = 0; j < in.taus.size(); ++j) {
        const double unit = t[k].wavelet_variance(in.taus[j]);
        if (unit > 0 && std::isfinite(unit))
          lo = std::min(lo, in.nu_hat(static_cast<Eigen::Index>(j)) / unit);
      }
      return lo;
    };
    if (gm) {
      // Slow scales only (the upper two thirds of the levels, as fit() revives an absorbed GM):
      // a fast one trades with the WN, the direction the white-noise rule already settled.
      for (std::size_t j = in.taus.size() / 3; j < in.taus.size(); j += 2) {
        const double beta = 2.0 * m0.rate_hz() / in.taus[j];
        if (beta > 0.5 * m0.rate_hz()) continue;
        const double top = largest(beta);
        for (const int q : {12, 8, 5, 3, 1, -1, -3, -6})
          grid.push_back({beta, top * std::ldexp(1.0, -q), q == 12});
      }
    } else {
      const double top = largest(0.0);
      for (int q = 20; q >= -6; --q) grid.push_back({0.0, top * std::ldexp(1.0, -q), q == 20});
    }
    // The point's values in the fit's order, with the GMs matched to the fit's by their β: the
    // GM brought back may have taken over another GM's scale (then the two swap places), so
    // that a parameter is compared with the same GM's at the fit (not by the order of φ).
    auto aligned = [&](const process::Model& trial) {
      Eigen::VectorXd v = trial.values();
      if (!gm) return v;
      for (const std::size_t g : gms) {
        if (g == k) continue;
        const auto og = static_cast<Eigen::Index>(m0.parameter_offset(g));
        const double ref = std::log(m0[g].values()(0));
        const double dk = std::abs(std::log(v(off)) - ref), dg = std::abs(std::log(v(og)) - ref);
        if (dk < dg) {
          for (Eigen::Index i = 0; i < 2; ++i) std::swap(v(off + i), v(og + i));
        }
      }
      return v;
    };
    // One point of a row: k at (β, scale) with its variances held, the others re-optimised
    // from where they are (or from `warm`, the best model at the row's last point inside the
    // set) and with each other free GM restarted at every fourth level's scale. Returns whether
    // a start ended inside the joint set (by a margin of 2), with the best model found.
    auto point = [&](double beta, double scale, const process::Model* warm, process::Model& best) {
      process::Model start(warm ? *warm : m0);
      Eigen::VectorXd v = start[k].values();
      if (gm) v(0) = beta;
      for (Eigen::Index i = 0; i < nk; ++i)
        if (variance(i)) v(i) = scale;
      try {
        start[k].set_values(v);
      } catch (const std::exception&) {
        return false;
      }
      // (g, i): GM g restarted at level i; g = m0.size(): every other GM where it is.
      std::vector<std::pair<std::size_t, std::size_t>> starts{{m0.size(), 0}};
      for (const std::size_t g : gms) {
        if (g == k) continue;
        for (std::size_t i = 0; i < in.taus.size(); i += 4) starts.emplace_back(g, i);
      }
      bool inside = false;
      double t_best = kInf;
      for (const auto& [g, i] : starts) {
        process::Model trial(start);
        if (g < m0.size()) {
          Eigen::VectorXd w(2);
          w(0) = 2.0 * m0.rate_hz() / in.taus[i];
          w(1) = 0.1 * in.nu_hat(static_cast<Eigen::Index>(i));
          trial[g].set_values(w);
        }
        const auto res =
            optimise(trial, in.taus, in.nu_hat, R, in.max_iterations, free_held, bounds);
        if (!res.usable) continue;
        const double t = criterion(trial, in);
        inside = inside || t - t_cut <= cut + 2.0;
        out.push_back({aligned(trial), t});
        if (t < t_best) {
          t_best = t;
          best = trial;
        }
      }
      return inside;
    };
    for (std::size_t r = 0; r < grid.size();) {
      std::size_t end = r + 1;
      while (end < grid.size() && !grid[end].row_start) ++end;
      // Ascending until a point lies outside, then three bisections of the log scale between
      // the last point inside and it (the set's edge to a factor 2^{1/8} of the grid's step).
      std::optional<process::Model> last_in;
      double s_in = 0.0;
      for (std::size_t q = r; q < end; ++q) {
        const double sc = grid[q].scale;
        if (!std::isfinite(sc) || !(sc > 0)) continue;
        process::Model best(m0);
        const process::Model* warm = last_in ? &*last_in : nullptr;
        if (point(grid[q].beta, sc, warm, best)) {
          last_in = best;
          s_in = sc;
          continue;
        }
        if (last_in) {
          double lo = s_in, hi = sc;
          for (int it = 0; it < 3; ++it) {
            const double mid = std::sqrt(lo * hi);
            process::Model b2(m0);
            if (point(grid[q].beta, mid, &*last_in, b2)) {
              last_in = b2;
              lo = mid;
            } else {
              hi = mid;
            }
          }
        }
        break;
      }
      r = end;
    }
  }
  return out;
}

std::vector<ProfileInterval> profile_intervals(const CriterionInput& in,
                                               const std::vector<Eigen::Index>& params,
                                               const Eigen::VectorXd& step_u, double alpha,
                                               double& t_min, std::vector<Explored>* explored,
                                               const std::vector<double>& dof) {
  const Eigen::MatrixXd R = residual_matrix(in.omega);
  auto cut_of = [&](std::size_t p) {
    return chi2_quantile(1 - alpha, p < dof.size() ? dof[p] : 1.0);
  };
  const Eigen::VectorXd u0 = in.fitted.to_unconstrained();
  const auto bounds = gm_beta_bounds(in.fitted);
  struct Point {
    double u, t;
  };
  // Curves first (t_min may still drop), crossings after.
  std::vector<std::pair<std::vector<Point>, std::vector<Point>>> curves;
  for (std::size_t pi = 0; pi < params.size(); ++pi) {
    const Eigen::Index c = params[pi];
    const double cut = cut_of(pi);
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
    const double cut = cut_of(p);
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
