// latent.kalman_filter and the likelihood methods of latent.fit (method="mle" | "em"): the
// statespace module. The model comes as `latent kf --model FILE` reads it (apps/latent/
// kf_model.cpp), with the Python argument named "model" where the CLI names the file, so that the
// messages are the CLI's with that one substitution (python/tests/test_statespace.py checks it).
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>

#include "common.hpp"
#include "latent/core/distributions.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/core/series.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/discretise.hpp"
#include "latent/statespace/em.hpp"
#include "latent/statespace/kalman_filter.hpp"
#include "latent/statespace/mle.hpp"
#include "latent/statespace/process_state_space.hpp"
#include "latent/statespace/rts_smoother.hpp"

namespace latent::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What messages call the model (the CLI: the model file's name).
const std::string kModel = "model";

const std::set<std::string> kKeys = {"model", "rate", "Phi", "Q",  "H",       "R", "x0",
                                     "P0",    "F",    "G",   "Qc", "diffuse", "dt"};

// A rate or step from the model: a finite number > 0 (the CLI's positive_number).
double positive_number(const py::handle& v, const std::string& key, const char* unit) {
  double x = 0;
  try {
    x = v.cast<double>();
  } catch (const py::cast_error&) {
    throw InvalidArgument(fmt::format("{}: key '{}' is '{}', expected a number [{}]", kModel, key,
                                      py::str(v).cast<std::string>(), unit));
  }
  if (!std::isfinite(x) || !(x > 0))
    throw InvalidArgument(
        fmt::format("{}: key '{}' is {}, expected a finite number > 0 [{}]", kModel, key, x, unit));
  return x;
}

// A matrix of the model (latent/__init__.py gives every matrix as a 2-D C-contiguous float64
// array: a scalar as 1×1, a flat list as a column). Shape checks and wording of the CLI's
// read_matrix; rows/cols 0 = any.
Eigen::MatrixXd read_matrix(const py::dict& d, const char* key, Eigen::Index rows,
                            Eigen::Index cols, bool required = true) {
  if (!d.contains(key)) {
    if (required)
      throw InvalidArgument(
          fmt::format("{}: key '{}' missing, expected a {}x{} matrix", kModel, key, rows, cols));
    return {};
  }
  const auto a = d[key].cast<py::array_t<double, py::array::c_style>>();
  if (a.ndim() != 2)
    throw InvalidArgument(fmt::format("{}: key '{}' is not a matrix", kModel, key));
  Eigen::MatrixXd M(a.shape(0), a.shape(1));
  const auto r = a.unchecked<2>();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index k = 0; k < M.cols(); ++k) M(i, k) = r(i, k);
  if (M.size() == 0)
    throw InvalidArgument(fmt::format("{}: key '{}' is empty, expected a matrix", kModel, key));
  if (rows > 0 && cols > 0 && (M.rows() != rows || M.cols() != cols))
    throw InvalidArgument(fmt::format("{}: key '{}' is {}x{}, expected {}x{}", kModel, key,
                                      M.rows(), M.cols(), rows, cols));
  return M;
}

