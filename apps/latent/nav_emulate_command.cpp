// latent nav emulate --trajectory FILE [--origin lat,lon,h] [--imu-rate HZ] -o imu.csv: exact
// noise-free IMU signals along a reference trajectory (docs/navigation.md).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/io/csv.hpp"
#include "latent/nav/emulate.hpp"
#include "nav_common.hpp"
#include "text_table.hpp"

namespace latent::cli {
namespace {

struct NavEmulateArgs {
  std::string trajectory;
  std::string origin;  // "lat,lon,h" in degrees, degrees, metres; empty = the course origin
  double imu_rate_hz = 0.0;
  std::string output;
};

constexpr double deg = std::numbers::pi / 180.0;

void run(const NavEmulateArgs& a) {
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (a.output != "-" && ext != ".csv")
    throw UsageError("-o " + a.output + ": expected a file name ending in .csv, or -");
  const nav::TrajectoryReadOptions read = trajectory_read_options(a.origin);
  if (validate_only()) return;
  check_output_paths({{"-o", a.output}}, {a.trajectory});
  require_input_file(a.trajectory, "--trajectory");

  const auto t0 = std::chrono::steady_clock::now();
  const nav::Trajectory tr = nav::read_trajectory(a.trajectory, read);
  const nav::EmulateResult imu = nav::emulate(tr, {.imu_rate_hz = a.imu_rate_hz});
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::size_t n = imu.samples();
  io::Table table;
  table.time.name = "time_s";
  table.time.unit = "s";
  table.time.values.assign(imu.time_s.begin() + 1, imu.time_s.end());
  const char* axes[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    std::vector<double> g(n);
    for (std::size_t i = 0; i < n; ++i) g[i] = imu.gyro_rad_s[i + 1][c];
    table.add_column(fmt::format("gyro_{}", axes[c]), std::move(g), "rad/s");
  }
  for (int c = 0; c < 3; ++c) {
    std::vector<double> f(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = imu.accel_m_s2[i + 1][c];
    table.add_column(fmt::format("accel_{}", axes[c]), std::move(f), "m/s²");
  }
  io::write_csv(a.output, table);
  const double span = imu.time_s.back() - imu.time_s.front();
  fmt::print(
      stderr,
      "latent: emulated {} IMU samples ({} Hz mean rate) over {} s of {} ({}) in {} s → {}\n", n,
      num(static_cast<double>(n) / span, 6), num(span, 6), a.trajectory,
      tr.ned ? fmt::format("NED about {}°, {}°, {} m", num(tr.origin.lat_rad / deg, 10),
                           num(tr.origin.lon_rad / deg, 10), num(tr.origin.h_m, 10))
             : std::string("ellipsoidal"),
      num(secs, 3), a.output);
}

}  // namespace
}  // namespace latent::cli

void register_nav_emulate_command(CLI::App& nav) {
  using namespace latent::cli;
  auto* cmd = nav.add_subcommand(
      "emulate",
      "Exact noise-free IMU signals (ω_ib^b, f^b) along a reference trajectory on WGS-84 "
      "(Earth rotation, transport rate, normal gravity) into a CSV");
  auto a = std::make_shared<NavEmulateArgs>();
  cmd->add_option("--trajectory", a->trajectory,
                  "Trajectory CSV: t_s, x_N_m, x_E_m, x_D_m (NED) or t_s, lat_rad, lon_rad, alt_m "
                  "(ellipsoidal), then roll_rad, pitch_rad, yaw_rad (Euler ZYX)")
      ->required()
      ->check(file_name());
  cmd->add_option("--origin", a->origin,
                  "Origin of a NED trajectory: lat,lon,h [deg,deg,m]; default the course "
                  "trajectories' 46.56906655,6.54108161,517.891");
  cmd->add_option("--imu-rate", a->imu_rate_hz,
                  "IMU output rate [Hz]; default one sample per trajectory interval")
      ->check(positive_finite("Hz"));
  cmd->add_option("-o,--output", a->output,
                  "Output CSV (time_s [s], gyro_x..z [rad/s], accel_x..z [m/s²]; row i is the "
                  "mean over (t_{i-1}, t_i]), written atomically; - for standard output")
      ->required()
      ->check(file_name());
  cmd->callback([a] { run(*a); });
}
