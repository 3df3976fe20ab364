// latent.fit, latent.select and latent.fit_pooled (the gmwm module), and latent.imu (the calibrate
// module's whole IMU calibration, which runs the selection per axis).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "common.hpp"
#include "latent/calibrate/imu_calibration.hpp"
#include "latent/core/error.hpp"
#include "latent/core/series.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/pooled.hpp"
#include "latent/gmwm/select.hpp"
#include "latent/io/kalibr.hpp"
#include "latent/process/model.hpp"

namespace latent::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The names of `latent fit --weights` / `--ci` (gmwm_args.cpp), so that a script can pass the
// same words to both.
gmwm::Weights parse_weights(const std::string& s) {
  static const std::pair<const char*, gmwm::Weights> names[] = {
      {"diagonal", gmwm::Weights::diagonal},
      {"diagonal-ci-width", gmwm::Weights::diagonal_ci_width},
      {"diagonal-eta3", gmwm::Weights::diagonal_eta3},
      {"optimal", gmwm::Weights::optimal},
      {"bootstrap", gmwm::Weights::bootstrap},
      {"identity", gmwm::Weights::identity},
  };
  for (const auto& [name, w] : names)
    if (s == name) return w;
  throw InvalidArgument("weights = '" + s +
                        "': expected diagonal, diagonal-ci-width, diagonal-eta3, optimal, "
                        "bootstrap or identity");
}

gmwm::Intervals parse_intervals(const std::string& s) {
  if (s == "asymptotic") return gmwm::Intervals::asymptotic;
  if (s == "bootstrap") return gmwm::Intervals::bootstrap;
  if (s == "none") return gmwm::Intervals::none;
  throw InvalidArgument("ci = '" + s + "': expected asymptotic, bootstrap or none");
}

// The GMWM settings latent.fit and latent.select share (the CLI's GmwmArgs).
struct FitArgs {
  std::string weights = "diagonal";
  std::string ci = "asymptotic";
  double confidence = 0.95;
  bool robust = false;
  double efficiency = 0.6;
  int levels = 0;
  int first_level = 1;
  int last_level = 0;
  int bootstrap_replicates = 100;
  std::uint64_t seed = 1;
  bool imu_constraints = false;
  bool use_start = false;
  int max_iterations = 500;
  int threads = 0;
  std::string unit;
};

gmwm::Options options(const FitArgs& a) {
  if (!(a.confidence > 0.0 && a.confidence < 1.0))
    throw InvalidArgument("confidence = " + std::to_string(a.confidence) +
                          ": expected a value in (0, 1)");
  gmwm::Options o;
  o.weights = parse_weights(a.weights);
  o.ci = parse_intervals(a.ci);
  o.alpha = 1.0 - a.confidence;
  o.robust = a.robust;
  o.efficiency = a.efficiency;
  o.levels = a.levels;
  o.first_level = a.first_level;
  o.last_level = a.last_level;
  o.bootstrap_replicates = a.bootstrap_replicates;
  o.seed = a.seed;
  o.imu_constraints = a.imu_constraints;
  o.use_start = a.use_start;
  o.max_iterations = a.max_iterations;
  o.threads = a.threads;
  return o;
}

py::dict j_test_dict(const gmwm::JTest& t) {
  py::dict d;
  d["computed"] = t.computed;
  d["statistic"] = t.statistic;
  d["dof"] = t.dof;
  d["p_value"] = t.p_value;
  return d;
}