// The keys of the model, checked as the CLI checks a model file; returns the model's own rate
// (from 'rate' or 'dt') if it gives one.
std::optional<double> check_keys(const py::dict& d) {
  std::set<std::string> seen;
  for (const auto& kv : d) {
    const std::string key = py::str(kv.first).cast<std::string>();
    if (!kKeys.contains(key))
      throw InvalidArgument(fmt::format(
          "{}: unknown key '{}'; expected Phi, Q, H, R, P0, x0, diffuse (discrete), F, G, Qc, dt "
          "(continuous), model, rate",
          kModel, key));
    seen.insert(key);
  }
  const bool discrete = seen.contains("Phi"), continuous = seen.contains("F"),
             process = seen.contains("model");
  if (discrete + continuous + process != 1)
    throw InvalidArgument(fmt::format(
        "{}: expected exactly one of 'Phi' (discrete), 'F' (continuous) or 'model' (process)",
        kModel));
  if (!discrete && seen.contains("Q"))
    throw InvalidArgument(
        fmt::format("{}: key '{}' belongs to the discrete form (Phi)", kModel, "Q"));
  for (const char* k : {"G", "Qc", "dt"})
    if (!continuous && seen.contains(k))
      throw InvalidArgument(
          fmt::format("{}: key '{}' belongs to the continuous form (F)", kModel, k));
  if (process)
    for (const char* k : {"H", "R", "x0", "P0", "diffuse"})
      if (seen.contains(k))
        throw InvalidArgument(fmt::format(
            "{}: key '{}' is not used with 'model' (the state space comes from the model)", kModel,
            k));
  std::optional<double> rate;
  if (d.contains("rate")) rate = positive_number(d["rate"], "rate", "Hz");
  if (d.contains("dt")) {
    const double dt = positive_number(d["dt"], "dt", "s");
    if (rate && std::abs(*rate * dt - 1.0) > 1e-9)
      throw InvalidArgument(fmt::format(
          "{}: 'dt: {}' and 'rate: {}' disagree (expected dt = 1/rate)", kModel, dt, *rate));
    rate = 1.0 / dt;
  }
  return rate;
}

statespace::DiscreteModel process_model(const py::dict& d, double rate_hz) {
  const py::object v = d["model"];
  process::Model m;  // our copy: another thread may change a latent.Model meanwhile
  if (py::isinstance<process::Model>(v)) {
    m = v.cast<process::Model>();
  } else if (py::isinstance<py::str>(v)) {
    try {
      m = process::Model::parse(v.cast<std::string>());
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("{}: key 'model': {}", kModel, e.what()));
    }
  } else {
    throw InvalidArgument(fmt::format("{}: key 'model' must be a model text", kModel));
  }
  m.set_rate_hz(rate_hz);
  if (!m.has_values())
    throw InvalidArgument(fmt::format("{}: key 'model' \"{}\" needs values for every parameter",
                                      kModel, truncate_for_message(m.to_string())));
  const auto s = statespace::process_state_space(m);
  if (s.has_drift)
    throw InvalidArgument(
        fmt::format("{}: key 'model' has DR; kf takes models without drift", kModel));
  return s.model;
}

// The CLI's build_kf_model for the matrix forms, at the series' rate.
statespace::DiscreteModel matrix_model(const py::dict& d, double rate_hz) {
  statespace::DiscreteModel m;
  if (d.contains("F")) {
    const Eigen::MatrixXd F = read_matrix(d, "F", 0, 0);
    const Eigen::Index n = F.rows();
    if (F.cols() != n)
      throw InvalidArgument(fmt::format("{}: key 'F' is {}x{}, expected a square matrix", kModel,
                                        F.rows(), F.cols()));
    const Eigen::MatrixXd G = read_matrix(d, "G", n, 0, false);
    if (G.size() && G.rows() != n)
      throw InvalidArgument(
          fmt::format("{}: key 'G' has {} rows, expected {} (as F)", kModel, G.rows(), n));
    const Eigen::Index q = G.size() ? G.cols() : n;
    const Eigen::MatrixXd Qc = read_matrix(d, "Qc", q, q);
    const auto disc = statespace::discretise(F, G, Qc, 1.0 / rate_hz);
    m.system.Phi = disc.Phi;
    m.system.Q = disc.Q;
  } else {
    m.system.Phi = read_matrix(d, "Phi", 0, 0);
    const Eigen::Index n = m.system.Phi.rows();
    m.system.Q = read_matrix(d, "Q", n, n);
  }
  const Eigen::Index n = m.system.Phi.rows();
  m.system.H = read_matrix(d, "H", 0, 0);
  if (m.system.H.cols() != n && m.system.H.rows() == n && m.system.H.cols() == 1)
    m.system.H.transposeInPlace();  // a flat list for a single observation row
  m.system.R = read_matrix(d, "R", m.system.H.rows(), m.system.H.rows());
  m.x0 = d.contains("x0") ? Eigen::VectorXd(read_matrix(d, "x0", n, 1)) : Eigen::VectorXd::Zero(n);
  m.P0 = read_matrix(d, "P0", n, n);
  if (d.contains("diffuse")) {
    const py::object v = d["diffuse"];
    const std::string expected =
        fmt::format("{}: key 'diffuse' expected a list of {} true/false values", kModel, n);
    if (!py::isinstance<py::list>(v) && !py::isinstance<py::tuple>(v))
      throw InvalidArgument(expected);
    const auto seq = v.cast<py::sequence>();
    if (seq.size() != static_cast<std::size_t>(n)) throw InvalidArgument(expected);
    for (const auto& e : seq) {
      if (!py::isinstance<py::bool_>(e))
        throw InvalidArgument(fmt::format("{}: key 'diffuse' expected true/false values", kModel));
      m.diffuse.push_back(e.cast<bool>());
    }
  }
  try {
    m.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("{}: {}", kModel, e.what()));
  }
  return m;
}

