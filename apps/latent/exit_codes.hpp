#pragma once
// Exit codes of the latent CLI (CONVENTIONS.md): 0 ok, 1 usage, 2 bad input, 3 estimation failed.
#include <stdexcept>
#include <string>

namespace latent::cli {

inline constexpr int exit_ok = 0;
inline constexpr int exit_usage = 1;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_estimation_failed = 3;

// Thrown by a subcommand when an estimator returned a failed status that the user must not miss.
class EstimationFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown for flag combinations CLI11 cannot express (exit 1).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace latent::cli
