// latent nav tune --trajectory REF --imu imu.csv --gnss gnss.csv --start calib/ -o tuned/: KF
// self-tuning (docs/navigation.md "nav tune"): a WN+GM model per sensor, started from the Allan
// read-offs of a `latent imu` directory (or given), adjusted to maximise the navigation EKF's
// innovation likelihood on the training run; writes a model directory for nav run / nav mc.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/nav/trajectory.hpp"
#include "latent/nav/tune.hpp"
#include "model_arg.hpp"
#include "nav_common.hpp"
#include "progress_line.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

namespace fs = std::filesystem;

struct NavTuneArgs {
  std::string trajectory, imu, gnss, origin, start, gyro_start, accel_start, lever_arm, output;
  std::string initial_sigma = "0.1,0.05,0.1";
  double gnss_sigma_m = 0.02, model_rate_hz = 0.0;
  int max_iterations = 60;
  bool quiet = false, json = false;
};

// A WN+GM start for one sensor from a `latent imu` summary's read-offs, shared by its axes: WN
// σ² = N²f from the mean N²; GM with T_c = τ_B / 1.89 and σ_gm = B·0.664/0.618 (a first-order GM's
// Allan deviation peaks near 0.618 σ_gm at τ ≈ 1.89 T_c; a rough start, the likelihood does the
// rest).
process::Model start_from_readoffs(const nlohmann::json& summary, const std::string& sensor,
                                   double rate_hz) {
  double n2 = 0, b = 0, tau = 0;
  int axes = 0;
  for (const auto& ax : summary.value("axes", nlohmann::json::array())) {
    if (ax.value("sensor", "") != sensor) continue;
    double N = NAN, B = NAN, t = NAN;
    for (const auto& r : ax.value("readoffs", nlohmann::json::array())) {
      if (r.value("symbol", "") == "N") N = r.value("value", NAN);
      if (r.value("symbol", "") == "B") B = r.value("value", NAN), t = r.value("tau_s", NAN);
    }
    if (!(N > 0) || !(B > 0) || !(t > 0)) continue;
    n2 += N * N;
    b += B;
    tau += t;
    ++axes;
  }
  if (axes == 0) return {};
  n2 /= axes;
  b /= axes;
  tau /= axes;
  const double beta = 1.89 / tau, s_gm = b * 0.664 / 0.618;
  process::Model m = process::Model::parse(fmt::format(
      "WN(sigma2={:.17g})+GM(beta={:.17g},sigma2_gm={:.17g})", n2 * rate_hz, beta, s_gm * s_gm));
  m.set_rate_hz(rate_hz);
  return m;
}

nlohmann::json read_summary(const std::string& dir) {
  const fs::path p = fs::path(dir) / "summary.json";
  require_input_file(p.string(), "--start");
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("command", "") != "imu")
    throw InvalidArgument("--start " + dir + ": " + p.string() +
                          " is not a latent imu summary (expected the directory of latent imu -o)");
  return j;
}

