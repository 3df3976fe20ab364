// latent regress FILE...: station velocities with latent noise (GMWMX, MATHS §7;
// docs/regression.md).
#include <omp.h>

#include <fmt/core.h>
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/io/gnss.hpp"
#include "latent/regression/regress.hpp"
#include "progress_line.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

constexpr double kYearDays = 365.25;

struct RegressArgs {
  std::vector<std::string> paths;
  std::string model = "WN+PL";
  std::string method = "gmwmx";
  std::string component;
  std::string format = "auto";
  std::string time_column, value_column;
  int seasonal = 1;
  std::string steps;        // --steps LIST
  std::string steps_file;   // --steps-file FILE (NGL)
  std::string postseismic;  // --postseismic exp:TAU | log:TAU
  bool no_header_offsets = false;
  std::string per = "year";
  int levels = 0;
  double confidence = 0.95;
  int threads = 0;
  bool keep_going = false;
  std::string report;  // --report FILE.html
};

struct Station {
  std::string path;
  io::GnssSeries series;
  regression::TrajectoryModel trajectory;
  regression::Design design;
  regression::Result result;
  std::vector<std::string> dropped;  // steps from a file outside the span
  std::string error;                 // --keep-going: why this station has no result
};

regression::Relaxation relaxation_kind(const std::string& s, double& tau) {
  const auto colon = s.find(':');
  const std::string kind = s.substr(0, colon);
  if (colon == std::string::npos || (kind != "exp" && kind != "log"))
    throw InvalidArgument("--postseismic '" + s + "': expected exp:TAU or log:TAU (TAU in days)");
  const std::string t = s.substr(colon + 1);
  char* end = nullptr;
  tau = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0' || !(tau > 0) || !std::isfinite(tau))
    throw InvalidArgument("--postseismic '" + s + "': the relaxation time '" + t +
                          "' is not a positive number of days");
  return kind == "exp" ? regression::Relaxation::exponential : regression::Relaxation::logarithmic;
}

void prepare(Station& st, const RegressArgs& a) {
  io::GnssReadOptions ro;
  ro.format = io::parse_gnss_format(a.format);
  if (!a.component.empty()) ro.component = io::parse_gnss_component(a.component);
  ro.time_column = a.time_column;
  ro.value_column = a.value_column;
  st.series = io::read_gnss(st.path, ro);
  const auto& s = st.series;
  if (s.mjd.empty()) throw InvalidArgument(st.path + ": no epochs");
  std::vector<double> user_steps;
  if (!a.steps.empty())
    for (const auto& text : split_list(a.steps)) user_steps.push_back(io::parse_epoch_mjd(text));
  std::vector<regression::StepSource> file_steps;
  std::optional<regression::PostSeismic> relax;
  if (!a.steps_file.empty()) {
    for (const auto& step : io::read_ngl_steps(a.steps_file, s.station))
      file_steps.push_back({step.mjd, step.earthquake});
    if (!a.postseismic.empty()) {
      relax.emplace();
      relax->kind = relaxation_kind(a.postseismic, relax->tau_days);
    }
  } else if (!a.postseismic.empty()) {
    throw InvalidArgument(
        "--postseismic applies to the earthquakes of --steps-file; give the NGL steps file");
  }
  st.trajectory =
      regression::assemble_trajectory(s.mjd.front(), s.mjd.back(), a.seasonal, user_steps,
                                      a.no_header_offsets ? std::vector<double>{} : s.offsets_mjd,
                                      file_steps, relax ? &*relax : nullptr, &st.dropped);
  std::sort(st.trajectory.steps_mjd.begin(), st.trajectory.steps_mjd.end());
  st.design =
      regression::build_design(s.mjd, s.value, st.trajectory, s.sampling_period_days, s.unit);
}

// With several stations only the estimates are written: the daily series, the design and the
// fitted curves are released as each station finishes (memory stays flat for a whole network).
void compact(Station& st) {
  auto& s = st.series;
  if (!s.mjd.empty()) s.mjd = {s.mjd.front(), s.mjd.back()};
  s.value = {};
  s.sigma = {};
  auto& d = st.design;
  d.grid_mjd = {};
  d.observed = {};
  d.y = {};
  d.X = {};
  d.X_all = {};
  st.result.fitted = {};
  st.result.residuals = {};
}

double per_factor(const RegressArgs& a) { return a.per == "year" ? kYearDays : 1.0; }

// The trend per year (or day) and its unit; other estimates unchanged.
regression::Estimate shown(const regression::Estimate& e, const RegressArgs& a) {
  regression::Estimate out = e;
  if (e.name == "trend") {
    const double f = per_factor(a);
    out.value *= f;
    out.se *= f;
    out.ci_low *= f;
    out.ci_high *= f;
    const auto slash = e.unit.rfind("/day");
    if (slash != std::string::npos && a.per == "year") out.unit = e.unit.substr(0, slash) + "/yr";
  }
  return out;
}

