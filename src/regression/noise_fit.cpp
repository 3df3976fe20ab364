// GMWM of the noise on regression residuals (noise_fit.hpp): θ̂ = argmin (ν̂ − ν_D(θ))ᵀΩ(ν̂ − ν_D(θ)),
// ν_D the expected WV of the projected, zero-filled residuals (projected_wv.hpp). Two steps as the
// GMWM's default: Ω = diag(η_j / 2ν̂²_j), then Ω = diag(1/V_jj(θ̃)). Starts: a grid over the shape
// parameters, the variances from a non-negative least-squares fit (the WV is linear in them).
// Everything runs on residuals scaled to unit mean square.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/gmwm/objective.hpp"
#include "regression/noise_fit.hpp"
#include "regression/projected_wv.hpp"

namespace latent::regression::detail {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Expected WV of the residuals under the model: one semivariogram per component, summed.
struct Evaluator {
  const ProjectedWv* pw = nullptr;
  std::size_t n = 0;
  mutable std::vector<double> g, one;

  Eigen::VectorXd total(const process::Model& m) const {
    g.resize(n);
    m.semivariogram(g);
    return pw->expected(g);
  }
  Eigen::VectorXd component(const process::Process& p) const {
    one.resize(n);
    p.semivariogram(one);
    return pw->expected(one);
  }
};

struct Criterion {
  const process::Model* base;
  const Evaluator* ev;
  Eigen::VectorXd nu_hat, sqrt_w;
  bool operator()(double const* const* u, double* r) const {
    process::Model m(*base);
    const Eigen::Map<const Eigen::VectorXd> uu(u[0],
                                               static_cast<Eigen::Index>(m.parameter_count()));
    try {
      m.set_from_unconstrained(uu);
    } catch (const InvalidArgument&) {
      return false;
    }
    const Eigen::VectorXd nu = ev->total(m);
    if (!nu.allFinite()) return false;
    for (Eigen::Index j = 0; j < nu.size(); ++j) r[j] = sqrt_w(j) * (nu_hat(j) - nu(j));
    return true;
  }
};

struct Solved {
  process::Model model;
  double objective = std::numeric_limits<double>::infinity();
  bool converged = false;
  std::string termination;
};

Solved optimise(const process::Model& start, const Evaluator& ev, const Eigen::VectorXd& nu_hat,
                const Eigen::VectorXd& w, int max_iterations) {
  Solved s;
  s.model = start;
  auto* f = new Criterion{&s.model, &ev, nu_hat, w.cwiseSqrt()};
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Criterion, ceres::CENTRAL>(f);
  const auto q = static_cast<int>(start.parameter_count());
  cost->AddParameterBlock(q);
  cost->SetNumResiduals(static_cast<int>(nu_hat.size()));
  Eigen::VectorXd u = start.to_unconstrained();
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, u.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.logging_type = ceres::SILENT;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  process::Model m(start);
  try {
    m.set_from_unconstrained(u);
  } catch (const InvalidArgument&) {
    return s;
  }
  s.model = std::move(m);
  s.objective = 2.0 * summary.final_cost;
  s.converged = summary.termination_type == ceres::CONVERGENCE;
  s.termination = summary.BriefReport();
  return s;
}

// Candidate values of a shape parameter, by name (the variance is set separately).
std::vector<double> shape_candidates(const process::Process& p, std::size_t i) {
  const auto& info = p.parameter_info()[i];
  const std::vector<double> phis = {0.3, 0.8, 0.97, 0.995};
  if (info.name == "phi") return phis;
  if (info.name == "beta") {
    std::vector<double> b;
    for (double phi : phis) b.push_back(-std::log(phi) * p.rate_hz());
    return b;
  }
  if (info.name == "theta") return {0.4, -0.4};
  if (info.name == "kappa") return {-0.9, -0.7, -0.4};
  if (info.name == "lambda") return {0.3, 0.03};
  if (info.name == "alpha") return {1.0, 2.0};
  // Unknown: the centre of its domain.
  return {info.domain == process::Domain::correlation ? 0.5 : 1.0};
}

// Shape configurations of one component (variance 1), the Cartesian product of its candidates.
std::vector<Eigen::VectorXd> component_configs(const process::Process& p, int vi) {
  std::vector<Eigen::VectorXd> out{Eigen::VectorXd::Ones(static_cast<Eigen::Index>(p.size()))};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (static_cast<int>(i) == vi) continue;
    std::vector<Eigen::VectorXd> next;
    for (const auto& v : out) {
      for (double c : shape_candidates(p, i)) {
        Eigen::VectorXd w = v;
        w(static_cast<Eigen::Index>(i)) = c;
        next.push_back(w);
      }
    }
    out = std::move(next);
  }
  return out;
}

