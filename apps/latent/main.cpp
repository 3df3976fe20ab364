// latent command-line tool: one file per subcommand (ARCHITECTURE.md), this one dispatches.
#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"latent: modelling and estimation in linear dynamic systems"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
