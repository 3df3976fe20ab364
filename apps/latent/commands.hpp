#pragma once
// Subcommand registration: one file per subcommand (ARCHITECTURE.md "The CLI is a thin adapter").
// Each register_* adds its subcommand to `app` with a callback that runs it.
#include <CLI/CLI.hpp>

void register_info_command(CLI::App& app);
void register_allan_command(CLI::App& app);
void register_wv_command(CLI::App& app);
void register_simulate_command(CLI::App& app);
void register_fit_command(CLI::App& app);
void register_select_command(CLI::App& app);
void register_kf_command(CLI::App& app);
void register_imu_command(CLI::App& app);
void register_nav_command(CLI::App& app);
void register_report_command(CLI::App& app);
void register_regress_command(CLI::App& app);
// Subcommands of `latent nav` (registered by register_nav_command).
void register_nav_emulate_command(CLI::App& nav);
void register_nav_run_command(CLI::App& nav);
void register_nav_mc_command(CLI::App& nav);
void register_nav_tune_command(CLI::App& nav);
