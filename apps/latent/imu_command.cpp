// latent imu FILE -o DIR: the whole calibration of a static IMU recording in one command — per
// axis the Allan deviation, IEEE 952 read-offs and Allan-slope estimates, model selection among
// the sub-models of a maximal model and the selected fit with intervals; one datasheet table for
// all axes; into DIR: summary.json, summary.csv, Kalibr imu.yaml, one model file per axis and the
// per-sensor model files the navigation verbs read.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "gmwm_args.hpp"
#include "imu_output.hpp"
#include "latent/calibrate/imu_calibration.hpp"
#include "latent/core/error.hpp"
#include "model_arg.hpp"
#include "progress_line.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

namespace fs = std::filesystem;
using calibrate::Sensor;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

calibrate::ImuColumnOptions column_options(const ImuArgs& a) {
  calibrate::ImuColumnOptions o;
  if (!a.gyro_columns.empty()) o.gyro_columns = split_list(a.gyro_columns);
  if (!a.accel_columns.empty()) o.accel_columns = split_list(a.accel_columns);
  for (const auto* cols : {&o.gyro_columns, &o.accel_columns})
    if (cols->size() > 3)  // a usage error here (exit 1); the library's check is exit 2
      throw UsageError(fmt::format("{} {}: {} columns, expected at most three (x, y, z)",
                                   cols == &o.gyro_columns ? "--gyro-columns" : "--accel-columns",
                                   cols == &o.gyro_columns ? a.gyro_columns : a.accel_columns,
                                   cols->size()));
  o.gyro_unit = a.gyro_unit;
  o.accel_unit = a.accel_unit;
  return o;
}

void run(InputArgs in, ImuArgs a) {
  if (a.json && a.csv) throw UsageError("--json and --csv exclude each other");
  if (a.out_dir == "-") throw UsageError("-o -: expected a directory for the calibration files");
  check_report_arg(a.report);
  gmwm::SelectOptions so;
  so.fit = gmwm_options(a.g);  // --levels (exit 1)
  so.criterion = a.criterion == "wvic" ? gmwm::Criterion::wvic : gmwm::Criterion::smallest_adequate;
  std::vector<std::string> inputs = {in.path};
  for (const auto& f : model_arg_files(a.model)) inputs.push_back(f);
  if (validate_only()) return;
  if (!a.out_dir.empty() && fs::exists(a.out_dir) && !fs::is_directory(a.out_dir))
    throw InvalidArgument("-o " + a.out_dir + ": exists and is not a directory");
  // Every output against every input: the directory's files only when it exists (one created on
  // success holds no input); the model files are known once the columns are.
  const bool dir_exists = !a.out_dir.empty() && fs::exists(a.out_dir);
  auto check_outputs = [&](const std::vector<calibrate::AxisInput>& axes) {
    auto outputs = dir_exists ? output_plan(a, axes).outputs : Plan{}.outputs;
    outputs.emplace_back("--report", a.report);
    check_output_paths(outputs, inputs);
  };
  check_outputs({});
  if (a.model.empty() || a.model[0] != '@')
    (void)gmwm::sub_models(parse_model_text(a.model));  // exit 2 before reading the file

  const auto t0 = std::chrono::steady_clock::now();
  in.columns = a.gyro_columns.empty() && a.accel_columns.empty()
                   ? in.columns
                   : a.gyro_columns +
                         (a.gyro_columns.empty() || a.accel_columns.empty() ? "" : ",") +
                         a.accel_columns;
  const io::SeriesFile file = load_input(in);
  if (file.bag && !a.rostopic_given) a.rostopic = file.bag->topic;  // Kalibr's imu.yaml
  std::vector<std::string> names;
  for (const auto& s : file.series) names.push_back(s.name);
  const calibrate::ImuColumnOptions co = column_options(a);
  std::vector<calibrate::ImuAxis> axes;
  try {
    axes = calibrate::choose_imu_axes(names, co);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(in.path + ": " + e.what());
  }
  calibrate::ImuCalibrationOptions opt;
  opt.select = so;
  std::vector<calibrate::AxisInput> inputs_si;
  for (const auto& ax : axes) {
    inputs_si.push_back(calibrate::si_axis_input(file.series[ax.column], ax, co, in.path));
    opt.maximal_per_axis.push_back(parse_model_arg(a.model, inputs_si.back().series.name));
  }
  check_outputs(inputs_si);
  const double read_s = seconds_since(t0);

  ProgressLine progress(a.quiet);
  const std::size_t n_axes = inputs_si.size();
  std::vector<std::size_t> candidates;  // per axis, for the progress line's counts
  if (progress.active()) {
    for (const auto& m : opt.maximal_per_axis) candidates.push_back(gmwm::sub_models(m).size());
    opt.progress = [&](std::string_view stage, std::size_t axis, double f) {
      const double per_axis = stage == "allan" ? 0.05 * f : 0.05 + 0.95 * f;
      const auto& name = inputs_si[axis].series.name;
      const std::size_t total = stage == "allan" ? 1 : candidates[axis];
      progress.update(fmt::format("imu {}/{} {}: {}", axis + 1, n_axes, name,
                                  stage == "allan" ? "allan" : "select"),
                      static_cast<std::size_t>(f * static_cast<double>(total) + 0.5), total,
                      (static_cast<double>(axis) + per_axis) / static_cast<double>(n_axes));
    };
  }
  const auto t1 = std::chrono::steady_clock::now();
  calibrate::ImuCalibration cal = calibrate::calibrate_imu(inputs_si, opt);
  const double estimate_s = seconds_since(t1);
  progress.clear();

  const ImuResult result = make_result(a, in.path, inputs_si, cal, read_s, estimate_s);
  std::string failure;
  for (const auto& ax : cal.axes)
    if (failure.empty() && (ax.selection.fit.status == Status::not_converged ||
                            ax.selection.fit.status == Status::numerical_failure))
      failure = "column '" + ax.column + "': the selected model's fit: " + ax.selection.fit.message;
  const auto t2 = std::chrono::steady_clock::now();
  if (failure.empty()) {
    write_files(a.out_dir, result);
    if (!a.report.empty()) write_output(a.report, result.report_html);
  }
  const double write_s = seconds_since(t2);
  print_result(a, result);
  for (const auto& w : cal.warnings) fmt::print(stderr, "latent: warning: {}\n", w);
  fmt::print(stderr,
             "latent: calibrated {} ax{}s of {} ({} samples at {} Hz): read {} s, Allan + "
             "selection {} s, write {} s, total {} s{}\n",
             cal.axes.size(), cal.axes.size() == 1 ? "i" : "e", in.path, file.series.front().size(),
             num(file.series.front().rate_hz, 8), num(read_s, 3), num(estimate_s, 3),
             num(write_s, 3), num(seconds_since(t0), 3),
             a.out_dir.empty() || !failure.empty()
                 ? ""
                 : " → " + a.out_dir + "; open " + (fs::path(a.out_dir) / "report.html").string());
  if (!failure.empty()) throw EstimationFailed(failure);
}

}  // namespace
}  // namespace latent::cli

