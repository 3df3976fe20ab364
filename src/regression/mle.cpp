// The exact Gaussian likelihood baseline (Method::mle, regress.hpp): stationary noise on the full
// grid has a Toeplitz covariance T; the observed days' covariance Σ_O is T without the missing rows
// and columns M, and with C = T⁻¹E_M (the columns of T⁻¹ at the missing days)
//   Σ_O⁻¹ = (T⁻¹)_OO − (T⁻¹)_OM C_MM⁻¹ (T⁻¹)_MO,   log det Σ_O = log det T + log det C_MM.
// T⁻¹ comes from the Durbin recursion (O(n²)) in Gohberg–Semencul form (O(n log n) per product, and
// C_MM from its diagonal sums in O(n²)), so one evaluation costs O(n² + (p + 1) n log n + k³), k
// missing days. Noise with a non-stationary component (FL, RW) has no Toeplitz covariance, but its
// increments do: then the same algebra applies to the contrasts y_i − y_0 (Problem, below). β is
// profiled out by GLS and the noise's overall scale analytically; the others by BFGS on the
// unconstrained parameters (central-difference gradient), started from the GMWMX estimate.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "regression/mle.hpp"
#include "regression/noise_fit.hpp"
#include "regression/toeplitz_inverse.hpp"

namespace latent::regression::detail {
namespace {

constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Evaluation {
  double m2ll = kInf;  // −2 log L
  double scale = 1.0;  // ŝ when profiled
  Eigen::VectorXd beta;
  Eigen::MatrixXd beta_cov;  // (XᵀΣ⁻¹X)⁻¹
};

// The vector whose likelihood is evaluated, its design and its missing entries.
//  - Stationary noise: the grid series y (zero on missing days), X, T = Toeplitz of the noise's
//    autocovariance; A = T⁻¹ is the full grid's precision.
//  - Some component not stationary (FL, RW: stationary increments, no variance): the likelihood of
//    the contrasts, i.e. of v_i = y_i − y_0 (i = 1 … n − 1; grid day 0 is observed), which does
//    not depend on where the process is anchored. v = L w with w the increments of the noise, a
//    stationary series (autocovariance c(k) = g(k+1) + g(k−1) − 2g(k), g the semivariogram), so
//    the precision of v is A = D̃ᵀT⁻¹D̃, (D̃u)_k = u_k − u_{k−1}, det L = 1 and
//    log det Cov(v) = log det T. The intercept cancels from the contrasts and is dropped from X;
//    regress() estimates it by GLS afterwards. A_MM = (D̃ᵀT⁻¹D̃)_MM is four shifted blocks of T⁻¹.
// With either, the observed entries' precision is the Schur complement of A at the missing ones.
struct Problem {
  const Design* d = nullptr;
  bool increments = false;
  Eigen::Index intercept = -1;  // the intercept's column of d->X (increments only)
  Eigen::VectorXd y;
  Eigen::MatrixXd X;
  std::vector<Eigen::Index> missing;  // indices into y
  std::vector<Eigen::Index> shifted;  // increments: T⁻¹ indices {m, m + 1} of the missing m, sorted
  std::vector<Eigen::Index> at;       // increments: position of m in `shifted`
  double mo = 0;                      // dimension of the observed vector

  Problem(const Design& design, bool incr) : d(&design), increments(incr) {
    const auto n = static_cast<Eigen::Index>(design.grid_mjd.size());
    if (!increments) {
      y = design.y;
      X = design.X;
      for (Eigen::Index i = 0; i < n; ++i)
        if (!design.observed[static_cast<std::size_t>(i)]) missing.push_back(i);
      mo = static_cast<double>(design.n_observed);
      return;
    }
    for (std::size_t c = 0; c < design.names.size(); ++c)
      if (design.names[c] == "intercept") intercept = static_cast<Eigen::Index>(c);
    LATENT_ASSERT(intercept >= 0 && design.observed.front() && design.observed.back(),
                  "fit_mle: the contrasts need the intercept and observed end days");
    const Eigen::Index p = design.X.cols();
    y = Eigen::VectorXd::Zero(n - 1);
    X = Eigen::MatrixXd::Zero(n - 1, p - 1);
    Eigen::RowVectorXd x0(p - 1);
    for (Eigen::Index c = 0, o = 0; c < p; ++c)
      if (c != intercept) x0(o++) = design.X(0, c);
    for (Eigen::Index i = 1; i < n; ++i) {
      if (!design.observed[static_cast<std::size_t>(i)]) {
        missing.push_back(i - 1);
        continue;
      }
      y(i - 1) = design.y(i) - design.y(0);
      for (Eigen::Index c = 0, o = 0; c < p; ++c)
        if (c != intercept) X(i - 1, o++) = design.X(i, c) - x0(c < intercept ? c : c - 1);
    }
    for (Eigen::Index m : missing) {
      if (shifted.empty() || shifted.back() < m) shifted.push_back(m);
      at.push_back(static_cast<Eigen::Index>(shifted.size()) - 1);
      shifted.push_back(m + 1);
    }
    mo = static_cast<double>(design.n_observed) - 1.0;
  }