py::dict fit_dict(const gmwm::Fit& f) {
  const bool ci = f.settings.ci != gmwm::Intervals::none;
  py::dict d;
  d["status"] = std::string(to_string(f.status));
  d["message"] = f.message;
  process::Model model(f.model);
  model.set_rate_hz(f.rate_hz);
  d["model"] = py::cast(std::move(model));
  const auto units = parameter_units(f.model, f.unit);
  py::list params;
  for (std::size_t k = 0; k < f.parameters.size(); ++k) {
    const auto& p = f.parameters[k];
    py::dict e;
    e["name"] = p.name;
    e["unit"] = k < units.size() ? units[k] : p.unit;
    e["value"] = p.value;
    e["se"] = ci ? p.se : kNaN;
    e["lo"] = ci ? p.ci_low : kNaN;
    e["hi"] = ci ? p.ci_high : kNaN;
    e["at_bound"] = p.at_bound;
    e["identified"] = p.identified;
    e["interval"] = ci ? (p.profile ? "profile" : "wald") : "none";
    params.append(e);
  }
  d["params"] = params;
  const auto labels = component_labels(f.model);
  py::list eng;
  for (const auto& e : f.engineering) {
    py::dict o;
    o["component"] = e.component < labels.size() ? labels[e.component] : std::string("?");
    o["name"] = e.name;
    o["symbol"] = e.symbol;
    o["unit"] = e.unit;
    o["value"] = e.value;
    o["se"] = ci ? e.se : kNaN;
    o["lo"] = ci ? e.ci_low : kNaN;
    o["hi"] = ci ? e.ci_high : kNaN;
    eng.append(o);
  }
  d["engineering"] = eng;
  d["theta"] = to_numpy(f.theta);
  d["covariance"] = to_numpy(f.covariance);
  d["objective"] = f.objective;
  d["j_test"] = j_test_dict(f.j_test);
  py::dict wv = wavelet_variance_dict(f.wv);
  wv["fitted"] = to_numpy(f.fitted_wv);
  wv["fitted_components"] = to_numpy(f.fitted_wv_components);
  wv["components"] = labels;
  d["wv"] = wv;
  d["first_level"] = f.first_level;
  d["last_level"] = f.last_level;
  d["weights"] = std::string(gmwm::to_string(f.omega_kind));
  d["omega"] = to_numpy(f.omega);
  d["wv_covariance"] = to_numpy(f.wv_covariance);
  py::dict settings;
  settings["weights"] = std::string(gmwm::to_string(f.settings.weights));
  settings["ci"] = std::string(gmwm::to_string(f.settings.ci));
  settings["bootstrap_replicates"] = f.settings.bootstrap_replicates;
  settings["confidence"] = 1.0 - f.settings.alpha;
  settings["robust"] = f.settings.robust;
  settings["efficiency"] = f.settings.efficiency;
  settings["imu_constraints"] = f.settings.imu_constraints;
  settings["seed"] = f.seed;
  d["settings"] = settings;
  d["rate"] = f.rate_hz;
  d["unit"] = f.unit;
  d["n"] = f.wv.n;
  py::dict diag;
  diag["iterations"] = f.diagnostics.iterations;
  diag["starts_tried"] = f.diagnostics.starts_tried;
  diag["start_objective"] = f.diagnostics.start_objective;
  diag["termination"] = f.diagnostics.termination;
  diag["omega_condition"] = f.diagnostics.omega_condition;
  diag["omega_regularised"] = f.diagnostics.omega_regularised;
  d["diagnostics"] = diag;
  py::dict t;
  t["wavelet_variance"] = f.timings.wavelet_variance;
  t["starting_values"] = f.timings.starting_values;
  t["optimise"] = f.timings.optimise;
  t["weights"] = f.timings.weights;
  t["inference"] = f.timings.inference;
  t["total"] = f.timings.total;
  d["timings_s"] = t;
  return d;
}

py::dict fit(const InputArray& x, const process::Model& model, double rate_hz, const FitArgs& a) {
  const auto s = samples_of(x, "x");
  require_valid_rate(rate_hz, "rate");
  const gmwm::Options opt = options(a);
  const process::Model m(model);  // our copy: another thread may change `model` meanwhile
  const std::string unit = a.unit;
  gmwm::Fit f;
  {
    py::gil_scoped_release unlocked;
    f = gmwm::fit(SeriesView{s, rate_hz, unit, "x"}, m, opt);
  }
  return fit_dict(f);
}

gmwm::Criterion parse_criterion(const std::string& criterion) {
  if (criterion == "wvic") return gmwm::Criterion::wvic;
  if (criterion == "smallest-adequate") return gmwm::Criterion::smallest_adequate;
  throw InvalidArgument("criterion = '" + criterion + "': expected wvic or smallest-adequate");
}