// Non-negative weighted least squares for a few columns, by enumerating the active sets.
Eigen::VectorXd nnls(const Eigen::MatrixXd& B, const Eigen::VectorXd& y, const Eigen::VectorXd& w,
                     double& best) {
  const auto c = B.cols();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(c);
  best = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd sw = w.cwiseSqrt();
  for (unsigned mask = 1; mask < (1u << c); ++mask) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index k = 0; k < c; ++k)
      if (mask & (1u << k)) idx.push_back(k);
    Eigen::MatrixXd Bs(B.rows(), static_cast<Eigen::Index>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k)
      Bs.col(static_cast<Eigen::Index>(k)) = B.col(idx[k]).cwiseProduct(sw);
    const Eigen::VectorXd x = Bs.colPivHouseholderQr().solve(y.cwiseProduct(sw));
    if ((x.array() <= 0).any() || !x.allFinite()) continue;
    const double obj = (y.cwiseProduct(sw) - Bs * x).squaredNorm();
    if (obj < best) {
      best = obj;
      out.setZero();
      for (std::size_t k = 0; k < idx.size(); ++k) out(idx[k]) = x(static_cast<Eigen::Index>(k));
    }
  }
  return out;
}

}  // namespace

std::string parameter_unit(const std::string& u, const std::string& series_unit, double step) {
  std::string out = u;
  const std::string diamond = "◇";
  for (auto pos = out.find(diamond); pos != std::string::npos; pos = out.find(diamond))
    out.replace(pos, diamond.size(), series_unit);
  if (out == "1/s") out = step == 1.0 ? "1/day" : fmt::format("1/({:g} days)", step);
  return out;
}

int variance_parameter(const process::Process& p) {
  const auto info = p.parameter_info();
  for (std::size_t i = 0; i < info.size(); ++i) {
    const auto& nm = info[i].name;
    if (info[i].domain == process::Domain::positive &&
        (nm == "sigma2" || nm == "sigma2_gm" || nm == "gamma2" || nm == "q2"))
      return static_cast<int>(i);
  }
  return -1;
}

void check_noise_model(const process::Model& noise) {
  if (noise.size() == 0)
    throw InvalidArgument("the noise model is empty: give one, e.g. --model \"WN+PL\"");
  noise.require_identifiable();
  for (std::size_t c = 0; c < noise.size(); ++c) {
    const std::string code(noise[c].code());
    if (code == "DR")
      throw InvalidArgument(
          "a drift (DR) in the noise model is the trend coefficient of the regression: remove it");
    if (code == "RC")
      throw InvalidArgument(
          "a random constant (RC) in the noise model is the intercept of the regression: remove "
          "it");
    if (variance_parameter(noise[c]) < 0)
      throw InvalidArgument(fmt::format(
          "{} has no variance parameter that its WV is proportional to: it cannot be a regression "
          "noise (use WN, QN, RW, AR1, GM, MA1, ARMA11, PL, FL or MATERN)",
          code));
  }
}

