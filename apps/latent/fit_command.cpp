// latent fit FILE --model TEXT: estimate a latent error model per column (GMWM, or MLE/EM through
// the Kalman filter), with intervals in per-sample and engineering units.
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "fit_report.hpp"
#include "gmwm_args.hpp"
#include "latent/calibrate/imu_columns.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/core/units.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/pooled.hpp"
#include "latent/io/atomic_file.hpp"
#include "latent/io/kalibr.hpp"
#include "latent/statespace/em.hpp"
#include "latent/statespace/mle.hpp"
#include "model_arg.hpp"
#include "progress_line.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

struct FitArgs {
  std::string model;
  std::string method = "gmwm";
  GmwmArgs g;
  std::string start;
  std::string kalibr;
  std::string rostopic = "/imu0";
  std::string model_out;
  std::string report;  // --report FILE.html
  bool strict = false;
  bool pool = false;
  bool stationarity_test = false;
  int stationarity_replicates = 100;
  // Progress of one column's estimation (stage, fraction), for the progress line; may be empty.
  std::function<void(const std::string& column, std::string_view stage, double fraction)> progress;
};

void check_args(const FitArgs& a) {
  if (a.method != "gmwm") {
    if (a.g.robust) throw UsageError("--robust applies to --method gmwm only");
    if (a.g.weights != "diagonal" || a.g.ci != "asymptotic" || !a.g.levels.empty())
      throw UsageError("--weights, --ci and --levels apply to --method gmwm only");
  }
  (void)gmwm_options(a.g);  // --levels
  check_report_arg(a.report);
}

// The components' codes in canonical order ("GM,RW,WN"): the structure of a model, whatever the
// order it was written in.
std::string structure(const process::Model& m) {
  const process::Model c = m.canonical_order();
  std::string s;
  for (std::size_t k = 0; k < c.size(); ++k) s += (k ? "+" : "") + std::string(c[k].code());
  return s;
}

ColumnFit fit_column(const Series& s, const FitArgs& a) {
  process::Model model = parse_model_arg(a.model, s.name);
  const bool with_start = !a.start.empty();
  if (with_start) {
    process::Model start = parse_model_arg(a.start, s.name);
    if (start.to_string().empty() || !start.has_values())
      throw InvalidArgument("--start '" + truncate_for_message(start.to_string()) +
                            "': every parameter needs a value");
    // The start gives values for the model's parameters: a different structure would silently
    // fit another model.
    if (structure(start) != structure(model))
      throw InvalidArgument("--start '" + truncate_for_message(start.to_string()) +
                            "' has the components " + truncate_for_message(structure(start)) +
                            ", but --model '" + truncate_for_message(model.to_string()) + "' has " +
                            truncate_for_message(structure(model)) +
                            "; expected a start for the same components");
    model = std::move(start);
  }
  if (a.method == "gmwm") {
    gmwm::Options o = gmwm_options(a.g);
    o.use_start = with_start;
    if (a.progress)
      o.progress = [&a, name = s.name](std::string_view stage, double f) {
        a.progress(name, stage, f);
      };
    return from_gmwm(s, gmwm::fit(s.view(), model, o));
  }
  if (a.method == "mle") {
    statespace::MleOptions o;
    o.confidence = a.g.confidence;
    return from_mle(s, statespace::fit_mle(s.view(), model, o), a.g.confidence);
  }
  statespace::EmOptions o;
  return from_em(s, statespace::fit_em(s.view(), model, o));
}

