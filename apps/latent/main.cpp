// latent command-line tool. The command line itself is app.cpp (shared with the fuzzer); main only
// sets up the process: temporaries removed on SIGINT/SIGTERM/SIGHUP/SIGQUIT, and write errors on a
// closed pipe (EPIPE) or past a file-size limit (EFBIG) reported as errors instead of killing us.
#include <csignal>

#include "app.hpp"
#include "latent/io/atomic_file.hpp"

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
  latent::io::install_interrupt_cleanup();
  return latent::cli::run_command_line(argc, argv);
}
