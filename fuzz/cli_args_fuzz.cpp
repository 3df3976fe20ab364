// libFuzzer target for the command line: the input is split at NUL bytes into argument words and
// run through the real parser and every verb's flag validation in validate-only mode (no file is
// read or written, no estimator runs). Whatever the words, the result is one of the documented
// exit codes and no exception escapes run_command_line.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "app.hpp"
#include "cli_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words = {"latent"};
  std::string cur;
  for (std::size_t i = 0; i < size && words.size() < 32; ++i) {
    if (data[i] == 0) {
      words.push_back(cur);
      cur.clear();
    } else {
      cur += static_cast<char>(data[i]);
    }
  }
  if (!cur.empty() && words.size() < 32) words.push_back(cur);
  std::vector<const char*> argv;
  for (const auto& w : words) argv.push_back(w.c_str());
  argv.push_back(nullptr);
  latent::cli::set_validate_only(true);
  const int rc = latent::cli::run_command_line(static_cast<int>(words.size()), argv.data());
  if (rc < 0 || rc > 3) __builtin_trap();
  return 0;
}