// One column of several recordings, pooled (MGMWM): the pooled fit as `fit` reports a fit, plus
// each replicate's share of the objective, its fit alone, and the near-stationarity test.
ColumnFit pooled_column(const std::vector<io::SeriesFile>& files, std::size_t c,
                        const std::vector<std::string>& paths, const FitArgs& a) {
  const Series& s0 = files[0].series[c];
  std::vector<SeriesView> views;
  for (std::size_t i = 0; i < files.size(); ++i) views.push_back(files[i].series[c].view());
  gmwm::PooledOptions o;
  o.fit = gmwm_options(a.g);
  if (a.progress)
    o.fit.progress = [&a, name = s0.name](std::string_view stage, double f) {
      a.progress(name, stage, f);
    };
  o.stationarity_test = a.stationarity_test;
  o.stationarity_replicates = a.stationarity_replicates;
  gmwm::PooledFit p;
  try {
    p = gmwm::fit_pooled(views, parse_model_arg(a.model, s0.name), o);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("column '" + s0.name + "': " + e.what());
  }
  ColumnFit cf = from_gmwm(s0, p.fit);
  std::size_t total = 0;
  std::vector<std::size_t> sizes;
  for (const auto& f : files) {
    sizes.push_back(f.series[c].size());
    total += sizes.back();
  }
  const nlohmann::json reps = pooled_replicates_json(p, paths, sizes);
  cf.json["pooled"] = {{"replicates", reps}, {"bootstrap_replicates", p.bootstrap_replicates}};
  cf.summary.insert(cf.summary.begin(), {"pooled", fmt::format("{} recordings, {} samples in all",
                                                               files.size(), total)});
  if (p.stationarity.computed) {
    const auto& t = p.stationarity;
    cf.json["pooled"]["stationarity_test"] = {{"statistic", t.statistic},
                                              {"replicates", t.replicates},
                                              {"p_value", t.p_value},
                                              {"alpha", o.fit.alpha},
                                              {"rejected", t.rejected}};
    cf.summary.push_back(
        {"near-stationarity test",
         fmt::format("Q = {} , p = {} (B = {}): {}", num(t.statistic, 5), num(t.p_value, 3),
                     t.replicates,
                     t.rejected ? "rejected, the recordings are not one process (nearly "
                                  "stationary); the pooled model is their compromise"
                                : "not rejected, the recordings are consistent with one process")});
  }
  std::string shares;
  for (std::size_t i = 0; i < files.size(); ++i)
    shares += (i ? ", " : "") + num(p.replicate_objectives[i], 4);
  cf.summary.push_back({"objective per recording", shares});
  return cf;
}

// SI factor of a column for --kalibr: calibrate::si_factor, an empty unit taken as SI (warned).
double si_factor(const std::string& unit, calibrate::Sensor sensor, const std::string& column) {
  if (unit.empty()) return 1.0;
  try {
    return calibrate::si_factor(unit, sensor);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("--kalibr: column '" + column + "': " + e.what());
  }
}

std::string kalibr_text(const FitArgs& a, const std::vector<Series>& cols,
                        const std::vector<ColumnFit>& fits) {
  io::KalibrImu imu;
  imu.rostopic = a.rostopic;
  int gyros = 0, accels = 0;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const auto axis = calibrate::classify_column(cols[c].name);  // the names `imu` recognises
    if (!axis) continue;
    const bool gyro = axis->sensor == calibrate::Sensor::gyro;
    const double k = si_factor(cols[c].unit, axis->sensor, cols[c].name);
    if (cols[c].unit.empty())
      fmt::print(stderr, "latent: warning: --kalibr: column '{}' has no unit; assuming {}\n",
                 cols[c].name, gyro ? "rad/s" : "m/s^2");
    const auto nd = fits[c].white_noise_density();
    const auto rw = fits[c].random_walk_density();
    if (!nd || !rw)
      throw InvalidArgument("--kalibr: the model of column '" + cols[c].name +
                            "' needs a WN and a RW component (Kalibr's noise density and random "
                            "walk)");
    // Kalibr takes one value for the three axes: the largest (most conservative) one.
    if (gyro) {
      imu.gyroscope_noise_density = std::max(imu.gyroscope_noise_density, *nd * k);
      imu.gyroscope_random_walk = std::max(imu.gyroscope_random_walk, *rw * k);
      ++gyros;
    } else {
      imu.accelerometer_noise_density = std::max(imu.accelerometer_noise_density, *nd * k);
      imu.accelerometer_random_walk = std::max(imu.accelerometer_random_walk, *rw * k);
      ++accels;
    }
    imu.update_rate = cols[c].rate_hz;
  }
  if (gyros == 0 || accels == 0)
    throw InvalidArgument(fmt::format(
        "--kalibr: needs gyroscope and accelerometer columns (named as `latent imu` finds them: "
        "gyro_x, gx, wx, … and acc_x, accel_x, ax, …); found {} gyro and {} accel column(s)",
        gyros, accels));
  return io::kalibr_imu_yaml(imu);
}