// z as the filter takes it: 1-D (one observed component) or n × m, C order.
using ObsArray = py::array_t<double, py::array::c_style>;

py::dict kalman_filter(const py::dict& spec, const ObsArray& z, std::optional<double> rate,
                       bool smooth) {
  const std::optional<double> model_rate = check_keys(spec);
  if (rate) require_valid_rate(*rate, "rate");
  if (rate && model_rate && std::abs(*model_rate - *rate) > 1e-9 * *rate)
    throw InvalidArgument(
        fmt::format("rate = {} conflicts with the rate {} Hz of {} ('rate'/'dt'); give one of them",
                    *rate, *model_rate, kModel));
  const double rate_hz = rate ? *rate : model_rate ? *model_rate : 1.0;
  if (z.ndim() != 1 && z.ndim() != 2)
    throw InvalidArgument(fmt::format(
        "z: an array of {} dimensions; expected a 1-D series or an n × m array", z.ndim()));
  const Eigen::Index T = z.shape(0);
  const Eigen::Index m = z.ndim() == 2 ? z.shape(1) : 1;
  if (T == 0) throw InvalidArgument("z: no samples; expected at least one observation");
  const statespace::DiscreteModel model =
      spec.contains("model") ? process_model(spec, rate_hz) : matrix_model(spec, rate_hz);
  if (m != model.obs_dim())
    throw InvalidArgument(fmt::format("z: {} column(s) selected, but H of {} has {} rows", m,
                                      kModel, model.obs_dim()));
  const Eigen::Index n = model.state_dim();
  const double* zp = z.data();
  py::array_t<double> t_out(T), x_out({T, n}), P_out({T, n, n}), nis_out(T);
  double* tp = t_out.mutable_data();
  double* xp = x_out.mutable_data();
  double* Pp = P_out.mutable_data();
  double* np = nis_out.mutable_data();
  statespace::FilterResult r;
  std::string failure;
  {
    py::gil_scoped_release unlocked;
    Eigen::MatrixXd Z(T, m);
    // Column by column as the CLI scans its columns, so the first non-number named is the same.
    for (Eigen::Index j = 0; j < m; ++j)
      for (Eigen::Index k = 0; k < T; ++k) {
        const double v = zp[k * m + j];
        if (std::isinf(v))
          throw InvalidArgument(
              fmt::format("z: column {} row {} is {}, expected a number or NaN", j, k, v));
        Z(k, j) = v;
      }
    r = statespace::kalman_filter(model, Z);
    if (r.status != Status::ok) throw std::runtime_error("Kalman filter: " + r.message);
    statespace::SmootherResult s;
    if (smooth) {
      s = statespace::rts_smoother(r);
      if (s.status != Status::ok) throw std::runtime_error("RTS smoother: " + s.message);
    }
    const auto& xs = smooth ? s.x : r.x_filt;
    const auto& Ps = smooth ? s.P : r.P_filt;
    for (Eigen::Index k = 0; k < T; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      tp[k] = static_cast<double>(k) / rate_hz;
      np[k] = r.nis[k];
      for (Eigen::Index i = 0; i < n; ++i) {
        xp[k * n + i] = xs[kk][i];
        for (Eigen::Index c = 0; c < n; ++c) Pp[(k * n + i) * n + c] = Ps[kk](i, c);
      }
    }
  }
  py::dict d;
  d["estimate"] = smooth ? "smoothed" : "filtered";
  d["t"] = t_out;
  d["x"] = x_out;
  d["P"] = P_out;
  d["nis"] = nis_out;
  d["loglik"] = r.loglik;
  d["loglik_steps"] = r.loglik_steps;
  d["observations"] = r.observations;
  d["diffuse_steps"] = r.diffuse_steps;
  d["status"] = std::string(to_string(r.status));
  d["rate"] = rate_hz;
  return d;
}