  // The first column of T: the noise's autocovariance, or its increments'.
  std::vector<double> toeplitz_column(const process::Model& m) const {
    const auto n = d->grid_mjd.size();
    std::vector<double> g(n), t;
    m.semivariogram(g);
    if (increments) {
      t.resize(n - 1);
      for (std::size_t k = 0; k + 1 < n; ++k)
        t[k] = g[k + 1] + (k > 0 ? g[k - 1] : g[1]) - 2.0 * g[k];
      return t;
    }
    double g0 = 0.0;
    for (std::size_t c = 0; c < m.size(); ++c) g0 += m[c].autocovariance(0);
    t.resize(n);
    for (std::size_t h = 0; h < n; ++h) t[h] = g0 - g[h];
    t[0] = g0;
    return t;
  }

  Eigen::MatrixXd apply(const ToeplitzInverse& Ti, const Eigen::MatrixXd& Y) const {  // A Y
    if (!increments) return Ti.solve(Y);
    Eigen::MatrixXd Z = Y;
    Z.bottomRows(Y.rows() - 1) -= Y.topRows(Y.rows() - 1);  // D̃
    Eigen::MatrixXd W = Ti.solve(Z);
    W.topRows(W.rows() - 1) -= W.bottomRows(W.rows() - 1).eval();  // D̃ᵀ
    return W;
  }

  // A_MM into buf_ (lower triangle; the buffers are reused between evaluations, so one Problem
  // serves one thread).
  mutable Eigen::MatrixXd buf_, shifted_buf_;
  void a_mm(const ToeplitzInverse& Ti) const {
    if (!increments) return Ti.block_lower(missing, buf_);
    Ti.block_lower(shifted, shifted_buf_);
    const Eigen::MatrixXd& B = shifted_buf_;
    const auto k = static_cast<Eigen::Index>(missing.size());
    buf_.resize(k, k);
    for (Eigen::Index b = 0; b < k; ++b) {
      const Eigen::Index pb = at[static_cast<std::size_t>(b)];
      for (Eigen::Index a = b; a < k; ++a) {  // a > b ⇒ pa > pb
        const Eigen::Index pa = at[static_cast<std::size_t>(a)];
        const double up =
            pa > pb ? B(pa, pb + 1) : B(pb + 1, pa);  // (pa, pb + 1) in the lower part
        buf_(a, b) = B(pa, pb) - up - B(pa + 1, pb) + B(pa + 1, pb + 1);
      }
    }
  }