// The dictionary of latent.select (also each axis' `selection` in latent.imu).
py::dict selection_dict(const gmwm::Selection& sel, double rate_hz) {
  py::dict d;
  d["status"] = std::string(to_string(sel.status));
  d["message"] = sel.message;
  py::list cands;
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const auto& c = sel.candidates[i];
    py::dict e;
    e["rank"] = c.rank;
    e["text"] = c.text;
    e["parameters"] = c.parameters;
    e["objective"] = c.objective;
    e["optimism"] = c.optimism;
    e["criterion"] = c.criterion;
    e["j_test"] = j_test_dict(c.j_test);
    e["status"] = std::string(to_string(c.status));
    e["message"] = c.message;
    e["degenerate"] = c.degenerate;
    e["stands_in_for"] = c.stands_in_for;
    e["eligible"] = c.eligible;
    e["equivalent"] = c.equivalent;
    e["selected"] = i == sel.selected;
    process::Model cm(c.model);
    cm.set_rate_hz(rate_hz);
    e["model"] = py::cast(std::move(cm));
    cands.append(e);
  }
  d["candidates"] = cands;
  d["selected"] = sel.selected;
  d["fit"] = fit_dict(sel.fit);
  d["omega"] = to_numpy(sel.omega);
  d["wv_covariance"] = to_numpy(sel.wv_covariance);
  py::dict settings;
  settings["criterion"] = std::string(gmwm::to_string(sel.settings.criterion));
  settings["optimism"] = std::string(gmwm::to_string(sel.settings.optimism));
  settings["optimism_replicates"] = sel.settings.optimism_replicates;
  d["settings"] = settings;
  py::dict t;
  t["wavelet_variance"] = sel.timings.wavelet_variance;
  t["maximal"] = sel.timings.maximal;
  t["candidates"] = sel.timings.candidates;
  t["final_fit"] = sel.timings.final_fit;
  t["total"] = sel.timings.total;
  d["timings_s"] = t;
  return d;
}

py::dict select(const InputArray& x, const process::Model& maximal, double rate_hz,
                const FitArgs& a, const std::string& criterion, const std::string& optimism,
                int optimism_replicates) {
  const auto s = samples_of(x, "x");
  require_valid_rate(rate_hz, "rate");
  gmwm::SelectOptions opt;
  opt.fit = options(a);
  opt.criterion = parse_criterion(criterion);
  if (optimism == "asymptotic") {
    opt.optimism = gmwm::Optimism::asymptotic;
  } else if (optimism == "bootstrap") {
    opt.optimism = gmwm::Optimism::bootstrap;
  } else {
    throw InvalidArgument("optimism = '" + optimism + "': expected asymptotic or bootstrap");
  }
  opt.optimism_replicates = optimism_replicates;
  const process::Model m(maximal);
  const std::string unit = a.unit;
  gmwm::Selection sel;
  {
    py::gil_scoped_release unlocked;
    sel = gmwm::select(SeriesView{s, rate_hz, unit, "x"}, m, opt);
  }
  return selection_dict(sel, rate_hz);
}

// latent.imu: `latent imu` on columns already read (names, units, rates, samples), with the CLI's
// column choice, SI conversion, selection and datasheet (calibrate::calibrate_imu).
py::object finite(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::none(); }

py::dict interval_dict(const calibrate::Interval& i) {
  py::dict d;
  d["value"] = finite(i.value);
  d["lo"] = finite(i.low);
  d["hi"] = finite(i.high);
  return d;
}

