// latent nav mc --trajectory T --truth-gyro M --truth-accel M --gyro-model M --accel-model M
// --runs N --gnss-rate HZ --gnss-sigma M --outage A-B --seed S [-o summary.json]
// [--epochs epochs.csv]: the Monte Carlo of the validation protocol (docs/navigation.md).
// --truth-model DIR / --filter-model DIR take model directories (latent imu -o); --compare
// DIR,DIR,... runs several filter models on the same realisations.
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/calibrate/imu_columns.hpp"
#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"
#include "latent/nav/monte_carlo.hpp"
#include "latent/nav/trajectory.hpp"
#include "model_arg.hpp"
#include "nav_common.hpp"
#include "progress_line.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

struct NavMcArgs {
  std::string trajectory, origin, truth_gyro, truth_accel, gyro_model, accel_model, lever_arm;
  std::string initial_sigma = "0.1,0.05,0.1";
  std::string noise_recording, noise_units = "rad/s,m/s²";
  std::string truth_model, filter_model;
  std::vector<std::string> compare;
  std::vector<std::string> outages;
  double imu_rate_hz = 0.0, model_rate_hz = 0.0, gnss_rate_hz = 1.0, gnss_sigma_m = 0.02;
  double report_every_s = 1.0;
  std::int64_t runs = 200;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string output, epochs, report;
};

std::pair<double, double> parse_outage(const std::string& text) {
  const auto dash = text.find('-', 1);
  double a = NAN, b = NAN;
  if (dash != std::string::npos) {
    try {
      std::size_t ua = 0, ub = 0;
      a = std::stod(text.substr(0, dash), &ua);
      b = std::stod(text.substr(dash + 1), &ub);
      if (ua != dash || ub != text.size() - dash - 1) a = NAN;
    } catch (const std::exception&) {
      a = NAN;
    }
  }
  if (!(std::isfinite(a) && std::isfinite(b) && a <= b))
    throw UsageError("--outage '" + text +
                     "': expected START-END in seconds with START ≤ END, "
                     "e.g. 60-90");
  return {a, b};
}

// Scale of a gyro or accelerometer unit to rad/s or m/s² (calibrate::si_factor, the units `imu`
// takes); UsageError otherwise.
double unit_scale(const std::string& unit, bool gyro) {
  try {
    return calibrate::si_factor(unit, gyro ? calibrate::Sensor::gyro : calibrate::Sensor::accel);
  } catch (const InvalidArgument& e) {
    throw UsageError(std::string("--noise-units: ") + e.what());
  }
}

// --compare entries: DIR or NAME=DIR, comma separated, the flag repeatable.
std::vector<std::pair<std::string, std::string>> compare_specs(const NavMcArgs& a) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& arg : a.compare)
    for (const auto& item : split_list(arg)) {
      const auto eq = item.find('=');
      std::string name = eq == std::string::npos ? std::string() : item.substr(0, eq);
      std::string dir = eq == std::string::npos ? item : item.substr(eq + 1);
      if (dir.empty() || (eq != std::string::npos && name.empty()))
        throw UsageError("--compare '" + arg +
                         "': expected DIR or NAME=DIR entries, comma "
                         "separated (model directories as latent imu -o writes them)");
      out.emplace_back(std::move(name), std::move(dir));
    }
  if (out.size() == 1)
    throw UsageError("--compare '" + a.compare.front() +
                     "': one filter model; compare at least two (or give it with --filter-model)");
  return out;
}

