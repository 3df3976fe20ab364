// OLS, GMWMX and GMWMX-2 (regress.hpp; MATHS §7; docs/regression.md).
#include "latent/regression/regress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/gmwm/objective.hpp"
#include "regression/mle.hpp"
#include "regression/noise_fit.hpp"
#include "regression/projected_wv.hpp"

namespace latent::regression {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double kRadToDeg = 57.295779513082320876798154814105;

Estimate make_estimate(std::string name, std::string unit, double v, double se, double z) {
  return {std::move(name), std::move(unit), v, se, v - z * se, v + z * se};
}

// The noise covariance Σ(γ) on the grid, in the form the products need: Σ = γ₀11ᵀ + g_ns1ᵀ + 1g_nsᵀ
// − T(g), with γ₀ the stationary components' variance, g_ns(i) the non-stationary ones'
// semivariogram at grid index i (the process is zero at the first grid day), T(g) the Toeplitz
// matrix of the total semivariogram.
struct NoiseCovariance {
  double gamma0 = 0.0;
  Eigen::VectorXd g_ns;
  detail::ToeplitzProduct T;
  NoiseCovariance(double g0, Eigen::VectorXd gns, const std::vector<double>& g)
      : gamma0(g0), g_ns(std::move(gns)), T(g) {}

