#include "app.hpp"

#include <cstdio>
#include <exception>
#include <new>

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"

namespace latent::cli {

int run_command_line(int argc, const char* const* argv) {
  CLI::App app{
      "latent: characterise, model and estimate latent error processes of sensors\n"
      "(Allan and wavelet variance, GMWM, Kalman filtering)\n"
      "Recordings: CSV/TSV (.gz), NumPy .npy, raw .f32/.f64, ROS 1 .bag and ROS 2 .db3 bags\n"
      "(--topic NAME; default: the only sensor_msgs/Imu topic), see docs/data.md.\n"
      "Exit codes: 0 ok, 1 usage (flags), 2 bad input (files, their content, model text),\n"
      "3 estimation failed. An output file is written only when the exit code is 0."};
  app.set_version_flag("--version", "latent 0.1.0");
  app.require_subcommand(1, 1);
  register_info_command(app);
  register_allan_command(app);
  register_wv_command(app);
  register_simulate_command(app);
  register_fit_command(app);
  register_select_command(app);
  register_imu_command(app);
  register_kf_command(app);
  register_nav_command(app);
  register_report_command(app);
  register_regress_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e) == 0 ? exit_ok : exit_usage;
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e) == 0 ? exit_ok : exit_usage;
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e) == 0 ? exit_ok : exit_usage;
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "latent: error: {} (see 'latent --help')\n", e.what());
    return exit_usage;
  } catch (const UsageError& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_usage;
  } catch (const latent::InvalidArgument& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_bad_input;
  } catch (const latent::IoError& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_bad_input;
  } catch (const StrictGrade& e) {
    fmt::print(stderr, "latent: strict: {}\n", e.what());
    return e.code();
  } catch (const EstimationFailed& e) {
    fmt::print(stderr, "latent: estimation failed: {}\n", e.what());
    return exit_estimation_failed;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "latent: error: out of memory\n");
    return exit_estimation_failed;
  } catch (const std::exception& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_estimation_failed;
  }
  return exit_ok;
}

}  // namespace latent::cli