nlohmann::json estimate_json(const regression::Estimate& e) {
  return {{"name", e.name}, {"value", e.value}, {"se", e.se},
          {"lo", e.ci_low}, {"hi", e.ci_high},  {"unit", e.unit}};
}

nlohmann::json station_json(const Station& st, const RegressArgs& a, bool with_series) {
  nlohmann::json j;
  j["file"] = st.path;
  if (!st.error.empty()) {
    j["status"] = "error";
    j["message"] = st.error;
    return j;
  }
  const auto& s = st.series;
  const auto& r = st.result;
  const auto& d = st.design;
  j["station"] = s.station;
  j["component"] = s.component;
  j["format"] = std::string(io::to_string(s.format));
  j["unit"] = s.unit;
  j["status"] = std::string(to_string(r.status));
  if (!r.message.empty()) j["message"] = r.message;
  j["first_mjd"] = s.mjd.front();
  j["last_mjd"] = s.mjd.back();
  j["t_ref_mjd"] = d.t_ref_mjd;
  j["sampling_days"] = d.sampling_days;
  j["n_grid"] = r.n_grid;
  j["n_observed"] = r.n_observed;
  j["missing_fraction"] = r.missing_fraction;
  j["steps_mjd"] = st.trajectory.steps_mjd;
  j["postseismic_mjd"] = nlohmann::json::array();
  for (const auto& p : st.trajectory.postseismic) j["postseismic_mjd"].push_back(p.mjd);
  if (!st.dropped.empty()) j["dropped_steps"] = st.dropped;
  for (std::size_t c = 0; c < r.coefficients.size(); ++c) {
    auto e = estimate_json(shown(r.coefficients[c], a));
    e["se_white_noise"] = r.beta_ols_white_se(static_cast<Eigen::Index>(c)) *
                          (r.coefficients[c].name == "trend" ? per_factor(a) : 1.0);
    j["coefficients"].push_back(e);
  }
  j["derived"] = nlohmann::json::array();
  for (const auto& e : r.derived) j["derived"].push_back(estimate_json(e));
  j["noise"] = nlohmann::json::array();
  for (const auto& e : r.noise_parameters) j["noise"].push_back(estimate_json(e));
  if (r.method != regression::Method::ols) {
    j["noise_model"] = r.noise.to_string();
    j["objective"] = r.objective;
    if (r.method == regression::Method::mle) {
      j["log_likelihood"] = r.log_likelihood;
      j["likelihood_evaluations"] = r.likelihood_evaluations;
    }
    nlohmann::json w;
    const auto& wv = r.residual_wv;
    std::vector<double> scale_days;
    for (double t : wv.scales) scale_days.push_back(t * d.sampling_days);
    w["scale_days"] = scale_days;
    w["variance"] = std::vector<double>(wv.variance.begin(), wv.variance.end());
    w["ci_low"] = std::vector<double>(wv.ci_low.begin(), wv.ci_low.end());
    w["ci_high"] = std::vector<double>(wv.ci_high.begin(), wv.ci_high.end());
    w["fitted"] = std::vector<double>(r.fitted_wv.begin(), r.fitted_wv.end());
    for (std::size_t c = 0; c < r.noise.size(); ++c) {
      const Eigen::VectorXd col = r.fitted_wv_components.col(static_cast<Eigen::Index>(c));
      w["components"].push_back({{"process", std::string(r.noise[c].code())},
                                 {"fitted", std::vector<double>(col.begin(), col.end())}});
    }
    j["residual_wv"] = w;
  }
  j["timings_s"] = {{"total", r.timings.total},
                    {"projection", r.timings.projection},
                    {"gmwm", r.timings.gmwm},
                    {"gls", r.timings.gls}};
  if (with_series) {
    nlohmann::json ser;
    ser["mjd"] = d.grid_mjd;
    nlohmann::json obs = nlohmann::json::array(), fit = nlohmann::json::array();
    for (std::size_t k = 0; k < d.grid_mjd.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      obs.push_back(d.observed[k] ? nlohmann::json(d.y(i)) : nlohmann::json(nullptr));
      fit.push_back(r.fitted(i));
    }
    ser["value"] = obs;
    ser["fitted"] = fit;
    j["series"] = ser;
  }
  return j;
}