py::dict imu(const std::vector<std::string>& names, const std::vector<std::string>& units,
             const std::vector<double>& rates, const std::vector<InputArray>& columns,
             const std::string& source, const calibrate::ImuColumnOptions& co,
             const process::Model& maximal, const std::map<std::string, process::Model>& per_column,
             const FitArgs& a, const std::string& criterion, const std::string& rostopic) {
  if (names.size() != columns.size() || units.size() != columns.size() ||
      rates.size() != columns.size())
    throw InvalidArgument("imu: names, units, rates and columns differ in length");
  std::vector<calibrate::ImuAxis> axes;
  try {
    axes = calibrate::choose_imu_axes(names, co);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(source + ": " + e.what());
  }
  for (const auto& [name, model] : per_column)
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InvalidArgument("model: no column '" + name + "' in " + source);
  calibrate::ImuCalibrationOptions opt;
  opt.select.fit = options(a);
  opt.select.criterion = parse_criterion(criterion);
  std::vector<calibrate::AxisInput> inputs;
  for (const auto& ax : axes) {
    const auto i = ax.column;
    require_valid_rate(rates[i], "rate");
    Series s;
    s.name = names[i];
    s.unit = units[i];
    s.rate_hz = rates[i];
    const auto v = samples_of(columns[i], names[i]);
    s.samples.assign(v.begin(), v.end());
    inputs.push_back(calibrate::si_axis_input(s, ax, co, source));
    const auto it = per_column.find(names[i]);
    opt.maximal_per_axis.push_back(it == per_column.end() ? maximal : it->second);
  }
  calibrate::ImuCalibration cal;
  {
    py::gil_scoped_release unlocked;
    cal = calibrate::calibrate_imu(inputs, opt);
  }
  py::dict d;
  py::list jaxes;
  for (std::size_t k = 0; k < cal.axes.size(); ++k) {
    const auto& c = cal.axes[k];
    py::dict e;
    e["column"] = c.column;
    e["sensor"] = std::string(calibrate::to_string(c.sensor));
    e["axis"] = std::string(1, c.axis);
    e["unit"] = c.unit;
    e["rate"] = inputs[k].series.rate_hz;
    e["n"] = inputs[k].series.size();
    py::dict av;
    av["m"] = to_numpy(c.allan.m);
    av["tau"] = to_numpy(c.allan.tau_s);
    av["adev"] = to_numpy(c.allan.deviation);
    av["lo"] = to_numpy(c.allan.dev_low);
    av["hi"] = to_numpy(c.allan.dev_high);
    av["edf"] = to_numpy(c.allan.edf);
    e["allan"] = av;
    py::list ro;
    for (const auto& r : c.readoffs) {
      py::dict x;
      x["symbol"] = r.symbol;
      x["name"] = r.name;
      x["unit"] = r.unit;
      x["tau"] = r.tau_s;
      x["adev"] = r.adev;
      x["slope"] = r.slope;
      x["value"] = r.value;
      ro.append(x);
    }
    e["readoffs"] = ro;
    py::list sl;
    for (const auto& r : c.slopes) {
      py::dict x;
      x["term"] = std::string(calibrate::to_string(r.range.term));
      x["first"] = r.range.first;
      x["last"] = r.range.last;
      x["name"] = r.name;
      x["symbol"] = r.symbol;
      x["unit"] = r.unit;
      x["value"] = r.value;
      x["lo"] = finite(r.ci_low);
      x["hi"] = finite(r.ci_high);
      x["points"] = r.points;
      sl.append(x);
    }
    e["slopes"] = sl;
    e["selection"] = selection_dict(c.selection, inputs[k].series.rate_hz);
    py::dict bi = interval_dict(c.model_bias_instability);
    bi["unit"] = c.unit;
    e["model_bias_instability"] = bi;
    e["seconds"] = c.seconds;
    jaxes.append(e);
  }
  d["axes"] = jaxes;
  py::list sheet;
  for (const auto& r : cal.datasheet) {
    py::dict x;
    x["column"] = r.column;
    x["quantity"] = r.quantity;
    x["symbol"] = r.symbol;
    x["unit"] = r.unit;
    x["gmwm"] = r.gmwm ? finite(r.gmwm->value) : py::none();
    x["gmwm_lo"] = r.gmwm ? finite(r.gmwm->low) : py::none();
    x["gmwm_hi"] = r.gmwm ? finite(r.gmwm->high) : py::none();
    x["allan_ieee952"] = r.allan ? finite(*r.allan) : py::none();
    sheet.append(x);
  }
  d["datasheet"] = sheet;
  d["warnings"] = cal.warnings;
  if (auto k = calibrate::kalibr_export(cal)) {
    k->rostopic = rostopic;
    py::dict x;
    x["gyroscope_noise_density"] = k->gyroscope_noise_density;
    x["gyroscope_random_walk"] = k->gyroscope_random_walk;
    x["accelerometer_noise_density"] = k->accelerometer_noise_density;
    x["accelerometer_random_walk"] = k->accelerometer_random_walk;
    x["update_rate"] = k->update_rate;
    x["rostopic"] = k->rostopic;
    d["kalibr"] = x;
    d["kalibr_yaml"] = io::kalibr_imu_yaml(*k);
  } else {
    d["kalibr"] = py::none();
    d["kalibr_yaml"] = py::none();
  }
  return d;
}

}  // namespace

