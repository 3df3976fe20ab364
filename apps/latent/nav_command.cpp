// latent nav …: the navigation verbs (issue 13), a subcommand group so that `nav run` and
// `nav mc` join `nav emulate` under one name.
#include "commands.hpp"

void register_nav_command(CLI::App& app) {
  auto* nav = app.add_subcommand(
      "nav",
      "Navigation: IMU emulation along a reference trajectory, INS and INS/GNSS runs, Monte Carlo");
  nav->require_subcommand(1, 1);
  register_nav_emulate_command(*nav);
  register_nav_run_command(*nav);
  register_nav_mc_command(*nav);
  register_nav_tune_command(*nav);
}