void print_station(const Station& st, const RegressArgs& a) {
  if (!st.error.empty()) {
    fmt::print("{}: error: {}\n", st.path, st.error);
    return;
  }
  const auto& s = st.series;
  const auto& r = st.result;
  const bool metres = s.unit == "m";
  const double k = metres ? 1e3 : 1.0;
  const std::string u = metres ? "mm" : s.unit;
  fmt::print("{} {} ({}, {}): {} of {} days observed ({} % missing), MJD {} .. {}\n", s.station,
             s.component.empty() ? "" : "(" + s.component + ")", st.path, io::to_string(s.format),
             r.n_observed, r.n_grid, num(100 * r.missing_fraction, 3), num(s.mjd.front(), 10),
             num(s.mjd.back(), 10));
  fmt::print("method {}, noise {}, {} % intervals, status {}\n", a.method,
             r.method == regression::Method::ols ? "white (OLS)" : r.noise.to_string(),
             num(100 * a.confidence, 4), to_string(r.status));
  if (!r.message.empty()) fmt::print("  {}\n", r.message);
  for (const auto& dr : st.dropped) fmt::print("  dropped (outside the span): {}\n", dr);
  TextTable t({"coefficient", "value", "se", "low", "high", "unit", "se (white)"});
  for (std::size_t c = 0; c < r.coefficients.size(); ++c) {
    const auto e = shown(r.coefficients[c], a);
    double f = k;
    std::string unit = e.unit;
    if (metres && unit.rfind("m", 0) == 0) unit = "mm" + unit.substr(1);
    if (!metres) f = 1.0;
    const double white = r.beta_ols_white_se(static_cast<Eigen::Index>(c)) *
                         (e.name == "trend" ? per_factor(a) : 1.0);
    t.add_row({e.name, num(f * e.value), num(f * e.se), num(f * e.ci_low), num(f * e.ci_high), unit,
               num(f * white)});
  }
  for (const auto& e : r.derived) {
    const double f = e.unit == "deg" ? 1.0 : k;
    t.add_row({e.name, num(f * e.value), num(f * e.se), num(f * e.ci_low), num(f * e.ci_high),
               e.unit == "deg" ? "deg" : u, ""});
  }
  t.print();
  if (!r.noise_parameters.empty()) {
    TextTable n({"noise parameter", "value", "se", "low", "high", "unit"});
    for (const auto& e : r.noise_parameters)
      n.add_row({e.name, num(e.value), num(e.se), num(e.ci_low), num(e.ci_high), e.unit});
    n.print();
  }
}

std::string csv_text(const std::vector<Station>& stations, const RegressArgs& a) {
  const bool several = stations.size() > 1;
  std::string s =
      several ? "station,component,file,name,value,se,lo,hi,unit\n" : "name,value,se,lo,hi,unit\n";
  for (const auto& st : stations) {
    const std::string prefix =
        several ? fmt::format("{},{},{},", st.series.station, st.series.component, st.path) : "";
    if (!st.error.empty()) continue;
    auto row = [&](const regression::Estimate& e) {
      s += prefix + fmt::format("{},{},{},{},{},{}\n", e.name, exact(e.value), exact(e.se),
                                exact(e.ci_low), exact(e.ci_high), e.unit);
    };
    for (const auto& e : st.result.coefficients) row(shown(e, a));
    for (const auto& e : st.result.derived) row(e);
    for (const auto& e : st.result.noise_parameters) row(e);
  }
  return s;
}