// --- latent.fit(method="mle" | "em") ----------------------------------------------------------

// The datasheet quantities of a fitted model, as `latent fit --method mle|em` reports them:
// delta-method SE from Cov(θ̂) (on the log scale for positive quantities); a quantity of one
// parameter takes the image of that parameter's interval. No covariance: no intervals (NaN).
py::list engineering_list(const process::Model& m, const std::string& unit,
                          const Eigen::MatrixXd& cov, double confidence,
                          const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  py::list out;
  const auto labels = component_labels(m);
  const double z = normal_quantile(0.5 + confidence / 2);
  Eigen::Index off = 0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto p = static_cast<Eigen::Index>(m[k].size());
    for (const auto& e : m[k].engineering(unit)) {
      double se = kNaN, lo = kNaN, hi = kNaN;
      if (cov.rows() == static_cast<Eigen::Index>(m.parameter_count()) && e.gradient.size() == p) {
        const Eigen::MatrixXd block = cov.block(off, off, p, p);
        const double var = (e.gradient * block * e.gradient.transpose())(0, 0);
        if (std::isfinite(var) && var >= 0) {
          se = std::sqrt(var);
          if (e.value > 0) {
            lo = e.value * std::exp(-z * se / e.value);
            hi = e.value * std::exp(z * se / e.value);
          } else {
            lo = e.value - z * se;
            hi = e.value + z * se;
          }
          if (lower.size() == cov.rows() && upper.size() == cov.rows())
            process::engineering_interval_from_parameter(m[k], e, unit, lower.segment(off, p),
                                                         upper.segment(off, p), lo, hi);
        }
      }
      py::dict o;
      o["component"] = labels[k];
      o["name"] = e.name;
      o["symbol"] = e.symbol;
      o["unit"] = e.unit;
      o["value"] = e.value;
      o["se"] = se;
      o["lo"] = lo;
      o["hi"] = hi;
      out.append(o);
    }
    off += p;
  }
  return out;
}