void run(const NavMcArgs& a) {
  if (!a.output.empty() && a.output != "-" &&
      std::filesystem::path(a.output).extension() != ".json")
    throw UsageError("-o " + a.output + ": expected a file name ending in .json, or -");
  if (!a.epochs.empty() && a.epochs != "-" && std::filesystem::path(a.epochs).extension() != ".csv")
    throw UsageError("--epochs " + a.epochs + ": expected a file name ending in .csv, or -");
  check_report_arg(a.report);
  const nav::TrajectoryReadOptions read = trajectory_read_options(a.origin);
  nav::MonteCarloOptions o;
  for (const auto& text : a.outages) o.outages.push_back(parse_outage(text));
  set_initial_sigma(o.filter, a.initial_sigma);
  if (!a.lever_arm.empty())
    o.filter.lever_arm_b = three_numbers("--lever-arm", a.lever_arm, "x,y,z [m] in the body frame");
  const auto units = split_list(a.noise_units);
  if (units.size() != 2)
    throw UsageError("--noise-units '" + a.noise_units +
                     "': expected GYRO,ACCEL units, e.g. deg/s,g");
  const double gyro_scale = unit_scale(units[0], true), accel_scale = unit_scale(units[1], false);
  if (!a.truth_model.empty() && !(a.truth_gyro.empty() && a.truth_accel.empty()))
    throw UsageError(
        "--truth-model gives both sensors' truth: not with --truth-gyro/--truth-accel");
  const bool per_sensor = !(a.gyro_model.empty() && a.accel_model.empty());
  if (!a.filter_model.empty() && per_sensor)
    throw UsageError(
        "--filter-model gives both sensors' filter models: not with "
        "--gyro-model/--accel-model");
  if (!a.compare.empty() && (per_sensor || !a.filter_model.empty()))
    throw UsageError(
        "--compare gives the filter models: not with --filter-model, --gyro-model "
        "or --accel-model");
  const auto specs = compare_specs(a);
  if (validate_only()) return;
  std::vector<std::string> inputs = {a.trajectory};
  if (!a.noise_recording.empty()) inputs.push_back(a.noise_recording);
  for (const auto* m : {&a.truth_gyro, &a.truth_accel, &a.gyro_model, &a.accel_model})
    for (const auto& f : model_arg_files(*m)) inputs.push_back(f);
  for (const auto& spec : specs)
    for (const auto& f : sensor_model_files(spec.second)) inputs.push_back(f);
  for (const auto* m : {&a.truth_model, &a.filter_model})
    if (!m->empty())
      for (const auto& f : sensor_model_files(*m)) inputs.push_back(f);
  check_output_paths({{"-o", a.output}, {"--epochs", a.epochs}, {"--report", a.report}}, inputs);
  require_input_file(a.trajectory, "--trajectory");
  if (!a.noise_recording.empty()) {
    require_input_file(a.noise_recording, "--noise-recording");
    io::CsvOptions csv;
    csv.columns = "gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z";
    csv.require_finite = true;
    const io::Table t = io::read_table(a.noise_recording, csv);
    for (std::size_t c = 0; c < 6; ++c) {
      std::vector<double> v = t.columns[c].values;
      for (double& x : v) x *= c < 3 ? gyro_scale : accel_scale;
      o.noise_recording.push_back(std::move(v));
    }
  }

  const nav::Trajectory tr = nav::read_trajectory(a.trajectory, read);
  const double span = tr.time_s.back() - tr.time_s.front();
  const double imu_rate =
      a.imu_rate_hz > 0 ? a.imu_rate_hz : static_cast<double>(tr.size() - 1) / span;
  const double model_rate = a.model_rate_hz > 0 ? a.model_rate_hz : imu_rate;
  o.truth_gyro_models = axis_models("--truth-gyro", a.truth_gyro, model_rate);
  o.truth_accel_models = axis_models("--truth-accel", a.truth_accel, model_rate);
  if (!a.truth_model.empty()) {
    const SensorModels t = sensor_models("--truth-model", a.truth_model, model_rate);
    o.truth_gyro_models = t.gyro;
    o.truth_accel_models = t.accel;
  }
  std::vector<nav::FilterUnderTest> filters;
  if (specs.empty()) {
    nav::FilterUnderTest f{"filter", o.filter};
    if (!a.filter_model.empty()) {
      const SensorModels m = sensor_models("--filter-model", a.filter_model, model_rate);
      f.name = m.name;
      f.options.gyro_models = m.gyro;
      f.options.accel_models = m.accel;
    } else {
      f.options.gyro_models = axis_models("--gyro-model", a.gyro_model, model_rate);
      f.options.accel_models = axis_models("--accel-model", a.accel_model, model_rate);
    }
    filters.push_back(std::move(f));
  } else {
    for (const auto& [name, dir] : specs) {
      const SensorModels m = sensor_models("--compare", dir, model_rate);
      nav::FilterUnderTest f{name.empty() ? m.name : name, o.filter};
      f.options.gyro_models = m.gyro;
      f.options.accel_models = m.accel;
      for (const auto& g : filters)
        if (g.name == f.name)
          throw UsageError(fmt::format(
              "--compare: two filter models named '{}'; name them, e.g. gmwm={},allan=…", f.name,
              dir));
      filters.push_back(std::move(f));
    }
  }
  o.runs = static_cast<int>(a.runs);
  o.gnss_rate_hz = a.gnss_rate_hz;
  o.gnss_sigma_m = a.gnss_sigma_m;
  o.seed = a.seed;
  o.report_every_s = a.report_every_s;
  o.threads = a.threads;
  ProgressLine progress(false);  // a terminal only: 200 runs take tens of seconds
  if (progress.active())
    o.progress = [&progress](int done, int total) {
      progress.update("nav mc: runs", static_cast<std::size_t>(done),
                      static_cast<std::size_t>(total));
    };
  const std::vector<nav::MonteCarloResult> results =
      nav::monte_carlo_compare(tr, {.imu_rate_hz = a.imu_rate_hz}, o, filters);
  progress.clear();
  for (std::size_t f = 0; f < results.size(); ++f)
    if (results[f].status != Status::ok)
      throw EstimationFailed(filters.size() > 1 ? filters[f].name + ": " + results[f].message
                                                : results[f].message);
  const nav::MonteCarloResult& r0 = results.front();

  const auto models_json = [](const std::vector<process::Model>& m) {
    nlohmann::json v = nlohmann::json::array();
    for (const auto& x : m) v.push_back(x.to_string());
    return v;
  };
  const auto filter_json = [&](std::size_t f) {
    const nav::MonteCarloResult& r = results[f];
    nlohmann::json j;
    j["name"] = filters[f].name;
    j["states"] = nav::LooselyCoupledEkf(nav::NavState{}, filters[f].options).state_dim();
    j["gyro_models"] = models_json(filters[f].options.gyro_models);
    j["accel_models"] = models_json(filters[f].options.accel_models);
    j["status"] = std::string(to_string(r.status));
    j["message"] = r.message;
    j["fraction_of_epochs_in_band"] = r.fraction_inside;
    j["fraction_of_outage_epochs_in_band"] = r.fraction_inside_outage;
    nlohmann::json outs = nlohmann::json::array();
    for (const auto& d : r.outages)
      outs.push_back({{"start_s", d.start_s},
                      {"end_s", d.end_s},
                      {"rms_horizontal_m", d.rms_horizontal_m},
                      {"mean_sigma_horizontal_m", d.mean_sigma_horizontal_m}});
    j["outages"] = outs;
    // Per epoch, for the report (the CSV has the same and more).
    nlohmann::json e;
    for (const char* k : {"anees", "rms_N", "rms_E", "rms_D", "sigma_N", "sigma_E", "sigma_D",
                          "coverage_position", "coverage_velocity", "coverage_attitude"})
      e[k] = nlohmann::json::array();
    for (const auto& ep : r.epochs) {
      e["anees"].push_back(ep.anees);
      for (int k = 0; k < 3; ++k) {
        e[std::string("rms_") + "NED"[k]].push_back(ep.rms_position_m[k]);
        e[std::string("sigma_") + "NED"[k]].push_back(ep.mean_sigma_position_m[k]);
      }
      e["coverage_position"].push_back(ep.coverage_position);
      e["coverage_velocity"].push_back(ep.coverage_velocity);
      e["coverage_attitude"].push_back(ep.coverage_attitude);
    }
    j["epochs"] = e;
    return j;
  };
  nlohmann::json j;
  j["command"] = "nav mc";
  j["trajectory"] = a.trajectory;
  j["span_s"] = span;
  j["gnss_rate_hz"] = a.gnss_rate_hz;
  j["gnss_sigma_m"] = a.gnss_sigma_m;
  j["runs"] = r0.runs;
  j["seed"] = a.seed;
  j["seconds"] = r0.seconds;
  j["anees_band"] = {r0.anees_band_lo, r0.anees_band_hi};
  j["coverage_band"] = {r0.coverage_band_lo, r0.coverage_band_hi};
  j["truth_gyro_models"] = models_json(o.truth_gyro_models);
  j["truth_accel_models"] = models_json(o.truth_accel_models);
  j["noise_recording"] = a.noise_recording;
  j["epochs"] = {{"t_s", nlohmann::json::array()}, {"in_outage", nlohmann::json::array()}};
  for (const auto& ep : r0.epochs) {
    j["epochs"]["t_s"].push_back(ep.time_s);
    j["epochs"]["in_outage"].push_back(ep.in_outage);
  }
  j["outage_intervals"] = nlohmann::json::array();
  for (const auto& [x, y] : o.outages) j["outage_intervals"].push_back({x, y});
  j["filters"] = nlohmann::json::array();
  for (std::size_t f = 0; f < results.size(); ++f) j["filters"].push_back(filter_json(f));
  if (results.size() == 1) {  // one filter: its summary at the top level, too
    for (const char* k : {"status", "message", "fraction_of_epochs_in_band",
                          "fraction_of_outage_epochs_in_band", "outages"})
      j[k] = j["filters"][0][k];
  }
  const auto csv = [&] {
    io::Table t;
    t.time.name = "t_s";
    t.time.unit = "s";
    const char* names[13] = {"anees",
                             "rms_N",
                             "rms_E",
                             "rms_D",
                             "rms_vN",
                             "rms_vE",
                             "rms_vD",
                             "rms_psiN",
                             "rms_psiE",
                             "rms_psiD",
                             "coverage_position",
                             "coverage_velocity",
                             "coverage_attitude"};
    const char* units[13] = {"",    "m",   "m",   "m", "m/s", "m/s", "m/s",
                             "rad", "rad", "rad", "",  "",    ""};
    std::vector<double> outage;
    for (const auto& e : r0.epochs) {
      t.time.values.push_back(e.time_s);
      outage.push_back(e.in_outage ? 1.0 : 0.0);
    }
    t.add_column("in_outage", std::move(outage));
    for (std::size_t f = 0; f < results.size(); ++f) {
      std::vector<std::vector<double>> c(13);
      for (const auto& e : results[f].epochs) {
        const double v[13] = {e.anees,
                              e.rms_position_m.x(),
                              e.rms_position_m.y(),
                              e.rms_position_m.z(),
                              e.rms_velocity_m_s.x(),
                              e.rms_velocity_m_s.y(),
                              e.rms_velocity_m_s.z(),
                              e.rms_attitude_rad.x(),
                              e.rms_attitude_rad.y(),
                              e.rms_attitude_rad.z(),
                              e.coverage_position,
                              e.coverage_velocity,
                              e.coverage_attitude};
        for (int k = 0; k < 13; ++k) c[static_cast<std::size_t>(k)].push_back(v[k]);
      }
      // One filter: the plain names; several: prefixed by the filter's name ("gmwm.anees").
      const std::string prefix = results.size() > 1 ? filters[f].name + "." : std::string();
      for (int k = 0; k < 13; ++k)
        t.add_column(prefix + names[k], std::move(c[static_cast<std::size_t>(k)]), units[k]);
    }
    return t;
  };
  const std::string html = report_html(a.report, j);
  if (!a.output.empty()) write_output(a.output, j.dump(2) + "\n");
  if (!a.epochs.empty()) io::write_csv(a.epochs, csv());
  if (!html.empty()) write_output(a.report, html);
  if (a.output == "-" || a.epochs == "-") return;
  if (results.size() == 1) {
    fmt::print(
        "{} runs of {} s ({} s, seed {}): ANEES in its 95 % band [{}, {}] at {} % of the "
        "epochs ({} % of the outage epochs)\n",
        r0.runs, num(span, 6), num(r0.seconds, 3), a.seed, num(r0.anees_band_lo, 4),
        num(r0.anees_band_hi, 4), num(100 * r0.fraction_inside, 3),
        num(100 * r0.fraction_inside_outage, 3));
    for (const auto& d : r0.outages)
      fmt::print("outage {}–{} s: horizontal drift {} m RMS over the runs, filter σ {} m\n",
                 num(d.start_s, 6), num(d.end_s, 6), num(d.rms_horizontal_m, 4),
                 num(d.mean_sigma_horizontal_m, 4));
    return;
  }
  fmt::print(
      "{} filter models on the same {} runs of {} s ({} s, seed {}); ANEES 95 % band [{}, {}]\n",
      results.size(), r0.runs, num(span, 6), num(r0.seconds, 3), a.seed, num(r0.anees_band_lo, 4),
      num(r0.anees_band_hi, 4));
  std::vector<std::string> head = {"filter", "states", "ANEES in band", "in outages"};
  for (const auto& d : r0.outages) {
    head.push_back(fmt::format("drift {}–{} s RMS [m]", num(d.start_s, 6), num(d.end_s, 6)));
    head.push_back("filter σ [m]");
  }
  TextTable table(head);
  for (std::size_t f = 0; f < results.size(); ++f) {
    const auto& r = results[f];
    std::vector<std::string> row = {
        filters[f].name, fmt::format("{}", j["filters"][f]["states"].get<int>()),
        num(100 * r.fraction_inside, 3) + " %", num(100 * r.fraction_inside_outage, 3) + " %"};
    for (const auto& d : r.outages) {
      row.push_back(num(d.rms_horizontal_m, 4));
      row.push_back(num(d.mean_sigma_horizontal_m, 4));
    }
    table.add_row(row);
  }
  table.print();
}

}  // namespace
}  // namespace latent::cli