NoiseFit fit_noise(const NoiseFitInput& in, const process::Model& noise_in, Timings& timings) {
  check_noise_model(noise_in);
  const Design& d = *in.design;
  const auto n = d.grid_mjd.size();
  NoiseFit out;

  auto t0 = Clock::now();
  const int J =
      in.levels > 0 ? in.levels : variance::default_wavelet_levels(static_cast<std::int64_t>(n));
  const std::size_t q = noise_in.parameter_count();
  if (static_cast<std::size_t>(J) < q + 1)
    throw InvalidArgument(fmt::format(
        "the grid of {} days gives {} WV levels, too few for the {} noise parameters of {}", n, J,
        q, noise_in.to_string()));
  variance::WaveletVarianceOptions wo;
  wo.levels = J;
  wo.alpha = in.alpha;
  out.wv = variance::wavelet_variance(
      std::span<const double>(in.residuals.data(), static_cast<std::size_t>(in.residuals.size())),
      wo, 1.0 / d.sampling_days);
  timings.wavelet_variance = seconds_since(t0);

  t0 = Clock::now();
  const ProjectedWv pw = projected_wv(d, J);
  timings.projection = seconds_since(t0);

  t0 = Clock::now();
  const double s2 = in.residuals.squaredNorm() / static_cast<double>(d.n_observed);
  if (!(s2 > 0.0)) throw InvalidArgument("the residuals are all zero: the noise cannot be fitted");
  const Eigen::VectorXd nu_hat = out.wv.variance / s2;
  Eigen::VectorXd w = gmwm::diagonal_weights(out.wv, 1, J).diagonal() * (s2 * s2);
  Evaluator ev{&pw, n, {}, {}};

  process::Model base(noise_in);
  base.set_rate_hz(1.0);  // time unit: one grid step
  std::vector<int> vi(base.size());
  std::vector<std::vector<Eigen::VectorXd>> configs(base.size());
  for (std::size_t c = 0; c < base.size(); ++c) {
    vi[c] = variance_parameter(base[c]);
    configs[c] = component_configs(base[c], vi[c]);
  }
  // Starts: every combination of the components' configurations (at most 256), variances by NNLS.
  struct Start {
    double objective;
    process::Model model;
  };
  std::vector<Start> starts;
  std::vector<std::size_t> pick(base.size(), 0);
  for (int combos = 0; combos < 256; ++combos) {
    process::Model m(base);
    Eigen::MatrixXd B(J, static_cast<Eigen::Index>(base.size()));
    for (std::size_t c = 0; c < base.size(); ++c) {
      m[c].set_values(configs[c][pick[c]]);
      B.col(static_cast<Eigen::Index>(c)) = ev.component(m[c]);
    }
    double obj = 0.0;
    Eigen::VectorXd v = nnls(B, nu_hat, w, obj);
    if (std::isfinite(obj)) {
      for (std::size_t c = 0; c < base.size(); ++c) {
        Eigen::VectorXd vals = m[c].values();
        vals(vi[c]) = std::max(v(static_cast<Eigen::Index>(c)), 1e-6);
        m[c].set_values(vals);
      }
      starts.push_back({obj, std::move(m)});
    }
    std::size_t c = 0;
    for (; c < base.size(); ++c) {
      if (++pick[c] < configs[c].size()) break;
      pick[c] = 0;
    }
    if (c == base.size()) break;
  }
  if (starts.empty()) {
    out.status = Status::numerical_failure;
    out.message = "no starting value gave a finite criterion";
    out.model = noise_in;
    return out;
  }
  std::sort(starts.begin(), starts.end(),
            [](const Start& a, const Start& b) { return a.objective < b.objective; });
  Solved best;
  for (std::size_t k = 0; k < std::min<std::size_t>(3, starts.size()); ++k) {
    Solved s = optimise(starts[k].model, ev, nu_hat, w, in.max_iterations);
    if (s.objective < best.objective) best = std::move(s);
  }
  if (!std::isfinite(best.objective)) {
    out.status = Status::numerical_failure;
    out.message = "the optimisation of the GMWM criterion failed from every start";
    out.model = noise_in;
    return out;
  }
  // Second step: Ω = diag(1/V_jj(θ̃)), V_jj = 2ν_j(θ̃)²/η_j (the χ² law of MATHS §2.3 at the first
  // fit instead of at ν̂, whose noise biased the first step). The same diagonal V serves the
  // sandwich below: the correlation between levels is neglected there (docs/regression.md).
  const Eigen::VectorXd nu_first = ev.total(best.model);
  const Eigen::MatrixXd V =
      (2.0 * nu_first.array().square() / out.wv.edf.head(J).array()).matrix().asDiagonal();
  if ((V.diagonal().array() > 0).all() && V.allFinite()) {
    w = V.diagonal().cwiseInverse();
    Solved s = optimise(best.model, ev, nu_hat, w, in.max_iterations);
    if (std::isfinite(s.objective)) best = std::move(s);
  }
  timings.gmwm = seconds_since(t0);
  out.objective = best.objective;
  if (!best.converged) {
    out.status = Status::not_converged;
    out.message = "the GMWM optimisation stopped before convergence: " + best.termination;
  }

  // Sandwich covariance on the unconstrained scale: (GᵀΩG)⁻¹GᵀΩVΩG(GᵀΩG)⁻¹, G = ∂ν/∂u.
  const Eigen::VectorXd u = best.model.to_unconstrained();
  const auto Q = static_cast<Eigen::Index>(q);
  Eigen::MatrixXd G(J, Q);
  for (Eigen::Index i = 0; i < Q; ++i) {
    const double h = 1e-5 * std::max(1.0, std::abs(u(i)));
    process::Model mp(best.model), mm(best.model);
    Eigen::VectorXd up = u, um = u;
    up(i) += h;
    um(i) -= h;
    mp.set_from_unconstrained(up);
    mm.set_from_unconstrained(um);
    G.col(i) = (ev.total(mp) - ev.total(mm)) / (2 * h);
  }
  const Eigen::VectorXd vals = best.model.values();
  const auto names = best.model.parameter_names();
  // Parameters at the edge of their domain (or a negligible variance) are held for the intervals.
  std::vector<bool> held(q, false);
  std::string held_text;
  for (std::size_t c = 0; c < best.model.size(); ++c) {
    const auto off = best.model.parameter_offset(c);
    const auto info = best.model[c].parameter_info();
    for (std::size_t i = 0; i < info.size(); ++i) {
      const double ui = u(static_cast<Eigen::Index>(off + i));
      const double v = vals(static_cast<Eigen::Index>(off + i));
      bool edge = false;
      if (static_cast<int>(i) == vi[c]) {
        edge = v < 1e-8;  // of the residuals' mean square
      } else if (info[i].domain == process::Domain::correlation ||
                 info[i].domain == process::Domain::unit ||
                 info[i].domain == process::Domain::matern_shape) {
        edge = std::abs(ui) > 9.0;  // |κ|, |φ| within 1e-7 of their bound
      }
      if (edge) {
        held[off + i] = true;
        held_text += (held_text.empty() ? "" : ", ") + names[off + i];
      }
    }
  }
  if (!held_text.empty() && out.status == Status::ok) {
    out.status = Status::at_bound;
    out.message = "at the edge of the parameter space (held fixed for the intervals): " + held_text;
  }
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < Q; ++i)
    if (!held[static_cast<std::size_t>(i)]) free.push_back(i);
  Eigen::MatrixXd cov_u = Eigen::MatrixXd::Constant(Q, Q, std::numeric_limits<double>::quiet_NaN());
  if (!free.empty()) {
    Eigen::MatrixXd Gf(J, static_cast<Eigen::Index>(free.size()));
    for (std::size_t k = 0; k < free.size(); ++k)
      Gf.col(static_cast<Eigen::Index>(k)) = G.col(free[k]);
    const Eigen::MatrixXd WG = w.asDiagonal() * Gf;
    const Eigen::MatrixXd Bm = Gf.transpose() * WG;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Bm);
    const Eigen::MatrixXd Binv = ldlt.solve(Eigen::MatrixXd::Identity(Bm.rows(), Bm.cols()));
    const Eigen::MatrixXd C = Binv * (WG.transpose() * V * WG) * Binv;
    for (std::size_t a = 0; a < free.size(); ++a)
      for (std::size_t b = 0; b < free.size(); ++b)
        cov_u(free[a], free[b]) = C(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  }
  const double z = normal_quantile(1.0 - in.alpha / 2.0);
  const Eigen::VectorXd dv = best.model.d_values_d_unconstrained();
  // Values back to the series' scale: the variances times s².
  out.model = best.model;
  for (std::size_t c = 0; c < out.model.size(); ++c) {
    Eigen::VectorXd v = out.model[c].values();
    v(vi[c]) *= s2;
    out.model[c].set_values(v);
  }
  for (std::size_t c = 0; c < best.model.size(); ++c) {
    const auto off = best.model.parameter_offset(c);
    const auto info = best.model[c].parameter_info();
    for (std::size_t i = 0; i < info.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(off + i);
      const double scale = static_cast<int>(i) == vi[c] ? s2 : 1.0;
      const double se_u = std::sqrt(cov_u(k, k));
      Estimate e;
      e.name = names[off + i];
      e.unit = parameter_unit(info[i].unit, d.units.empty() ? "" : d.units[0], d.sampling_days);
      e.value = vals(k) * scale;
      e.se = std::abs(dv(k)) * se_u * scale;
      // The interval on the unconstrained scale, mapped back (the transforms are increasing).
      process::Process& pc = best.model[c];
      Eigen::VectorXd uc = pc.to_unconstrained(), lo = uc, hi = uc;
      lo(static_cast<Eigen::Index>(i)) -= z * se_u;
      hi(static_cast<Eigen::Index>(i)) += z * se_u;
      e.ci_low = e.ci_high = std::numeric_limits<double>::quiet_NaN();
      if (std::isfinite(se_u)) {
        std::unique_ptr<process::Process> a = pc.clone(), b = pc.clone();
        try {
          a->set_from_unconstrained(lo);
          e.ci_low = a->values()(static_cast<Eigen::Index>(i)) * scale;
        } catch (const InvalidArgument&) {
          e.ci_low = -std::numeric_limits<double>::infinity();
        }
        try {
          b->set_from_unconstrained(hi);
          e.ci_high = b->values()(static_cast<Eigen::Index>(i)) * scale;
        } catch (const InvalidArgument&) {
          e.ci_high = std::numeric_limits<double>::infinity();
        }
      } else {
        e.ci_low = e.ci_high = std::numeric_limits<double>::quiet_NaN();
      }
      out.parameters.push_back(e);
    }
  }
  out.fitted_wv = ev.total(best.model) * s2;
  out.fitted_wv_components.resize(J, static_cast<Eigen::Index>(best.model.size()));
  for (std::size_t c = 0; c < best.model.size(); ++c)
    out.fitted_wv_components.col(static_cast<Eigen::Index>(c)) = ev.component(out.model[c]);
  return out;
}

}  // namespace latent::regression::detail
