#pragma once
// Exit codes of the latent CLI (CONVENTIONS.md): 0 ok, 1 usage, 2 bad input, 3 estimation failed;
// with `fit --strict` also 4 (a parameter at a bound, the others' intervals usable) and 5 (no
// usable intervals: not positive definite, weakly identified, ...), the output files being written.
#include <stdexcept>
#include <string>

namespace latent::cli {

inline constexpr int exit_ok = 0;
inline constexpr int exit_usage = 1;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_estimation_failed = 3;
inline constexpr int exit_strict_at_bound = 4;
inline constexpr int exit_strict_no_intervals = 5;

// Thrown by a subcommand when an estimator returned a failed status that the user must not miss.
class EstimationFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown after a complete run whose fits `--strict` does not accept: exit code 4 or 5.
class StrictGrade : public std::runtime_error {
 public:
  StrictGrade(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// Thrown for flag combinations CLI11 cannot express (exit 1).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace latent::cli