void register_nav_mc_command(CLI::App& nav) {
  using namespace latent::cli;
  auto* cmd = nav.add_subcommand(
      "mc",
      "Monte Carlo of the validation protocol: emulated IMU + errors from a truth model, GNSS "
      "with outages, the EKF with the filter model under test; NEES, RMS, coverage, drift");
  auto a = std::make_shared<NavMcArgs>();
  cmd->add_option("--trajectory", a->trajectory, "Reference trajectory (as for nav emulate)")
      ->required()
      ->check(file_name());
  cmd->add_option("--origin", a->origin, "Origin of a NED trajectory: lat,lon,h [deg,deg,m]");
  cmd->add_option("--imu-rate", a->imu_rate_hz, "IMU rate [Hz]; default the trajectory's")
      ->check(positive_finite("Hz"));
  cmd->add_option("--truth-gyro", a->truth_gyro,
                  "Truth gyro error model [rad/s]: text or @FILE, 1 model or 3 (x, y, z)");
  cmd->add_option("--truth-accel", a->truth_accel, "Truth accelerometer error model [m/s²]");
  cmd->add_option("--gyro-model", a->gyro_model, "Filter gyro error model [rad/s]");
  cmd->add_option("--accel-model", a->accel_model, "Filter accelerometer error model [m/s²]");
  cmd->add_option("--truth-model", a->truth_model,
                  "Truth models of both sensors: a model directory (latent imu -o DIR: "
                  "gyro_models.txt, accel_models.txt) or GYRO_FILE,ACCEL_FILE");
  cmd->add_option("--filter-model", a->filter_model,
                  "Filter models of both sensors: a model directory or GYRO_FILE,ACCEL_FILE");
  cmd->add_option("--compare", a->compare,
                  "Several filter models on the same realisations: DIR or NAME=DIR entries, "
                  "comma separated (e.g. gmwm=calib/,allan=allan/,wn=wn-only/)");
  cmd->add_option("--model-rate", a->model_rate_hz,
                  "Rate [Hz] of the models' per-sample parameters; default the IMU rate")
      ->check(positive_finite("Hz"));
  cmd->add_option("--runs", a->runs, "Monte Carlo runs")
      ->check(integer_in(1, 100000))
      ->capture_default_str();
  cmd->add_option("--gnss-rate", a->gnss_rate_hz, "GNSS fix rate [Hz]")
      ->check(positive_finite("Hz"))
      ->capture_default_str();
  cmd->add_option("--gnss-sigma", a->gnss_sigma_m, "1σ per NED component of a fix [m]")
      ->check(positive_finite("m"))
      ->capture_default_str();
  cmd->add_option("--outage", a->outages, "GNSS outage START-END [s] (repeatable), e.g. 60-90");
  cmd->add_option(
         "--noise-recording", a->noise_recording,
         "Static recording (columns gyro_x..z, accel_x..z, at the IMU rate): each run adds "
         "a random window of it, mean removed")
      ->check(file_name());
  cmd->add_option(
         "--noise-units", a->noise_units,
         "Units of the recording: GYRO,ACCEL, as latent imu takes them (rad/s, deg/s, deg/h, …; "
         "m/s², g, mg, …)")
      ->capture_default_str();
  cmd->add_option("--lever-arm", a->lever_arm, "IMU → antenna in the body frame: x,y,z [m]");
  cmd->add_option("--initial-sigma", a->initial_sigma,
                  "Initial 1σ: position,velocity,attitude [m,m/s,deg]; errors drawn from it")
      ->capture_default_str();
  cmd->add_option("--report-every", a->report_every_s, "Statistics every … [s]")
      ->check(positive_finite("s"))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Master seed, 0 … 2^64−1 (same seed → same numbers)")
      ->check(uint64_text())
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads (0 = all cores); results do not depend on it")
      ->check(integer_in(0, 1024))
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Summary JSON, atomically; - for standard output")
      ->check(file_name());
  cmd->add_option("--epochs", a->epochs, "Per-epoch statistics CSV (with units)")
      ->check(file_name());
  add_report_option(*cmd, a->report);
  cmd->callback([a] { run(*a); });
}
