// latent nav run --trajectory REF --imu imu.csv [--gnss gnss.csv] [--gyro-model M] [--accel-model
// M] -o est.csv [--errors err.csv]: strapdown INS, with GNSS the loosely coupled closed-loop EKF
// (docs/navigation.md "latent nav run").
#include <cmath>
#include <filesystem>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"
#include "latent/nav/ins_run.hpp"
#include "latent/nav/trajectory.hpp"
#include "model_arg.hpp"
#include "nav_common.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

struct NavRunArgs {
  std::string trajectory, imu, gnss, origin, gyro_model, accel_model, lever_arm, output, errors;
  std::string filter_model;
  double gnss_sigma_m = 0.02, gnss_velocity_sigma_m_s = 0.05;
  double model_rate_hz = 0.0;
};

void run(const NavRunArgs& a) {
  for (const auto& [flag, path] : {std::pair{"-o", a.output}, std::pair{"--errors", a.errors}})
    if (!path.empty() && path != "-" && std::filesystem::path(path).extension() != ".csv")
      throw UsageError(std::string(flag) + " " + path +
                       ": expected a file name ending in .csv, or -");
  const nav::TrajectoryReadOptions read = trajectory_read_options(a.origin);
  const Eigen::Vector3d lever = a.lever_arm.empty() ? Eigen::Vector3d::Zero()
                                                    : three_numbers("--lever-arm", a.lever_arm,
                                                                    "x,y,z [m] in the body frame");
  if (!a.filter_model.empty() && !(a.gyro_model.empty() && a.accel_model.empty()))
    throw UsageError(
        "--filter-model gives both sensors' filter models: not with "
        "--gyro-model/--accel-model");
  if (validate_only()) return;
  std::vector<std::string> inputs = {a.trajectory, a.imu};
  if (!a.filter_model.empty())
    for (const auto& f : sensor_model_files(a.filter_model)) inputs.push_back(f);
  if (!a.gnss.empty()) inputs.push_back(a.gnss);
  for (const auto* m : {&a.gyro_model, &a.accel_model})
    for (const auto& f : model_arg_files(*m)) inputs.push_back(f);
  check_output_paths({{"-o", a.output}, {"--errors", a.errors}}, inputs);
  require_input_file(a.trajectory, "--trajectory");
  require_input_file(a.imu, "--imu");
  if (!a.gnss.empty()) require_input_file(a.gnss, "--gnss");

  const nav::Trajectory tr = nav::read_trajectory(a.trajectory, read);
  const nav::ImuSamples imu = nav::read_imu(a.imu);
  const double imu_rate = imu.time_s.size() > 1 ? static_cast<double>(imu.time_s.size() - 1) /
                                                      (imu.time_s.back() - imu.time_s.front())
                                                : 1.0 / (imu.time_s.front() - tr.time_s.front());
  const double model_rate = a.model_rate_hz > 0 ? a.model_rate_hz : imu_rate;
  nav::InsRunOptions o;
  if (!a.filter_model.empty()) {
    const SensorModels m = sensor_models("--filter-model", a.filter_model, model_rate);
    o.filter.gyro_models = m.gyro;
    o.filter.accel_models = m.accel;
  } else {
    o.filter.gyro_models = axis_models("--gyro-model", a.gyro_model, model_rate);
    o.filter.accel_models = axis_models("--accel-model", a.accel_model, model_rate);
  }
  o.filter.lever_arm_b = lever;
  o.gnss_sigma_m = a.gnss_sigma_m;
  o.gnss_velocity_sigma_m_s = a.gnss_velocity_sigma_m_s;
  const std::vector<nav::GnssFix> gnss =
      a.gnss.empty() ? std::vector<nav::GnssFix>{}
                     : nav::read_gnss(a.gnss, tr.ned ? std::optional(tr.origin) : read.origin);
  // The initial state: the reference at its first epoch, velocity from its interpolant (as
  // `nav emulate` starts).
  const nav::TrajectoryInterpolant interp(tr);
  const nav::NavState start = initial_state(tr);
  const nav::InsRunResult r = nav::run_ins(start, imu, gnss, o);
  if (r.status != Status::ok) throw EstimationFailed(r.message);

  // Estimated trajectory in the input's columns and conventions.
  const std::size_t n = r.epochs.size();
  io::Table est;
  std::vector<double> t(n), c1(n), c2(n), c3(n), roll(n), pitch(n), yaw(n);
  for (std::size_t i = 0; i < n; ++i) {
    const nav::NavState& s = r.epochs[i].state;
    t[i] = s.time_s;
    if (tr.ned) {
      const Eigen::Vector3d x = nav::geodetic_to_ned(s.position, tr.origin);
      c1[i] = x.x();
      c2[i] = x.y();
      c3[i] = x.z();
    } else {
      c1[i] = s.position.lat_rad;
      c2[i] = s.position.lon_rad;
      c3[i] = s.position.h_m;
    }
    const nav::Euler e = nav::euler_from_C_nb(s.q_nb.toRotationMatrix());
    // Unwrapped like the input: continuous from the reference's first (unwrapped) angles.
    const double roll_prev = i > 0 ? roll[i - 1] : tr.attitude.front().roll_rad;
    const double yaw_prev = i > 0 ? yaw[i - 1] : tr.attitude.front().yaw_rad;
    roll[i] = roll_prev + nav::wrap_pi(e.roll_rad - roll_prev);
    pitch[i] = e.pitch_rad;
    yaw[i] = yaw_prev + nav::wrap_pi(e.yaw_rad - yaw_prev);
  }
  est.time.name = "t_s";
  est.time.values = t;
  est.add_column(tr.ned ? "x_N_m" : "lat_rad", std::move(c1));
  est.add_column(tr.ned ? "x_E_m" : "lon_rad", std::move(c2));
  est.add_column(tr.ned ? "x_D_m" : "alt_m", std::move(c3));
  est.add_column("roll_rad", std::move(roll));
  est.add_column("pitch_rad", std::move(pitch));
  est.add_column("yaw_rad", std::move(yaw));

  // Errors against the reference, with the filter's σ.
  io::Table err;
  double rms_h = 0, max_h = 0;
  std::size_t compared = 0;
  {
    const char* names[] = {"err_N",  "err_E",    "err_D",    "err_vN",  "err_vE",
                           "err_vD", "err_psiN", "err_psiE", "err_psiD"};
    const char* units[] = {"m", "m", "m", "m/s", "m/s", "m/s", "rad", "rad", "rad"};
    std::vector<std::vector<double>> e(9), sd(9);
    std::vector<double> te;
    for (std::size_t i = 0; i < n; ++i) {
      const nav::NavState& s = r.epochs[i].state;
      if (s.time_s > tr.time_s.back() + 1e-9) break;
      nav::NavState ref;
      ref.position = interp.position(s.time_s);
      ref.v_n = interp.velocity_n(s.time_s);
      ref.q_nb = nav::q_nb_from_euler(interp.attitude(s.time_s));
      const Eigen::Vector3d dr = nav::geodetic_to_ned(s.position, ref.position);
      const Eigen::Vector3d dv = s.v_n - ref.v_n;
      const Eigen::Vector3d psi = -nav::rotation_vector(s.q_nb * ref.q_nb.conjugate());
      te.push_back(s.time_s);
      for (int k = 0; k < 3; ++k) {
        e[static_cast<std::size_t>(k)].push_back(dr[k]);
        e[static_cast<std::size_t>(3 + k)].push_back(dv[k]);
        e[static_cast<std::size_t>(6 + k)].push_back(psi[k]);
      }
      for (int k = 0; k < 9; ++k) sd[static_cast<std::size_t>(k)].push_back(r.epochs[i].sigma[k]);
      const double h = dr.head<2>().norm();
      rms_h += h * h;
      max_h = std::max(max_h, h);
      ++compared;
    }
    rms_h = compared > 0 ? std::sqrt(rms_h / static_cast<double>(compared)) : 0.0;
    err.time.name = "t_s";
    err.time.unit = "s";
    err.time.values = te;
    for (int k = 0; k < 9; ++k)
      err.add_column(names[k], std::move(e[static_cast<std::size_t>(k)]), units[k]);
    for (int k = 0; k < 9; ++k)
      err.add_column(std::string("sigma_") + (names[k] + 4),
                     std::move(sd[static_cast<std::size_t>(k)]), units[k]);
  }
  io::write_csv(a.output, est, {.units = false});
  if (!a.errors.empty()) io::write_csv(a.errors, err);
  fmt::print(
      stderr,
      "latent: nav run: {} IMU samples, {} GNSS fixes ({} with velocity), {} sensor-error states, "
      "in {} s ({} epochs/s); horizontal error vs the reference: RMS {} m, max {} m → {}\n",
      imu.time_s.size(), r.gnss_used, r.velocity_used,
      nav::LooselyCoupledEkf(start, o.filter).state_dim() - nav::LooselyCoupledEkf::nav_states,
      num(r.seconds, 3), num(static_cast<double>(imu.time_s.size()) / r.seconds, 3), num(rms_h, 4),
      num(max_h, 4), a.output);
}

}  // namespace
}  // namespace latent::cli