void register_imu_command(CLI::App& app) {
  using namespace latent::cli;
  auto* cmd = app.add_subcommand(
      "imu",
      "Calibrate a static IMU recording: Allan deviation, model selection and fit per axis, "
      "datasheet table, Kalibr imu.yaml and model files");
  auto in = std::make_shared<InputArgs>();
  auto a = std::make_shared<ImuArgs>();
  add_input_args(*cmd, *in);
  cmd->add_option("--gyro-columns", a->gyro_columns,
                  "Gyro columns x,y,z (default: detected by name: gyro_x, gx, wx, omega_x, ...)");
  cmd->add_option(
      "--accel-columns", a->accel_columns,
      "Accelerometer columns x,y,z (default: detected by name: acc_x, accel_x, ax, ...)");
  cmd->add_option("--gyro-unit", a->gyro_unit,
                  "Unit of the gyro samples: rad/s, mrad/s, deg/s, deg/h, rad/h, rpm (default: "
                  "the header's)");
  cmd->add_option("--accel-unit", a->accel_unit,
                  "Unit of the accelerometer samples: m/s^2, g, mg, ug, mm/s^2, Gal, ft/s^2 "
                  "(default: the header's)");
  cmd->add_option("--model", a->model,
                  "Maximal model for every axis (or @FILE, one line per column), e.g. "
                  "\"WN+RW+2*GM\"")
      ->capture_default_str();
  cmd->add_option("--criterion", a->criterion,
                  "wvic (smallest WVIC) | smallest-adequate (fewest parameters with J-test "
                  "p-value > 1 − confidence)")
      ->check(CLI::IsMember({"wvic", "smallest-adequate"}))
      ->capture_default_str();
  add_gmwm_args(*cmd, a->g);
  auto* rostopic = cmd->add_option("--rostopic", a->rostopic,
                                   "rostopic written into the Kalibr imu.yaml (default for a bag: "
                                   "the topic read)")
                       ->capture_default_str();
  cmd->add_option("-o,--output", a->out_dir,
                  "Directory for summary.json, summary.csv, imu.yaml and the model files "
                  "(created if missing; files written only on success)")
      ->check(file_name());
  add_report_option(*cmd, a->report);
  cmd->add_flag("--json", a->json, "Print summary.json on stdout instead of the table");
  cmd->add_flag("--csv", a->csv, "Print summary.csv (the datasheet table) on stdout");
  cmd->add_flag("-q,--quiet", a->quiet, "No table and no progress line on the terminal");
  cmd->callback([in, a, rostopic] {
    a->rostopic_given = rostopic->count() > 0;
    run(*in, *a);
  });
}
