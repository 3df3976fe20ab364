#include "gmwm_args.hpp"

#include <exception>

#include "cli_common.hpp"
#include "exit_codes.hpp"

namespace latent::cli {

gmwm::Options gmwm_options(const GmwmArgs& a) {
  gmwm::Options o;
  if (a.weights == "diagonal")
    o.weights = gmwm::Weights::diagonal;
  else if (a.weights == "diagonal-ci-width")
    o.weights = gmwm::Weights::diagonal_ci_width;
  else if (a.weights == "diagonal-eta3")
    o.weights = gmwm::Weights::diagonal_eta3;
  else if (a.weights == "optimal")
    o.weights = gmwm::Weights::optimal;
  else if (a.weights == "bootstrap")
    o.weights = gmwm::Weights::bootstrap;
  else if (a.weights == "identity")
    o.weights = gmwm::Weights::identity;
  if (a.ci == "asymptotic")
    o.ci = gmwm::Intervals::asymptotic;
  else if (a.ci == "bootstrap")
    o.ci = gmwm::Intervals::bootstrap;
  else
    o.ci = gmwm::Intervals::none;
  o.bootstrap_replicates = a.bootstrap_replicates;
  o.alpha = 1.0 - a.confidence;
  o.robust = a.robust;
  o.efficiency = a.eff;
  o.seed = a.seed;
  o.imu_constraints = a.imu_constraints;
  o.threads = a.threads;
  if (!a.levels.empty()) {
    // "A-B" (1-based, inclusive) or "B" (levels 1..B).
    int lo = 1, hi = 0;
    const auto dash = a.levels.find('-');
    try {
      if (dash == std::string::npos) {
        hi = std::stoi(a.levels);
      } else {
        lo = std::stoi(a.levels.substr(0, dash));
        hi = std::stoi(a.levels.substr(dash + 1));
      }
    } catch (const std::exception&) {
      lo = hi = 0;
    }
    if (lo < 1 || hi < lo)
      throw UsageError("--levels " + a.levels + ": expected B or A-B with 1 ≤ A ≤ B (1-based)");
    o.first_level = lo;
    o.last_level = hi;
  }
  return o;
}

void add_gmwm_args(CLI::App& cmd, GmwmArgs& a) {
  cmd.add_option("--weights", a.weights,
                 "GMWM weighting Ω: diagonal (two-step, diag of the analytic V) | optimal "
                 "(two-step, full V) | bootstrap (two-step, simulated V) | diagonal-ci-width "
                 "(one-step, diag 1/(ci_high − ci_low)² of the WV's intervals: the R package "
                 "simts' Ω, tested against its output) | diagonal-eta3 (one-step, diag "
                 "η/(2ν̂²)) | identity")
      ->check(CLI::IsMember(
          {"diagonal", "diagonal-ci-width", "diagonal-eta3", "optimal", "bootstrap", "identity"}))
      ->capture_default_str();
  cmd.add_option("--ci", a.ci, "Intervals: asymptotic | bootstrap | none")
      ->check(CLI::IsMember({"asymptotic", "bootstrap", "none"}))
      ->capture_default_str();
  cmd.add_option("--bootstrap-replicates", a.bootstrap_replicates,
                 "B for bootstrap weights/intervals (10–100000)")
      ->check(integer_in(10, 100000))
      ->capture_default_str();
  cmd.add_flag("--robust", a.robust, "Robust GMWM (biweight wavelet variance)");
  add_efficiency_option(cmd, a.eff);
  cmd.add_option("--levels", a.levels, "Fit WV levels B or A-B only (1-based)");
  cmd.add_option("--seed", a.seed, "Seed of every random stream (bootstrap), 0 … 2^64−1")
      ->check(uint64_text())
      ->capture_default_str();
  cmd.add_flag("--imu-constraints", a.imu_constraints, "AR1/MA1 coefficients in (0, 1)");
  add_confidence_option(cmd, a.confidence);
  cmd.add_option("--threads", a.threads, "OpenMP threads (0 = all, ≤ 1024)")
      ->check(integer_in(0, 1024));
}

nlohmann::json gmwm_settings_json(const GmwmArgs& a) {
  return {{"weights", a.weights},
          {"ci", a.ci},
          {"bootstrap_replicates", a.bootstrap_replicates},
          {"robust", a.robust},
          {"efficiency", a.eff},
          {"levels", a.levels},
          {"seed", a.seed},
          {"confidence", a.confidence},
          {"imu_constraints", a.imu_constraints}};
}

}  // namespace latent::cli