void run(const RegressArgs& a, const OutputArgs& out) {
  if (a.per != "year" && a.per != "day") throw UsageError("--per must be 'year' or 'day'");
  // Flag-level checks of the texts before any file is read (exit 2 with the reason).
  const auto noise = process::Model::parse(a.model);
  const auto method = regression::parse_method(a.method);
  (void)io::parse_gnss_format(a.format);
  if (!a.component.empty()) (void)io::parse_gnss_component(a.component);
  if (!a.steps.empty())
    for (const auto& text : split_list(a.steps)) (void)io::parse_epoch_mjd(text);
  if (!a.postseismic.empty()) {
    double tau = 0.0;
    (void)relaxation_kind(a.postseismic, tau);
  }
  check_report_arg(a.report);
  std::vector<std::string> inputs = a.paths;
  if (!a.steps_file.empty()) inputs.push_back(a.steps_file);
  if (!begin_run(out, {{"--report", a.report}}, inputs)) return;
  for (const auto& p : a.paths) require_input_file(p, "input");
  if (!a.steps_file.empty()) require_input_file(a.steps_file, "--steps-file");

  regression::Options opt;
  opt.method = method;
  opt.alpha = 1.0 - a.confidence;
  opt.levels = a.levels;
  std::vector<Station> stations(a.paths.size());
  for (std::size_t i = 0; i < stations.size(); ++i) stations[i].path = a.paths[i];
  ProgressLine progress(out.quiet || stations.size() < 2);
  std::vector<std::exception_ptr> errors(stations.size());
  std::size_t done = 0;
  const int threads = a.threads > 0 ? a.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::size_t i = 0; i < stations.size(); ++i) {
    try {
      prepare(stations[i], a);
      stations[i].result = regression::regress(stations[i].design, noise, opt);
      if (stations.size() > 1) compact(stations[i]);
    } catch (const std::exception& e) {
      if (a.keep_going) {
        stations[i].error = e.what();
      } else {
        errors[i] = std::current_exception();
      }
    }
#pragma omp critical(regress_progress)
    progress.update("stations", ++done, stations.size());
  }
  progress.clear();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);  // the first bad file, in the order given (exit 2)

  nlohmann::json j;
  j["command"] = "regress";
  j["method"] = a.method;
  j["model"] = a.model;
  j["confidence"] = a.confidence;
  j["trend_per"] = a.per;
  if (stations.size() == 1) {
    j.update(station_json(stations[0], a, true));
  } else {
    j["files"] = a.paths;
    for (const auto& st : stations) j["stations"].push_back(station_json(st, a, false));
  }
  std::string failure;
  for (const auto& st : stations) {
    const auto s = st.result.status;
    if (st.error.empty() && (s == Status::not_converged || s == Status::numerical_failure) &&
        failure.empty())
      failure = st.path + ": " + std::string(to_string(s)) + ": " + st.result.message;
  }
  // Every output is built (and so checked) before any is written; a failed fit writes none.
  const std::string html = failure.empty() ? report_html(a.report, j) : "";
  if (!html.empty()) write_output(a.report, html);
  auto table = [&] {
    for (std::size_t i = 0; i < stations.size(); ++i) {
      print_station(stations[i], a);
      if (i + 1 < stations.size()) fmt::print("\n");
    }
  };
  emit_or_fail(
      out, j, [&] { return csv_text(stations, a); }, table, failure);
}

}  // namespace
}  // namespace latent::cli

void register_regress_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand(
      "regress",
      "Station velocities: trend, seasonal terms and steps of GNSS coordinate series with latent "
      "(coloured) noise, by the GMWMX");
  auto a = std::make_shared<RegressArgs>();
  auto out = std::make_shared<OutputArgs>();
  cmd->add_option("files", a->paths,
                  "Coordinate series: Hector .mom, NGL .tenv3, PBO .pos or CSV with an MJD column "
                  "(several: one station each, in parallel)")
      ->required()
      ->check(file_name());
  cmd->add_option("-m,--model", a->model, "Noise model, e.g. WN+PL, WN+FL, WN+RW, WN+AR1")
      ->capture_default_str();
  cmd->add_option("--method", a->method,
                  "gmwmx (OLS + GMWM of the residuals, sandwich covariance), gmwmx2 (one GLS round "
                  "with the fitted noise), mle (exact Gaussian likelihood; of the increments "
                  "with FL or RW; the baseline), ols (white-noise errors, for comparison)")
      ->capture_default_str();
  cmd->add_option("--component", a->component, "north, east or up (.tenv3, .pos)");
  cmd->add_option("--format", a->format, "auto, mom, tenv3, pos or csv")->capture_default_str();
  cmd->add_option("--time-column", a->time_column, "CSV: the MJD column (default mjd/time/t)");
  cmd->add_option("--value-column", a->value_column, "CSV: the value column (default the other)");
  cmd->add_option("--seasonal", a->seasonal, "0 none, 1 annual, 2 annual + semi-annual")
      ->check(integer_in(0, 2))
      ->capture_default_str();
  cmd->add_option("--steps", a->steps,
                  "Steps at these epochs: dates YYYY-MM-DD or MJD, comma separated");
  cmd->add_option("--steps-file", a->steps_file,
                  "NGL steps file: equipment changes and earthquakes of the station")
      ->check(file_name());
  cmd->add_option("--postseismic", a->postseismic,
                  "Relaxation after each earthquake of --steps-file: exp:TAU or log:TAU (days)");
  cmd->add_flag("--no-header-offsets", a->no_header_offsets,
                "Ignore the file's own offsets (Hector '# offset' lines)");
  cmd->add_option("--per", a->per, "Trend unit: per year or per day")->capture_default_str();
  cmd->add_option("--levels", a->levels, "WV levels J (default ⌊log₂ n⌋ − 1)")
      ->check(integer_in(1, 40));
  add_confidence_option(*cmd, a->confidence);
  cmd->add_option("-j,--threads", a->threads, "Stations in parallel (default: all cores)")
      ->check(integer_in(1, 1024));
  cmd->add_flag("--keep-going", a->keep_going,
                "With several files: a file that cannot be read or fitted gets an error row "
                "instead of stopping the run");
  add_output_args(*cmd, *out, "the estimates");
  add_report_option(*cmd, a->report);
  cmd->callback([a, out] { run(*a, *out); });
}