void run(const InputArgs& in, const FitArgs& a, const OutputArgs& out) {
  check_args(a);
  if (a.pool && in.paths.size() < 2)
    throw UsageError("--pool: one input file; expected two or more recordings of the sensor");
  if (a.pool && a.method != "gmwm") throw UsageError("--pool applies to --method gmwm only");
  if (a.stationarity_test && !a.pool) throw UsageError("--stationarity-test needs --pool");
  if (in.paths.size() > 1 && !a.pool && !a.kalibr.empty())
    throw UsageError(
        "--kalibr: several files without --pool give one fit per file; pass one file "
        "or --pool");
  std::vector<std::string> inputs = in.paths;
  for (const auto* arg : {&a.model, &a.start})
    for (const auto& file : model_arg_files(*arg)) inputs.push_back(file);
  if (!begin_run(out,
                 {{"--model-out", a.model_out}, {"--kalibr", a.kalibr}, {"--report", a.report}},
                 inputs))
    return;
  // Parse the model once up front so that a bad model text fails before any reading.
  if (a.model.empty() || a.model[0] != '@') (void)parse_model_text(a.model);
  if (!a.start.empty() && a.start[0] != '@') (void)parse_model_text(a.start);
  const auto files = load_inputs(in, a.pool);
  const std::vector<Series> cols = input_columns(files, in.paths, a.pool);
  std::vector<ColumnFit> fits(cols.size());
  std::vector<std::exception_ptr> errors(cols.size());
  std::mutex print_mutex;
  // The bootstraps are the loops that take long (intervals, the stationarity test): a progress
  // line for them (a terminal only).
  ProgressLine progress(out.quiet);
  FitArgs args = a;
  if (progress.active() && (a.g.ci == "bootstrap" || a.stationarity_test)) {
    args.progress = [&progress, B = a.g.bootstrap_replicates, S = a.stationarity_replicates](
                        const std::string& column, std::string_view stage, double f) {
      if (stage != "bootstrap" && stage != "stationarity") return;
      const int n = stage == "bootstrap" ? B : S;
      progress.update("fit " + column + ": " + std::string(stage),
                      static_cast<std::size_t>(f * n + 0.5), static_cast<std::size_t>(n));
    };
  }
  // Columns are independent: fit them in parallel (each fit is deterministic given its seed).
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < cols.size(); ++c) {
    try {
      fits[c] = a.pool ? pooled_column(files, c, in.paths, args) : fit_column(cols[c], args);
      progress.clear();
      std::lock_guard<std::mutex> lock(print_mutex);
      fmt::print(stderr, "latent: fitted '{}' ({} samples) by {} in {} s: {}\n", cols[c].name,
                 cols[c].size(), a.method, num(fits[c].elapsed_s, 3), fits[c].status_text());
    } catch (...) {
      errors[c] = std::current_exception();
    }
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);

  nlohmann::json j;
  j["file"] = in.path;
  if (in.paths.size() > 1) j["files"] = in.paths;
  j["pooled"] = a.pool;
  j["method"] = a.method;
  j["model"] = a.model;
  j["settings"] = gmwm_settings_json(a.g);
  for (const auto& fc : fits) j["columns"].push_back(fc.json);

  // One rule for every method: a failed fit writes no file (exit 3); the terminal still shows it.
  std::string failure;
  for (const auto& fc : fits) {
    if (fc.failed() && failure.empty()) failure = "column '" + fc.column + "': " + fc.status_text();
  }
  // Every output is built (and so checked) before any is written; each is written atomically.
  std::string model_text, kalibr_yaml;
  if (failure.empty() && !a.model_out.empty()) {
    model_text = "# fitted by latent fit --method " + a.method + " on " + in.path + "\n";
    for (std::size_t c = 0; c < fits.size(); ++c)
      model_text += (fits.size() > 1 ? cols[c].name + ": " : "") + fits[c].model_text + "\n";
  }
  if (failure.empty() && !a.kalibr.empty()) kalibr_yaml = kalibr_text(a, cols, fits);
  const std::string html = failure.empty() ? report_html(a.report, j) : "";
  if (!model_text.empty()) write_output(a.model_out, model_text);
  if (!html.empty()) write_output(a.report, html);
  if (!kalibr_yaml.empty()) write_output(a.kalibr, kalibr_yaml);
  auto csv = [&] { return fits_csv(fits); };
  auto table = [&] {
    for (std::size_t c = 0; c < fits.size(); ++c) {
      print_fit(fits[c], a.g.confidence);
      if (c + 1 < fits.size()) fmt::print("\n");
    }
  };
  emit_or_fail(out, j, csv, table, failure);
  if (a.strict) {
    int grade = 0;
    std::string which;
    for (const auto& fc : fits) {
      const int g = fc.strict_grade();
      if (g > grade) {
        grade = g;
        which = "column '" + fc.column + "': " + std::string(to_string(fc.status));
      }
    }
    if (grade == exit_strict_at_bound)
      throw StrictGrade(grade, which +
                                   ": a parameter at a bound (the others' intervals usable); "
                                   "output written; exit 4");
    if (grade == exit_strict_no_intervals)
      throw StrictGrade(grade, which + ": intervals not usable; output written; exit 5");
  }
}

}  // namespace
}  // namespace latent::cli

