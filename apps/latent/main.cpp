// latent command-line tool: parses the subcommand and maps errors to exit codes.
#include <cstdio>
#include <exception>

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "latent/core/error.hpp"

int main(int argc, char** argv) {
  using namespace latent::cli;
  CLI::App app{
      "latent: characterise, model and estimate latent error processes of sensors\n"
      "(Allan and wavelet variance, GMWM, Kalman filtering)"};
  app.set_version_flag("--version", "latent 0.1.0");
  app.require_subcommand(1, 1);
  register_info_command(app);
  register_allan_command(app);
  register_wv_command(app);
  register_simulate_command(app);
  register_fit_command(app);
  register_kf_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? exit_ok : exit_usage;
  } catch (const UsageError& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_usage;
  } catch (const latent::InvalidArgument& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_bad_input;
  } catch (const latent::IoError& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_bad_input;
  } catch (const EstimationFailed& e) {
    fmt::print(stderr, "latent: estimation failed: {}\n", e.what());
    return exit_estimation_failed;
  } catch (const std::exception& e) {
    fmt::print(stderr, "latent: error: {}\n", e.what());
    return exit_estimation_failed;
  }
  return exit_ok;
}