void run(const NavTuneArgs& a) {
  if (a.output == "-") throw UsageError("-o -: expected a directory for the tuned model files");
  if (a.start.empty() && a.gyro_start.empty() && a.accel_start.empty())
    throw UsageError(
        "give the start: --start DIR (a latent imu directory: WN+GM from its Allan "
        "read-offs) or --gyro-start/--accel-start MODEL");
  if (!a.start.empty() && !(a.gyro_start.empty() && a.accel_start.empty()))
    throw UsageError(
        "--start takes both sensors' start from the read-offs: not with "
        "--gyro-start/--accel-start");
  const nav::TrajectoryReadOptions read = trajectory_read_options(a.origin);
  nav::TuneOptions o;
  set_initial_sigma(o.run.filter, a.initial_sigma);
  if (!a.lever_arm.empty())
    o.run.filter.lever_arm_b =
        three_numbers("--lever-arm", a.lever_arm, "x,y,z [m] in the body frame");
  o.run.gnss_sigma_m = a.gnss_sigma_m;
  o.max_iterations = a.max_iterations;
  if (validate_only()) return;
  std::vector<std::string> inputs = {a.trajectory, a.imu, a.gnss};
  for (const auto* m : {&a.gyro_start, &a.accel_start})
    for (const auto& f : model_arg_files(*m)) inputs.push_back(f);
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::equivalent(a.output, in, ec))
      throw InvalidArgument("-o " + a.output + " is the input file " + in);
  }
  if (fs::exists(a.output) && !fs::is_directory(a.output))
    throw InvalidArgument("-o " + a.output + ": exists and is not a directory");
  require_input_file(a.trajectory, "--trajectory");
  require_input_file(a.imu, "--imu");
  require_input_file(a.gnss, "--gnss");

  const nav::Trajectory tr = nav::read_trajectory(a.trajectory, read);
  const nav::ImuSamples imu = nav::read_imu(a.imu);
  const std::vector<nav::GnssFix> gnss =
      nav::read_gnss(a.gnss, tr.ned ? std::optional(tr.origin) : read.origin);
  const double imu_rate = imu.time_s.size() > 1 ? static_cast<double>(imu.time_s.size() - 1) /
                                                      (imu.time_s.back() - imu.time_s.front())
                                                : 1.0 / (imu.time_s.front() - tr.time_s.front());
  double rate = a.model_rate_hz > 0 ? a.model_rate_hz : imu_rate;
  if (!a.start.empty()) {
    const nlohmann::json summary = read_summary(a.start);
    if (summary.contains("rate_hz") && summary["rate_hz"].is_number())
      rate = summary["rate_hz"].get<double>();
    o.gyro_start = start_from_readoffs(summary, "gyro", rate);
    o.accel_start = start_from_readoffs(summary, "accel", rate);
    if (o.gyro_start.size() == 0 && o.accel_start.size() == 0)
      throw InvalidArgument("--start " + a.start +
                            ": no axis has the N and B read-offs a WN+GM start needs");
  } else {
    for (const auto& [flag, text, model] :
         {std::tuple{"--gyro-start", &a.gyro_start, &o.gyro_start},
          std::tuple{"--accel-start", &a.accel_start, &o.accel_start}}) {
      if (text->empty()) continue;
      const auto m = axis_models(flag, *text, rate);
      for (std::size_t k = 1; k < m.size(); ++k)
        if (m[k].to_string() != m[0].to_string())
          throw InvalidArgument(std::string(flag) + " '" + *text +
                                "': three different models; nav tune tunes one model per sensor, "
                                "shared by its axes");
      *model = m[0];
    }
  }
  // The initial state: the reference at its first epoch (as nav run starts).
  const nav::NavState start = initial_state(tr);

  ProgressLine progress(a.quiet);
  // At most max_iterations BFGS steps of a central gradient (2p runs) and a few line-search runs.
  const std::size_t p = (o.gyro_start.size() ? o.gyro_start.parameter_count() : 0) +
                        (o.accel_start.size() ? o.accel_start.parameter_count() : 0);
  const std::size_t most = static_cast<std::size_t>(a.max_iterations) * (2 * p + 4) + 1;
  if (progress.active())
    o.progress = [&](int evaluations, double loglik) {
      progress.update(fmt::format("nav tune (log-likelihood {:.6g}): filter runs, at most", loglik),
                      static_cast<std::size_t>(evaluations), most);
    };
  const nav::TuneResult r = nav::tune(start, imu, gnss, o);
  progress.clear();
  if (r.status != Status::ok)
    throw EstimationFailed(
        fmt::format("nav tune: not converged after {} iterations ({}); give "
                    "--max-iterations or another start",
                    r.iterations, r.message));

  nlohmann::json j;
  j["command"] = "nav tune";
  j["rate_hz"] = rate;
  j["trajectory"] = a.trajectory;
  j["imu"] = a.imu;
  j["gnss"] = a.gnss;
  j["gnss_used"] = r.gnss_used;
  j["start"] = {{"gyro", o.gyro_start.size() ? o.gyro_start.to_string() : ""},
                {"accel", o.accel_start.size() ? o.accel_start.to_string() : ""}};
  j["tuned"] = {{"gyro", r.gyro.size() ? r.gyro.to_string() : ""},
                {"accel", r.accel.size() ? r.accel.to_string() : ""}};
  j["loglik_start"] = r.loglik_start;
  j["loglik"] = r.loglik;
  j["iterations"] = r.iterations;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& [sensor, model] : {std::pair{"gyro", &r.gyro}, std::pair{"accel", &r.accel}}) {
    if (model->size() == 0) continue;
    std::string text = fmt::format(
        "# {} axes x, y, z at {} Hz, tuned by latent nav tune on {} (log-likelihood {} → {})\n",
        sensor, num(rate, 8), a.imu, num(r.loglik_start, 8), num(r.loglik, 8));
    for (const char axis : {'x', 'y', 'z'})
      text += fmt::format("{}_{}: {}\n", sensor, axis, model->to_string());
    files.emplace_back(std::string(sensor) + "_models.txt", text);
  }
  files.emplace_back("summary.json", j.dump(2) + "\n");
  write_directory(a.output, files);
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
  } else if (!a.quiet) {
    TextTable t({"sensor", "start", "tuned"});
    if (r.gyro.size()) t.add_row({"gyro", o.gyro_start.to_string(), r.gyro.to_string()});
    if (r.accel.size()) t.add_row({"accel", o.accel_start.to_string(), r.accel.to_string()});
    fmt::print("nav tune on {} ({} GNSS fixes): log-likelihood {} → {}\n", a.imu, r.gnss_used,
               num(r.loglik_start, 8), num(r.loglik, 8));
    t.print();
  }
  fmt::print(stderr,
             "latent: nav tune: {} iterations, {} filter runs over the training data, {} s → {}\n",
             r.iterations, r.evaluations, num(r.seconds, 3), a.output);
}

}  // namespace
}  // namespace latent::cli

