// latent.regress: station velocities with latent noise (GMWMX), as `latent regress` computes them.
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <pybind11/stl.h>

#include "common.hpp"
#include "latent/core/error.hpp"
#include "latent/core/status.hpp"
#include "latent/io/gnss.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/regress.hpp"

namespace latent::python {
namespace {

py::dict estimates_dict(const std::vector<regression::Estimate>& es) {
  std::vector<std::string> name, unit;
  std::vector<double> value, se, lo, hi;
  for (const auto& e : es) {
    name.push_back(e.name);
    unit.push_back(e.unit);
    value.push_back(e.value);
    se.push_back(e.se);
    lo.push_back(e.ci_low);
    hi.push_back(e.ci_high);
  }
  py::dict d;
  d["name"] = name;
  d["value"] = to_numpy(value);
  d["se"] = to_numpy(se);
  d["lo"] = to_numpy(lo);
  d["hi"] = to_numpy(hi);
  d["unit"] = unit;
  return d;
}

using Relaxation = std::tuple<double, double, std::string>;  // (mjd, tau_days, "exp" | "log")

py::dict regress(const InputArray& mjd_in, const InputArray& value_in,
                 const std::optional<process::Model>& noise, const std::string& method,
                 int seasonal, const std::vector<double>& user_steps,
                 const std::vector<double>& header_offsets,
                 const std::vector<std::tuple<double, bool>>& file_steps,
                 const std::optional<std::tuple<double, std::string>>& postseismic,
                 double sampling_days, const std::string& unit, int levels, double alpha) {
  const auto mjd = samples_of(mjd_in, "mjd");
  const auto value = samples_of(value_in, "value");
  regression::Options opt;
  opt.method = regression::parse_method(method);
  opt.alpha = alpha;
  opt.levels = levels;
  std::vector<regression::StepSource> fs;
  for (const auto& [e, quake] : file_steps) fs.push_back({e, quake});
  std::optional<regression::PostSeismic> relax;
  if (postseismic) {
    relax.emplace();
    relax->tau_days = std::get<0>(*postseismic);
    const auto& kind = std::get<1>(*postseismic);
    if (kind != "exp" && kind != "log")
      throw InvalidArgument("postseismic kind '" + kind + "': expected 'exp' or 'log'");
    relax->kind =
        kind == "exp" ? regression::Relaxation::exponential : regression::Relaxation::logarithmic;
  }
  const process::Model model = noise ? *noise : process::Model();
  if (opt.method != regression::Method::ols && !noise)
    throw InvalidArgument("a noise model is needed for method '" + method + "'");
  regression::Design d;
  regression::Result r;
  std::vector<std::string> dropped;
  {
    py::gil_scoped_release unlocked;
    if (mjd.empty()) throw InvalidArgument("the series is empty");
    const auto tm =
        regression::assemble_trajectory(mjd.front(), mjd.back(), seasonal, user_steps,
                                        header_offsets, fs, relax ? &*relax : nullptr, &dropped);
    d = regression::build_design(mjd, value, tm, sampling_days, unit);
    r = regression::regress(d, model, opt);
  }
  py::dict out;
  out["status"] = std::string(to_string(r.status));
  out["message"] = r.message;
  out["method"] = std::string(regression::to_string(r.method));
  out["coefficients"] = estimates_dict(r.coefficients);
  out["se_white_noise"] = to_numpy(r.beta_ols_white_se);
  out["covariance"] = to_numpy(r.beta_covariance);
  out["derived"] = estimates_dict(r.derived);
  out["noise"] = estimates_dict(r.noise_parameters);
  out["noise_model"] = r.noise.size() ? r.noise.to_string() : std::string();
  out["objective"] = r.objective;
  if (r.method == regression::Method::mle) {
    out["log_likelihood"] = r.log_likelihood;
    out["likelihood_evaluations"] = r.likelihood_evaluations;
  }
  out["n_grid"] = r.n_grid;
  out["n_observed"] = r.n_observed;
  out["missing_fraction"] = r.missing_fraction;
  out["t_ref_mjd"] = d.t_ref_mjd;
  out["dropped_steps"] = dropped;
  out["grid_mjd"] = to_numpy(d.grid_mjd);
  std::vector<double> observed(d.observed.begin(), d.observed.end());
  out["observed"] = to_numpy(observed);
  out["fitted"] = to_numpy(r.fitted);
  out["residuals"] = to_numpy(r.residuals);
  if (r.method != regression::Method::ols) {
    py::dict w;
    Eigen::VectorXd scale_days = r.residual_wv.scales * d.sampling_days;
    w["scale_days"] = to_numpy(scale_days);
    w["variance"] = to_numpy(r.residual_wv.variance);
    w["ci_low"] = to_numpy(r.residual_wv.ci_low);
    w["ci_high"] = to_numpy(r.residual_wv.ci_high);
    w["fitted"] = to_numpy(r.fitted_wv);
    w["components"] = to_numpy(r.fitted_wv_components);
    out["residual_wv"] = w;
  }
  py::dict t;
  t["total"] = r.timings.total;
  t["projection"] = r.timings.projection;
  t["gmwm"] = r.timings.gmwm;
  t["gls"] = r.timings.gls;
  out["timings_s"] = t;
  return out;
}

}  // namespace

void bind_regression(py::module_& m) {
  m.def("regress", &regress, py::arg("mjd").noconvert(), py::arg("value").noconvert(),
        py::arg("noise"), py::arg("method"), py::arg("seasonal"), py::arg("user_steps"),
        py::arg("header_offsets"), py::arg("file_steps"), py::arg("postseismic"),
        py::arg("sampling_days"), py::arg("unit"), py::arg("levels"), py::arg("alpha"),
        "GMWMX regression of one station component (use latent.regress).");
  m.def(
      "parse_epoch_mjd", [](const std::string& s) { return io::parse_epoch_mjd(s); },
      py::arg("text"), "An ISO date YYYY-MM-DD or an MJD number, as --steps takes it, to MJD.");
}

}  // namespace latent::python
