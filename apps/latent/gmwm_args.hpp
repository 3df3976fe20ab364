#pragma once
// The GMWM flags that `fit` and `select` share (weights, intervals, robust WV, levels, seed, ...),
// with one help text each, and their translation into gmwm::Options.
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "latent/gmwm/fit.hpp"

namespace latent::cli {

struct GmwmArgs {
  std::string weights = "diagonal";
  std::string ci = "asymptotic";
  int bootstrap_replicates = 100;
  bool robust = false;
  double eff = 0.6;
  std::string levels;
  std::uint64_t seed = 1;
  bool imu_constraints = false;
  double confidence = 0.95;
  int threads = 0;
};

// Adds --weights, --ci, --bootstrap-replicates, --robust, --eff, --levels, --seed,
// --imu-constraints, --confidence and --threads.
void add_gmwm_args(CLI::App& cmd, GmwmArgs& a);
// Throws UsageError for a malformed --levels.
gmwm::Options gmwm_options(const GmwmArgs& a);
// The settings block of the JSON output.
nlohmann::json gmwm_settings_json(const GmwmArgs& a);

}  // namespace latent::cli