// latent.fit_pooled: `latent fit FILE... --pool [--stationarity-test]` on arrays.
py::dict fit_pooled(const std::vector<InputArray>& xs, const process::Model& model, double rate_hz,
                    const FitArgs& a, bool stationarity_test, int stationarity_replicates) {
  std::vector<SeriesView> views;
  const std::string unit = a.unit;
  for (std::size_t i = 0; i < xs.size(); ++i)
    views.push_back(
        SeriesView{samples_of(xs[i], "xs[" + std::to_string(i) + "]"), rate_hz, unit, "x"});
  require_valid_rate(rate_hz, "rate");
  if (stationarity_replicates < 1)
    throw InvalidArgument("stationarity_replicates = " + std::to_string(stationarity_replicates) +
                          ": expected ≥ 1");
  gmwm::PooledOptions o;
  o.fit = options(a);
  o.stationarity_test = stationarity_test;
  o.stationarity_replicates = stationarity_replicates;
  const process::Model m(model);
  gmwm::PooledFit p;
  {
    py::gil_scoped_release unlocked;
    p = gmwm::fit_pooled(views, m, o);
  }
  py::dict d;
  d["fit"] = fit_dict(p.fit);
  py::list reps;
  for (std::size_t i = 0; i < p.replicates.size(); ++i) {
    const auto& r = p.replicates[i];
    py::dict e;
    e["n"] = views[i].size();
    e["objective_at_pooled"] = p.replicate_objectives[i];
    process::Model alone(r.model);
    alone.set_rate_hz(r.rate_hz);
    e["model"] = py::cast(std::move(alone));
    e["status"] = std::string(to_string(r.status));
    e["objective"] = r.objective;
    py::dict wv = wavelet_variance_dict(r.wv);
    e["wv"] = wv;
    reps.append(std::move(e));
  }
  d["replicates"] = reps;
  d["bootstrap_replicates"] = p.bootstrap_replicates;
  py::dict t;
  t["computed"] = p.stationarity.computed;
  t["statistic"] = p.stationarity.statistic;
  t["replicates"] = p.stationarity.replicates;
  t["p_value"] = p.stationarity.p_value;
  t["rejected"] = p.stationarity.rejected;
  t["alpha"] = o.fit.alpha;
  d["stationarity_test"] = t;
  return d;
}

void bind_gmwm(py::module_& m) {
  py::class_<FitArgs>(m, "_FitArgs")
      .def(py::init<>())
      .def_readwrite("weights", &FitArgs::weights)
      .def_readwrite("ci", &FitArgs::ci)
      .def_readwrite("confidence", &FitArgs::confidence)
      .def_readwrite("robust", &FitArgs::robust)
      .def_readwrite("efficiency", &FitArgs::efficiency)
      .def_readwrite("levels", &FitArgs::levels)
      .def_readwrite("first_level", &FitArgs::first_level)
      .def_readwrite("last_level", &FitArgs::last_level)
      .def_readwrite("bootstrap_replicates", &FitArgs::bootstrap_replicates)
      .def_readwrite("seed", &FitArgs::seed)
      .def_readwrite("imu_constraints", &FitArgs::imu_constraints)
      .def_readwrite("use_start", &FitArgs::use_start)
      .def_readwrite("max_iterations", &FitArgs::max_iterations)
      .def_readwrite("threads", &FitArgs::threads)
      .def_readwrite("unit", &FitArgs::unit);
  m.def("fit", &fit, py::arg("x").noconvert(), py::arg("model"), py::arg("rate"), py::arg("args"));
  m.def("fit_pooled", &fit_pooled, py::arg("xs").noconvert(), py::arg("model"), py::arg("rate"),
        py::arg("args"), py::arg("stationarity_test"), py::arg("stationarity_replicates"));
  m.def("select", &select, py::arg("x").noconvert(), py::arg("maximal"), py::arg("rate"),
        py::arg("args"), py::arg("criterion"), py::arg("optimism"), py::arg("optimism_replicates"));
  py::class_<calibrate::ImuColumnOptions>(m, "_ImuColumns")
      .def(py::init<>())
      .def_readwrite("gyro_columns", &calibrate::ImuColumnOptions::gyro_columns)
      .def_readwrite("accel_columns", &calibrate::ImuColumnOptions::accel_columns)
      .def_readwrite("gyro_unit", &calibrate::ImuColumnOptions::gyro_unit)
      .def_readwrite("accel_unit", &calibrate::ImuColumnOptions::accel_unit)
      .def_readwrite("gyro_columns_name", &calibrate::ImuColumnOptions::gyro_columns_name)
      .def_readwrite("accel_columns_name", &calibrate::ImuColumnOptions::accel_columns_name)
      .def_readwrite("gyro_unit_name", &calibrate::ImuColumnOptions::gyro_unit_name)
      .def_readwrite("accel_unit_name", &calibrate::ImuColumnOptions::accel_unit_name);
  m.def("imu", &imu, py::arg("names"), py::arg("units"), py::arg("rates"),
        py::arg("columns").noconvert(), py::arg("source"), py::arg("column_options"),
        py::arg("maximal"), py::arg("per_column"), py::arg("args"), py::arg("criterion"),
        py::arg("rostopic"));
  m.attr("DEFAULT_IMU_MODEL") = std::string(calibrate::kDefaultImuModel);
}

}  // namespace latent::python