void register_fit_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand(
      "fit",
      "Fit a latent error model per column: GMWM (default), or MLE / EM via a Kalman filter");
  auto in = std::make_shared<InputArgs>();
  auto a = std::make_shared<FitArgs>();
  auto out = std::make_shared<OutputArgs>();
  add_input_args(*cmd, *in, /*several=*/true);
  cmd->add_option("--model", a->model,
                  "Model text, e.g. \"WN+RW+3*GM\" (values ignored unless --start), or @FILE")
      ->required();
  cmd->add_option("--method", a->method, "gmwm | mle | em")
      ->check(CLI::IsMember({"gmwm", "mle", "em"}))
      ->capture_default_str();
  add_gmwm_args(*cmd, a->g);
  cmd->add_option("--start", a->start, "Starting values: model text with values, or @FILE");
  cmd->add_option("--kalibr", a->kalibr,
                  "Write a Kalibr imu.yaml (needs gyro*/acc* columns and WN+RW in the model)")
      ->check(file_name());
  cmd->add_option("--rostopic", a->rostopic, "rostopic written into the Kalibr imu.yaml")
      ->capture_default_str();
  cmd->add_option("--model-out", a->model_out,
                  "Write the fitted model text (accepted by simulate --model @FILE)")
      ->check(file_name());
  add_report_option(*cmd, a->report);
  cmd->add_flag(
      "--strict", a->strict,
      "Grade the fits in the exit code: 0 only if every column is ok, 4 if a parameter "
      "is at a bound and the others' intervals are usable, 5 if intervals are not usable "
      "(not_positive_definite, weakly_identified, ...); the output is written in all three "
      "cases");
  cmd->add_flag("--pool", a->pool,
                "Several recordings of one sensor: one model for all of them (MGMWM; lengths may "
                "differ); --ci bootstrap resamples the recordings");
  cmd->add_flag("--stationarity-test", a->stationarity_test,
                "With --pool: test that the recordings are one process (parametric bootstrap of "
                "the pooled objective)");
  cmd->add_option("--stationarity-replicates", a->stationarity_replicates,
                  "B of --stationarity-test (10–100000)")
      ->check(integer_in(10, 100000))
      ->capture_default_str();
  add_output_args(*cmd, *out, "the fits");
  cmd->callback([in, a, out] {
    complete_inputs(*in);
    run(*in, *a, *out);
  });
}