  Evaluation evaluate(const process::Model& m, bool profile_scale) const {
    Evaluation out;
    const ToeplitzInverse Ti(toeplitz_column(m));
    if (!Ti.ok()) return out;
    const Eigen::MatrixXd W = apply(Ti, X);
    const Eigen::VectorXd wy = apply(Ti, y);
    const auto k = static_cast<Eigen::Index>(missing.size());
    Eigen::MatrixXd XSX = X.transpose() * W;
    Eigen::VectorXd XSy = X.transpose() * wy;
    double ySy = y.dot(wy), log_det = Ti.log_det();
    if (k > 0) {
      Eigen::MatrixXd WM(k, W.cols());
      Eigen::VectorXd wyM(k);
      for (Eigen::Index a = 0; a < k; ++a) {
        const Eigen::Index ia = missing[static_cast<std::size_t>(a)];
        WM.row(a) = W.row(ia);
        wyM(a) = wy(ia);
      }
      a_mm(Ti);
      const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(buf_);  // in place
      if (llt.info() != Eigen::Success) return out;
      const Eigen::MatrixXd iW = llt.solve(WM);
      const Eigen::VectorXd iy = llt.solve(wyM);
      XSX -= WM.transpose() * iW;
      XSy -= WM.transpose() * iy;
      ySy -= wyM.dot(iy);
      log_det += 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    }
    const Eigen::LDLT<Eigen::MatrixXd> gls(XSX);
    if (gls.info() != Eigen::Success) return out;
    out.beta = gls.solve(XSy);
    const double q = ySy - out.beta.dot(XSy);
    if (!(q > 0) || !std::isfinite(log_det)) return out;
    if (profile_scale) {
      out.scale = q / mo;
      out.m2ll = mo * std::log(out.scale) + log_det + mo * (1.0 + kLog2Pi);
    } else {
      out.m2ll = log_det + q + mo * kLog2Pi;
    }
    out.beta_cov = gls.solve(Eigen::MatrixXd::Identity(XSX.rows(), XSX.cols()));
    if (profile_scale) out.beta_cov *= out.scale;
    return out;
  }
};

// Minimises f by BFGS with a central-difference gradient and a backtracking line search.
struct Minimum {
  Eigen::VectorXd x;
  double f = kInf;
  bool converged = false;
  int iterations = 0;
};
template <class F>
Minimum bfgs(const F& f, Eigen::VectorXd x, int max_iter) {
  const auto q = x.size();
  auto grad = [&](const Eigen::VectorXd& p, double fp) {
    Eigen::VectorXd gr(q);
    for (Eigen::Index i = 0; i < q; ++i) {
      const double h = 1e-5 * std::max(1.0, std::abs(p(i)));
      Eigen::VectorXd a = p, b = p;
      a(i) += h;
      b(i) -= h;
      const double fa = f(a), fb = f(b);
      gr(i) = std::isfinite(fa) && std::isfinite(fb) ? (fa - fb) / (2 * h)
              : std::isfinite(fa)                    ? (fa - fp) / h
                                                     : (fp - fb) / h;
    }
    return gr;
  };
  Minimum m;
  m.x = x;
  m.f = f(x);
  if (!std::isfinite(m.f)) return m;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(q, q);  // inverse Hessian
  Eigen::VectorXd g = grad(x, m.f);
  for (int it = 0; it < max_iter; ++it) {
    m.iterations = it + 1;
    if (g.lpNorm<Eigen::Infinity>() < 1e-6) {
      m.converged = true;
      break;
    }
    Eigen::VectorXd dir = -H * g;
    if (dir.dot(g) >= 0) {
      H.setIdentity();
      dir = -g;
    }
    const double dmax = dir.lpNorm<Eigen::Infinity>();
    if (dmax > 2.0) dir *= 2.0 / dmax;  // at most 2 units of u per step
    double step = 1.0, fn = kInf;
    Eigen::VectorXd xn;
    for (int ls = 0; ls < 30; ++ls, step *= 0.5) {
      xn = m.x + step * dir;
      fn = f(xn);
      if (std::isfinite(fn) && fn <= m.f + 1e-4 * step * g.dot(dir)) break;
    }
    if (!(fn < m.f)) {
      m.converged = g.lpNorm<Eigen::Infinity>() < 1e-2;  // no decrease left along the gradient
      break;
    }
    const Eigen::VectorXd gn = grad(xn, fn);
    const Eigen::VectorXd s = xn - m.x, y = gn - g;
    const double sy = s.dot(y);
    if (sy > 1e-12) {
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(q, q);
      H = (I - s * y.transpose() / sy) * H * (I - y * s.transpose() / sy) + s * s.transpose() / sy;
    }
    const double df = m.f - fn;
    m.x = xn;
    m.f = fn;
    g = gn;
    if (df < 1e-9 * (1.0 + std::abs(fn)) && s.lpNorm<Eigen::Infinity>() < 1e-7) {
      m.converged = true;
      break;
    }
  }
  return m;
}

}  // namespace

bool all_stationary(const process::Model& m) {
  for (std::size_t c = 0; c < m.size(); ++c)
    if (!m[c].stationary()) return false;
  return true;
}

double mle_m2ll(const Design& d, const process::Model& m) {
  return Problem(d, !all_stationary(m)).evaluate(m, false).m2ll;
}

MleFit fit_mle(const Design& d, const process::Model& start_model, double alpha) {
  MleFit out;
  const Problem pb(d, !all_stationary(start_model));

  // The first component's variance is the scale (profiled): it is held at 1 in u, the others are
  // ratios to it. Shape parameters start inside their domain (|κ|, |φ| ≤ 0.995).
  process::Model base(start_model);
  const int v0 = variance_parameter(base[0]);
  const auto i0 = static_cast<Eigen::Index>(base.parameter_offset(0)) + v0;
  const double s0 = base.values()(i0);
  Eigen::VectorXd vals = base.values();
  for (std::size_t c = 0; c < base.size(); ++c) {
    const auto off = static_cast<Eigen::Index>(base.parameter_offset(c));
    vals(off + variance_parameter(base[c])) /= s0;
  }
  base.set_values(vals);
  Eigen::VectorXd u = base.to_unconstrained();
  for (std::size_t c = 0; c < base.size(); ++c) {
    const auto info = base[c].parameter_info();
    const auto off = static_cast<Eigen::Index>(base.parameter_offset(c));
    for (std::size_t i = 0; i < info.size(); ++i)
      if (info[i].domain == process::Domain::correlation)
        u(off + static_cast<Eigen::Index>(i)) =
            std::clamp(u(off + static_cast<Eigen::Index>(i)), -3.0, 3.0);
  }
  const auto q = u.size();
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < q; ++i)
    if (i != i0) free.push_back(i);
  auto full_u = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd w = u;
    for (std::size_t k = 0; k < free.size(); ++k) w(free[k]) = x(static_cast<Eigen::Index>(k));
    return w;
  };
  auto model_at = [&](const Eigen::VectorXd& w, process::Model& m) {
    try {
      m.set_from_unconstrained(w);
      return true;
    } catch (const InvalidArgument&) {
      return false;
    }
  };
  int evaluations = 0;
  auto profiled = [&](const Eigen::VectorXd& x) {
    ++evaluations;
    process::Model m(base);
    if (!model_at(full_u(x), m)) return kInf;
    return pb.evaluate(m, true).m2ll;
  };
  Eigen::VectorXd x0(static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) x0(static_cast<Eigen::Index>(k)) = u(free[k]);
  const Minimum mn = bfgs(profiled, x0, 100);
  if (!std::isfinite(mn.f)) {
    out.status = Status::numerical_failure;
    out.message = "the likelihood is not finite at the starting point (the GMWMX estimate)";
    out.model = start_model;
    return out;
  }
  process::Model best(base);
  model_at(full_u(mn.x), best);
  const Evaluation ev = pb.evaluate(best, true);
  Eigen::VectorXd v = best.values();
  for (std::size_t c = 0; c < best.size(); ++c) {
    const auto off = static_cast<Eigen::Index>(best.parameter_offset(c));
    v(off + variance_parameter(best[c])) *= ev.scale;
  }
  best.set_values(v);
  out.model = best;
  out.beta = ev.beta;
  out.beta_covariance = ev.beta_cov;
  if (pb.increments) {  // the intercept's row and column are NaN: regress() fills them
    const Eigen::Index p = d.X.cols(), ic = pb.intercept;
    out.intercept_column = ic;
    out.beta = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
    out.beta_covariance = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
    auto full = [ic](Eigen::Index c) { return c < ic ? c : c + 1; };
    for (Eigen::Index a = 0; a + 1 < p; ++a) {
      out.beta(full(a)) = ev.beta(a);
      for (Eigen::Index b = 0; b + 1 < p; ++b)
        out.beta_covariance(full(a), full(b)) = ev.beta_cov(a, b);
    }
  }
  out.m2ll = ev.m2ll;
  out.iterations = mn.iterations;
  out.evaluations = evaluations;
  if (!mn.converged) {
    out.status = Status::not_converged;
    out.message = fmt::format("BFGS stopped after {} iterations before convergence", mn.iterations);
  }

  // Intervals: the observed information (central-difference Hessian of −2 log L in u, all
  // parameters), Cov(u) = 2 H⁻¹, mapped back through the transforms; a parameter at the edge of its
  // domain is held.
  const Eigen::VectorXd ub = best.to_unconstrained();
  auto full_m2ll = [&](const Eigen::VectorXd& w) {
    process::Model m(best);
    if (!model_at(w, m)) return kInf;
    return pb.evaluate(m, false).m2ll;
  };
  const auto names = best.parameter_names();
  std::vector<Eigen::Index> hfree;
  std::string held;
  // A component whose semivariogram is below 1e-6 of the total's at every lag has gone to zero:
  // the likelihood is flat in its variance (and its shape), which is held at that bound.
  const std::size_t n = d.grid_mjd.size();
  std::vector<double> g_total(n), g_one(n);
  best.semivariogram(g_total);
  for (std::size_t c = 0; c < best.size(); ++c) {
    const auto info = best[c].parameter_info();
    const auto off = static_cast<Eigen::Index>(best.parameter_offset(c));
    best[c].semivariogram(g_one);
    double share = 0.0;
    for (std::size_t h = 1; h < n; ++h)
      if (g_total[h] > 0) share = std::max(share, g_one[h] / g_total[h]);
    const bool vanished = share < 1e-6;
    for (std::size_t i = 0; i < info.size(); ++i) {
      const Eigen::Index k = off + static_cast<Eigen::Index>(i);
      // |κ|, |φ| within 1e-7 of their bound; variances and rates are free at any magnitude.
      const bool bounded = info[i].domain == process::Domain::correlation ||
                           info[i].domain == process::Domain::unit ||
                           info[i].domain == process::Domain::matern_shape;
      if (vanished || (bounded && std::abs(ub(k)) > 9.0)) {
        held += (held.empty() ? "" : ", ") + names[static_cast<std::size_t>(k)];
      } else {
        hfree.push_back(k);
      }
    }
  }
  if (!held.empty() && out.status == Status::ok) {
    out.status = Status::at_bound;
    out.message = "at the edge of the parameter space (held fixed for the intervals): " + held;
  }
  const auto hq = static_cast<Eigen::Index>(hfree.size());
  Eigen::MatrixXd H(hq, hq);
  const double f0 = full_m2ll(ub);
  for (Eigen::Index a = 0; a < hq; ++a) {
    for (Eigen::Index b = a; b < hq; ++b) {
      const Eigen::Index ia = hfree[static_cast<std::size_t>(a)];
      const Eigen::Index ib = hfree[static_cast<std::size_t>(b)];
      const double ha = 1e-3 * std::max(1.0, std::abs(ub(ia)));
      const double hb = 1e-3 * std::max(1.0, std::abs(ub(ib)));
      auto at = [&](double da, double db) {
        Eigen::VectorXd w = ub;
        w(ia) += da;
        w(ib) += db;
        return full_m2ll(w);
      };
      H(a, b) = a == b ? (at(ha, 0) - 2 * f0 + at(-ha, 0)) / (ha * ha)
                       : (at(ha, hb) - at(ha, -hb) - at(-ha, hb) + at(-ha, -hb)) / (4 * ha * hb);
      H(b, a) = H(a, b);
    }
  }
  Eigen::MatrixXd cov_u = Eigen::MatrixXd::Constant(q, q, std::numeric_limits<double>::quiet_NaN());
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  if (hq > 0 && ldlt.info() == Eigen::Success && H.allFinite()) {
    const Eigen::MatrixXd C = 2.0 * ldlt.solve(Eigen::MatrixXd::Identity(hq, hq));
    for (Eigen::Index a = 0; a < hq; ++a)
      for (Eigen::Index b = 0; b < hq; ++b)
        cov_u(hfree[static_cast<std::size_t>(a)], hfree[static_cast<std::size_t>(b)]) = C(a, b);
  }
  const double z = normal_quantile(1.0 - alpha / 2.0);
  const Eigen::VectorXd dv = best.d_values_d_unconstrained();
  const Eigen::VectorXd bv = best.values();
  for (Eigen::Index k = 0; k < q; ++k) {
    Estimate e;
    e.name = names[static_cast<std::size_t>(k)];
    {
      std::size_t c = 0;
      while (c + 1 < best.size() && best.parameter_offset(c + 1) <= static_cast<std::size_t>(k))
        ++c;
      const auto info = best[c].parameter_info();
      e.unit = parameter_unit(info[static_cast<std::size_t>(k) - best.parameter_offset(c)].unit,
                              d.units.empty() ? "" : d.units[0], d.sampling_days);
    }
    e.value = bv(k);
    const double se_u = cov_u(k, k) >= 0 ? std::sqrt(cov_u(k, k)) : std::nan("");
    e.se = std::abs(dv(k)) * se_u;
    e.ci_low = e.ci_high = std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(se_u)) {
      for (double sgn : {-1.0, 1.0}) {
        process::Model m(best);
        Eigen::VectorXd w = ub;
        w(k) += sgn * z * se_u;
        (sgn < 0 ? e.ci_low : e.ci_high) = model_at(w, m) ? m.values()(k) : sgn * kInf;
      }
    }
    out.parameters.push_back(e);
  }
  return out;
}

}  // namespace latent::regression::detail