void register_nav_tune_command(CLI::App& nav) {
  using namespace latent::cli;
  auto* cmd = nav.add_subcommand(
      "tune",
      "KF self-tuning: a WN+GM model per sensor, from the Allan read-offs of a latent imu "
      "directory, adjusted to maximise the EKF's innovation likelihood on a training run");
  auto a = std::make_shared<NavTuneArgs>();
  cmd->add_option("--trajectory", a->trajectory,
                  "Reference trajectory of the training run (its first epoch starts the filter)")
      ->required()
      ->check(file_name());
  cmd->add_option("--imu", a->imu, "IMU samples of the training run (as nav run takes them)")
      ->required()
      ->check(file_name());
  cmd->add_option("--gnss", a->gnss, "GNSS antenna positions of the training run")
      ->required()
      ->check(file_name());
  cmd->add_option("--start", a->start,
                  "A latent imu directory: WN+GM starts per sensor from its Allan read-offs");
  cmd->add_option("--gyro-start", a->gyro_start,
                  "Gyro start model [rad/s], text or @FILE (one model for the three axes)");
  cmd->add_option("--accel-start", a->accel_start, "Accelerometer start model [m/s²]");
  cmd->add_option("--model-rate", a->model_rate_hz,
                  "Rate [Hz] of the start models' per-sample parameters; default the IMU rate")
      ->check(positive_finite("Hz"));
  cmd->add_option("--gnss-sigma", a->gnss_sigma_m, "1σ of each NED component of a fix [m]")
      ->check(positive_finite("m"))
      ->capture_default_str();
  cmd->add_option("--lever-arm", a->lever_arm, "IMU → antenna in the body frame: x,y,z [m]");
  cmd->add_option("--initial-sigma", a->initial_sigma,
                  "Initial 1σ of the filter: position,velocity,attitude [m,m/s,deg]")
      ->capture_default_str();
  cmd->add_option("--origin", a->origin, "Origin of NED files: lat,lon,h [deg,deg,m]");
  cmd->add_option("--max-iterations", a->max_iterations, "BFGS iterations")
      ->check(integer_in(1, 10000))
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output,
                  "Directory for gyro_models.txt, accel_models.txt, summary.json (a model "
                  "directory for nav run --filter-model and nav mc --compare)")
      ->required()
      ->check(file_name());
  cmd->add_flag("--json", a->json, "Print the summary as JSON");
  cmd->add_flag("-q,--quiet", a->quiet, "No table on the terminal");
  cmd->callback([a] { run(*a); });
}