void register_nav_run_command(CLI::App& nav) {
  using namespace latent::cli;
  auto* cmd = nav.add_subcommand(
      "run",
      "Strapdown INS over an IMU file; with --gnss the loosely coupled closed-loop error-state EKF "
      "(sensor-error states from --gyro-model/--accel-model)");
  auto a = std::make_shared<NavRunArgs>();
  cmd->add_option("--trajectory", a->trajectory,
                  "Reference trajectory (as for nav emulate): the initial state, and the truth for "
                  "--errors")
      ->required()
      ->check(file_name());
  cmd->add_option("--imu", a->imu,
                  "IMU CSV: time_s, gyro_x..z [rad/s], accel_x..z [m/s²] (nav emulate's output); "
                  "row i is the mean over (t_{i-1}, t_i]")
      ->required()
      ->check(file_name());
  cmd->add_option(
         "--gnss", a->gnss,
         "GNSS antenna positions: t_s, x_N_m, x_E_m, x_D_m (NED about the trajectory's "
         "origin) or t_s, lat_rad, lon_rad, alt_m, optionally with v_N_m_s, v_E_m_s, v_D_m_s; "
         "none = pure inertial navigation")
      ->check(file_name());
  cmd->add_option("--gnss-sigma", a->gnss_sigma_m, "1σ of each NED component of a fix [m]")
      ->check(positive_finite("m"))
      ->capture_default_str();
  cmd->add_option("--gnss-velocity-sigma", a->gnss_velocity_sigma_m_s,
                  "1σ of each NED component of a fix's velocity (v_N_m_s, v_E_m_s, v_D_m_s "
                  "columns of --gnss) [m/s]")
      ->check(positive_finite("m/s"))
      ->capture_default_str();
  cmd->add_option("--gyro-model", a->gyro_model,
                  "Gyro error model [rad/s], text or @FILE (fit --model-out): 1 model for the "
                  "three axes or 3 (x, y, z)");
  cmd->add_option("--accel-model", a->accel_model,
                  "Accelerometer error model [m/s²], as --gyro-model");
  cmd->add_option("--filter-model", a->filter_model,
                  "Both sensors' models: a model directory (latent imu -o DIR: gyro_models.txt, "
                  "accel_models.txt; its summary.json's rate) or GYRO_FILE,ACCEL_FILE");
  cmd->add_option("--model-rate", a->model_rate_hz,
                  "Rate [Hz] of the models' per-sample parameters; default the IMU rate")
      ->check(positive_finite("Hz"));
  cmd->add_option("--lever-arm", a->lever_arm, "IMU → antenna in the body frame: x,y,z [m]");
  cmd->add_option("--origin", a->origin,
                  "Origin of NED trajectory and GNSS files: lat,lon,h [deg,deg,m]; default the "
                  "course origin");
  cmd->add_option("-o,--output", a->output,
                  "Estimated trajectory CSV, in the input trajectory's columns and conventions")
      ->required()
      ->check(file_name());
  cmd->add_option("--errors", a->errors,
                  "Errors against the reference with the filter's 1σ per state (CSV with units)")
      ->check(file_name());
  cmd->callback([a] { run(*a); });
}