py::dict likelihood_fit(const InputArray& x, const process::Model& model, double rate_hz,
                        const std::string& method, double confidence, int max_iterations,
                        const std::string& unit) {
  const auto s = samples_of(x, "x");
  require_valid_rate(rate_hz, "rate");
  if (method != "mle" && method != "em")
    throw InvalidArgument("method = '" + method + "': expected gmwm, mle or em");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InvalidArgument("confidence = " + std::to_string(confidence) +
                          ": expected a value in (0, 1)");
  const process::Model m(model);  // our copy: another thread may change `model` meanwhile
  const std::string u = unit;
  const SeriesView view{s, rate_hz, u, "x"};
  py::dict d;
  d["method"] = method;
  if (method == "mle") {
    statespace::MleOptions o;
    o.confidence = confidence;
    if (max_iterations > 0) o.max_iterations = max_iterations;
    statespace::MleResult r;
    {
      py::gil_scoped_release unlocked;
      r = statespace::fit_mle(view, m, o);
    }
    const auto units = parameter_units(r.model, u);
    py::list params;
    for (Eigen::Index i = 0; i < r.theta.size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double var = r.covariance.rows() > i ? r.covariance(i, i) : kNaN;
      const bool ci = std::isfinite(var) && r.lower.size() > i && std::isfinite(r.lower[i]);
      py::dict e;
      e["name"] = r.names[k];
      e["unit"] = k < units.size() ? units[k] : std::string();
      e["value"] = r.theta[i];
      e["se"] = ci ? std::sqrt(var) : kNaN;
      e["lo"] = ci ? r.lower[i] : kNaN;
      e["hi"] = ci ? r.upper[i] : kNaN;
      e["at_bound"] = k < r.at_bound.size() && r.at_bound[k];
      e["identified"] = true;
      e["interval"] = ci ? "wald" : "none";
      params.append(e);
    }
    d["status"] = std::string(to_string(r.status));
    d["message"] = r.message;
    process::Model fitted(r.model);
    fitted.set_rate_hz(rate_hz);
    d["model"] = py::cast(std::move(fitted));
    d["params"] = params;
    d["engineering"] = engineering_list(r.model, u, r.covariance, confidence, r.lower, r.upper);
    d["theta"] = to_numpy(r.theta);
    d["covariance"] = to_numpy(r.covariance);
    d["loglik"] = r.loglik;
    d["iterations"] = r.iterations;
    d["evaluations"] = r.evaluations;
    d["observations"] = r.observations;
    d["loglik_trace"] = py::none();
    d["mean_removed"] = r.mean_removed;
    d["removed_mean"] = r.removed_mean;
    d["elapsed_s"] = r.elapsed_s;
  } else {
    statespace::EmOptions o;
    if (max_iterations > 0) o.max_iterations = max_iterations;
    statespace::EmResult r;
    {
      py::gil_scoped_release unlocked;
      r = statespace::fit_em(view, m, o);
    }
    const auto units = parameter_units(r.model, u);
    py::list params;
    for (Eigen::Index i = 0; i < r.theta.size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      py::dict e;
      e["name"] = r.names[k];
      e["unit"] = k < units.size() ? units[k] : std::string();
      e["value"] = r.theta[i];
      e["se"] = kNaN;
      e["lo"] = kNaN;
      e["hi"] = kNaN;
      e["at_bound"] = false;
      e["identified"] = true;
      e["interval"] = "none";
      params.append(e);
    }
    d["status"] = std::string(to_string(r.status));
    d["message"] = r.message;
    process::Model fitted(r.model);
    fitted.set_rate_hz(rate_hz);
    d["model"] = py::cast(std::move(fitted));
    d["params"] = params;
    d["engineering"] = engineering_list(r.model, u, Eigen::MatrixXd(), 0.95, {}, {});
    d["theta"] = to_numpy(r.theta);
    d["covariance"] = py::none();
    d["loglik"] = r.loglik;
    d["iterations"] = r.iterations;
    d["evaluations"] = r.em_steps;
    d["observations"] = py::none();
    d["loglik_trace"] = to_numpy(r.loglik_trace);
    d["mean_removed"] = r.mean_removed;
    d["removed_mean"] = r.removed_mean;
    d["elapsed_s"] = r.elapsed_s;
  }
  d["rate"] = rate_hz;
  d["unit"] = u;
  d["n"] = s.size();
  d["confidence"] = confidence;
  return d;
}

}  // namespace

void bind_statespace(py::module_& m) {
  m.def("kalman_filter", &kalman_filter, py::arg("model"), py::arg("z").noconvert(),
        py::arg("rate"), py::arg("smooth"));
  m.def("likelihood_fit", &likelihood_fit, py::arg("x").noconvert(), py::arg("model"),
        py::arg("rate"), py::arg("method"), py::arg("confidence"), py::arg("max_iterations"),
        py::arg("unit"));
}

}  // namespace latent::python