  Eigen::MatrixXd apply(const Eigen::MatrixXd& X) const {  // Σ X
    const Eigen::RowVectorXd s1 = X.colwise().sum();
    const Eigen::RowVectorXd sg = g_ns.transpose() * X;
    Eigen::MatrixXd Y = -T(X);
    Y.rowwise() += gamma0 * s1 + sg;
    Y += g_ns * s1;
    return Y;
  }
};

NoiseCovariance noise_covariance(const process::Model& noise, std::size_t n) {
  double g0 = 0.0;
  Eigen::VectorXd gns = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  std::vector<double> g(n, 0.0), one(n);
  for (std::size_t c = 0; c < noise.size(); ++c) {
    noise[c].semivariogram(one);
    for (std::size_t k = 0; k < n; ++k) g[k] += one[k];
    if (noise[c].stationary()) {
      g0 += noise[c].autocovariance(0);
    } else {
      for (std::size_t k = 0; k < n; ++k) gns(static_cast<Eigen::Index>(k)) += one[k];
    }
  }
  return NoiseCovariance(g0, std::move(gns), g);
}

// Preconditioned (Jacobi) conjugate gradients for Σ_o z = b on the observed days (b and z zero on
// missing days).
Eigen::VectorXd solve_observed(const NoiseCovariance& S, const Eigen::VectorXd& mask,
                               const Eigen::VectorXd& b, int max_iter, double tol, int& iterations,
                               bool& converged) {
  Eigen::VectorXd diag = (S.gamma0 + 2.0 * S.g_ns.array()).matrix();
  Eigen::VectorXd inv_d = Eigen::VectorXd::Zero(b.size());
  for (Eigen::Index i = 0; i < b.size(); ++i)
    if (mask(i) > 0 && diag(i) > 0) inv_d(i) = 1.0 / diag(i);
  auto A = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return S.apply(x).col(0).cwiseProduct(mask);
  };
  Eigen::VectorXd x = b.cwiseProduct(inv_d);
  Eigen::VectorXd r = b - A(x), z = r.cwiseProduct(inv_d), p = z;
  double rz = r.dot(z);
  const double bn = b.norm();
  converged = bn == 0.0;
  int it = 0;
  for (; it < max_iter && !converged; ++it) {
    const Eigen::VectorXd Ap = A(p);
    const double alpha = rz / p.dot(Ap);
    x += alpha * p;
    r -= alpha * Ap;
    if (r.norm() <= tol * bn) {
      converged = true;
      ++it;
      break;
    }
    z = r.cwiseProduct(inv_d);
    const double rz_new = r.dot(z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  iterations = std::max(iterations, it);
  return x;
}

void seasonal_derived(const Design& d, const Eigen::VectorXd& beta, const Eigen::MatrixXd& cov,
                      double z, std::vector<Estimate>& out) {
  for (const char* h : {"annual", "semiannual"}) {
    const auto s = std::find(d.names.begin(), d.names.end(), std::string(h) + "_sin");
    if (s == d.names.end()) continue;
    const auto is = static_cast<Eigen::Index>(s - d.names.begin()), ic = is + 1;
    const double c = beta(is), dd = beta(ic), a = std::hypot(c, dd);
    Eigen::Matrix2d V;
    V << cov(is, is), cov(is, ic), cov(ic, is), cov(ic, ic);
    Eigen::Vector2d ga(c / a, dd / a), gp(-dd / (a * a), c / (a * a));
    const double se_a = std::sqrt(std::max(ga.dot(V * ga), 0.0));
    const double se_p = std::sqrt(std::max(gp.dot(V * gp), 0.0)) * kRadToDeg;
    out.push_back(make_estimate(std::string(h) + "_amplitude", d.units[0], a, se_a, z));
    out.push_back(
        make_estimate(std::string(h) + "_phase", "deg", std::atan2(dd, c) * kRadToDeg, se_p, z));
  }
}

}  // namespace

std::string_view to_string(Method m) {
  switch (m) {
    case Method::ols:
      return "ols";
    case Method::gmwmx:
      return "gmwmx";
    case Method::gmwmx2:
      return "gmwmx2";
    case Method::mle:
      return "mle";
  }
  return "unknown";
}

Method parse_method(std::string_view text) {
  for (Method m : {Method::gmwmx, Method::gmwmx2, Method::ols, Method::mle})
    if (text == to_string(m)) return m;
  throw InvalidArgument(
      fmt::format("unknown regression method '{}'; expected gmwmx, gmwmx2, mle or ols", text));
}

Result regress(const Design& d, const process::Model& noise_in, const Options& opt) {
  const auto t_start = Clock::now();
  if (!(opt.alpha > 0.0 && opt.alpha < 1.0))
    throw InvalidArgument(fmt::format("alpha {}: expected a number in (0, 1)", opt.alpha));
  const auto n = d.grid_mjd.size();
  const auto N = static_cast<Eigen::Index>(n);
  const Eigen::Index p = d.X.cols();
  LATENT_ASSERT(d.X.rows() == N && d.y.size() == N, "design sizes");
  const double z = normal_quantile(1.0 - opt.alpha / 2.0);

  Result res;
  res.method = opt.method;
  res.n_grid = n;
  res.n_observed = d.n_observed;
  res.missing_fraction = d.missing_fraction();
  Eigen::VectorXd mask(N);
  for (Eigen::Index i = 0; i < N; ++i) mask(i) = d.observed[static_cast<std::size_t>(i)] ? 1 : 0;

  // OLS on the observed rows (the design's missing rows are zero).
  auto t0 = Clock::now();
  const Eigen::MatrixXd XtX = d.X.transpose() * d.X;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(XtX);
  const Eigen::MatrixXd A = ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  Eigen::VectorXd beta = A * (d.X.transpose() * d.y);
  Eigen::VectorXd e = (d.y - d.X * beta).cwiseProduct(mask);
  const double dof = static_cast<double>(d.n_observed) - static_cast<double>(p);
  const double s2_white = e.squaredNorm() / dof;
  res.beta_ols_white_se = (s2_white * A.diagonal()).cwiseSqrt();
  res.timings.ols = seconds_since(t0);

  Eigen::MatrixXd cov = s2_white * A;
  Eigen::Index intercept_column = -1;  // MLE with non-stationary noise: estimated after the fit
  if (opt.method != Method::ols) {
    detail::NoiseFitInput in;
    in.design = &d;
    in.residuals = e;
    in.levels = opt.levels;
    in.alpha = opt.alpha;
    in.max_iterations = opt.max_iterations;
    detail::NoiseFit nf = detail::fit_noise(in, noise_in, res.timings);
    res.status = nf.status;
    res.message = nf.message;
    res.noise = nf.model;
    res.noise_parameters = nf.parameters;
    res.objective = nf.objective;
    res.residual_wv = nf.wv;
    res.fitted_wv = nf.fitted_wv;
    res.fitted_wv_components = nf.fitted_wv_components;

    t0 = Clock::now();
    if (opt.method == Method::mle) {
      process::Model start = res.noise;
      start.set_rate_hz(1.0);
      detail::MleFit mf = detail::fit_mle(d, start, opt.alpha);
      res.status = mf.status;
      res.message = mf.message;
      res.noise = mf.model;
      res.noise_parameters = mf.parameters;
      beta = mf.beta;
      cov = mf.beta_covariance;
      intercept_column = mf.intercept_column;
      res.log_likelihood = -0.5 * mf.m2ll;
      res.likelihood_evaluations = mf.evaluations;
      // The residuals' expected WV under the likelihood's noise (the GMWMX's was its start).
      const detail::ProjectedWv pw = detail::projected_wv(d, res.residual_wv.levels());
      std::vector<double> g(n, 0.0), one(n);
      res.fitted_wv_components.resize(res.residual_wv.levels(),
                                      static_cast<Eigen::Index>(res.noise.size()));
      for (std::size_t c = 0; c < res.noise.size(); ++c) {
        res.noise[c].semivariogram(one);
        res.fitted_wv_components.col(static_cast<Eigen::Index>(c)) = pw.expected(one);
        for (std::size_t k = 0; k < n; ++k) g[k] += one[k];
      }
      res.fitted_wv = pw.expected(g);
      res.timings.mle = seconds_since(t0);
    }
    const NoiseCovariance S = noise_covariance(res.noise, n);
    if (opt.method == Method::mle) {
      // β and its covariance from the likelihood fit (above). With non-stationary noise that was
      // the contrasts' likelihood, without the intercept: its GLS estimate under the noise anchored
      // at zero on the first grid day (Σ above), given the others. A GLS on a full set of contrasts
      // is the full GLS without the intercept, so with u = Σ_o⁻¹1, a = 1ᵀu, b = X_rᵀu the
      // information is [a bᵀ; b C] and β̂₀ = (uᵀy − bᵀβ̂_r)/a, Var β̂₀ = 1/a + bᵀV_r b/a²,
      // Cov(β̂₀, β̂_r) = −V_r b/a.
      if (intercept_column >= 0) {
        const Eigen::Index ic = intercept_column;
        bool ok = false;
        const Eigen::VectorXd u =
            solve_observed(S, mask, d.X.col(ic), 5000, 1e-10, res.cg_iterations, ok);
        const double a = d.X.col(ic).dot(u);
        Eigen::VectorXd b = d.X.transpose() * u;
        b(ic) = 0.0;
        Eigen::VectorXd br = beta;
        br(ic) = 0.0;
        Eigen::MatrixXd V = cov;
        V.row(ic).setZero();
        V.col(ic).setZero();
        const Eigen::VectorXd Vb = V * b;
        beta(ic) = (u.dot(d.y) - b.dot(br)) / a;
        cov.col(ic) = -Vb / a;
        cov.row(ic) = -Vb.transpose() / a;
        cov(ic, ic) = 1.0 / a + b.dot(Vb) / (a * a);
        if (!ok && res.status == Status::ok) {
          res.status = Status::not_converged;
          res.message =
              "the intercept's GLS solve did not converge in 5000 conjugate-gradient iterations";
        }
      }
    } else if (opt.method == Method::gmwmx) {
      const Eigen::MatrixXd XtSX = d.X.transpose() * S.apply(d.X);
      cov = A * XtSX * A;
      res.timings.covariance = seconds_since(t0);
    } else {
      Eigen::MatrixXd SiX(N, p);
      bool all_converged = true;
      for (Eigen::Index c = 0; c < p; ++c) {
        bool ok = false;
        SiX.col(c) = solve_observed(S, mask, d.X.col(c), 5000, 1e-10, res.cg_iterations, ok);
        all_converged &= ok;
      }
      bool ok = false;
      const Eigen::VectorXd Siy = solve_observed(S, mask, d.y, 5000, 1e-10, res.cg_iterations, ok);
      all_converged &= ok;
      const Eigen::MatrixXd XtSiX = d.X.transpose() * SiX;
      const Eigen::LDLT<Eigen::MatrixXd> gls(XtSiX);
      cov = gls.solve(Eigen::MatrixXd::Identity(p, p));
      beta = gls.solve(d.X.transpose() * Siy);
      if (!all_converged && res.status == Status::ok) {
        res.status = Status::not_converged;
        res.message = fmt::format(
            "the GLS solves did not converge in 5000 conjugate-gradient iterations; the GLS "
            "estimate is not reliable (use --method gmwmx)");
      }
      res.timings.gls = seconds_since(t0);
    }
  }
  cov = 0.5 * (cov + cov.transpose()).eval();
  res.beta = beta;
  res.beta_covariance = cov;
  for (Eigen::Index c = 0; c < p; ++c) {
    const double se = std::sqrt(std::max(cov(c, c), 0.0));
    res.coefficients.push_back(make_estimate(d.names[static_cast<std::size_t>(c)],
                                             d.units[static_cast<std::size_t>(c)], beta(c), se, z));
  }
  seasonal_derived(d, beta, cov, z, res.derived);
  res.fitted = d.X_all * beta;
  res.residuals = d.y - res.fitted;
  for (Eigen::Index i = 0; i < N; ++i)
    if (mask(i) == 0) res.residuals(i) = std::numeric_limits<double>::quiet_NaN();
  res.timings.total = seconds_since(t_start);
  return res;
}

}  // namespace latent::regression
