#pragma once
// The latent command line as a function, shared by main() and the command-line fuzzer.
namespace latent::cli {

// Parses argv, runs the subcommand, prints errors as "latent: error: …" on stderr and returns the
// exit code of the README contract: 0 ok, 1 usage, 2 bad input, 3 estimation failed.
int run_command_line(int argc, const char* const* argv);

}  // namespace latent::cli
