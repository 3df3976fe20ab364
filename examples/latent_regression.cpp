// Seed example (6): latent regression y_t = ω t + ε_t + AR1, i.e. "DR+WN+AR1" with DR(ω = 5e-5),
// WN(σ² = 1), AR1(φ = 0.6, σ² = 0.1) (MATHS 5.5), estimated by MLE and by EM through the Kalman
// filter and by GMWM (optimal Ω, asymptotic intervals) at N = 1e3, 1e4, 1e5: mean (SD) of the
// estimates over R replicates, coverage of the 95 % intervals, time per fit, iterations and
// failures (status not ok).
//
// Usage: example_latent_regression [--quick] [--n N] [--em-max-iter K] [R_small [R_large]]
//   R_small replicates at N = 1e3 and 1e4 (default 20), R_large at N = 1e5 (default 5);
//   --quick: N = 1e3 only, 2 replicates (a smoke test, a few seconds); --n: only that N;
//   --em-max-iter: EM outer-iteration limit (default EmOptions, 1000).
// Replicate r uses simulation seed 77 + r at every N.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "latent/gmwm/fit.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/em.hpp"
#include "latent/statespace/mle.hpp"
#include "latent/statespace/process_state_space.hpp"

namespace ss = latent::statespace;
using latent::process::Model;

namespace {

// Per (N, method) accumulators over replicates.
struct Summary {
  std::vector<Eigen::VectorXd> theta;
  std::vector<int> covered = std::vector<int>(4, 0);
  int with_intervals = 0;
  double seconds = 0, iterations = 0, loglik_gap = 0;
  int failures = 0;
  int at_bound = 0;  // GMWM: status at_bound (not counted in failures)
};

std::string mean_sd(const std::vector<Eigen::VectorXd>& th, int i, const char* fmt_spec) {
  double m = 0;
  for (const auto& t : th) m += t[i];
  m /= static_cast<double>(th.size());
  double v = 0;
  for (const auto& t : th) v += (t[i] - m) * (t[i] - m);
  const double sd = th.size() > 1 ? std::sqrt(v / static_cast<double>(th.size() - 1)) : 0.0;
  return fmt::format(fmt::runtime(std::string(fmt_spec) + " ({:.1e})"), m, sd);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::vector<int> counts;
  int only_n = 0;
  ss::EmOptions eopt;
  for (int a = 1; a < argc; ++a) {
    const std::string_view arg(argv[a]);
    if (arg == "--quick")
      quick = true;
    else if (arg == "--n" && a + 1 < argc)
      only_n = std::atoi(argv[++a]);
    else if (arg == "--em-max-iter" && a + 1 < argc)
      eopt.max_iterations = std::atoi(argv[++a]);
    else
      counts.push_back(std::atoi(argv[a]));
  }
  const int r_small = quick ? 2 : (counts.size() > 0 ? counts[0] : 20);
  const int r_large = counts.size() > 1 ? counts[1] : 5;
  const Model truth = Model::parse("DR(omega=5e-5)+WN(sigma2=1)+AR1(phi=0.6,sigma2=0.1)");
  const Eigen::VectorXd th_true = truth.values();
  const Model spec = Model::parse("DR+WN+AR1");
  latent::gmwm::Options gopt;
  gopt.weights = latent::gmwm::Weights::optimal;
  gopt.ci = latent::gmwm::Intervals::asymptotic;

  fmt::print("truth {}\n", truth.to_string());
  fmt::print(
      "| N | method | R | ω mean (SD) | σ² WN | φ | σ² AR1 | 95 % coverage ω/σ²/φ/σ²_AR | "
      "time/fit [s] | iterations | L_MLE − L | failures |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<int> sizes{1000, 10000, 100000};
  if (quick) sizes = {1000};
  if (only_n > 0) sizes = {only_n};
  std::vector<std::string> notes;  // why fits failed
  for (int N : sizes) {
    const int R = N >= 100000 ? r_large : r_small;
    Summary mle, em, gm;
    for (int r = 0; r < R; ++r) {
      std::vector<double> y(static_cast<std::size_t>(N));
      truth.simulate(77 + static_cast<std::uint64_t>(r), y);
      const latent::SeriesView s{y, 1.0, "", ""};
      auto cover = [&](Summary& sum, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
        ++sum.with_intervals;
        for (int i = 0; i < 4; ++i)
          sum.covered[static_cast<std::size_t>(i)] += lo[i] <= th_true[i] && th_true[i] <= hi[i];
      };
      const auto m = ss::fit_mle(s, spec);
      mle.theta.push_back(m.theta);
      mle.seconds += m.elapsed_s, mle.iterations += m.iterations;
      mle.failures += m.status != latent::Status::ok;
      if (m.lower.size() == 4) cover(mle, m.lower, m.upper);

      const auto e = ss::fit_em(s, spec, eopt);
      em.theta.push_back(e.theta);
      em.seconds += e.elapsed_s, em.iterations += e.em_steps;
      em.failures += e.status != latent::Status::ok;
      if (e.status != latent::Status::ok)
        notes.push_back(fmt::format("N = {}, replicate {}, EM: {} ({} E-steps, L_MLE − L = {:.3g})",
                                    N, r, e.message, e.em_steps, m.loglik - e.loglik));
      em.loglik_gap += m.loglik - e.loglik;

      const auto g = latent::gmwm::fit(s, spec, gopt);
      gm.theta.push_back(g.theta);
      gm.seconds += g.timings.total, gm.iterations += g.diagnostics.iterations;
      // A component at a bound (a drift collapsed to 0) is a reported outcome with intervals,
      // not a failure: counted apart.
      const bool gm_bound = g.status == latent::Status::at_bound;
      gm.failures += g.status != latent::Status::ok && !gm_bound;
      gm.at_bound += gm_bound;
      if (g.status != latent::Status::ok)
        notes.push_back(fmt::format("N = {}, replicate {}, GMWM: {}", N, r, g.message));
      if (m.status != latent::Status::ok)
        notes.push_back(fmt::format("N = {}, replicate {}, MLE: {}", N, r, m.message));
      gm.loglik_gap += m.loglik - ss::process_loglik(y, g.model).loglik;
      Eigen::VectorXd lo(4), hi(4);
      for (int i = 0; i < 4; ++i)
        lo[i] = g.parameters[static_cast<std::size_t>(i)].ci_low,
        hi[i] = g.parameters[static_cast<std::size_t>(i)].ci_high;
      cover(gm, lo, hi);
    }
    for (auto [name, sum] :
         {std::pair<const char*, Summary*>{"MLE", &mle}, {"EM", &em}, {"GMWM", &gm}}) {
      std::string cov = "—";
      if (sum->with_intervals > 0)
        cov = fmt::format("{}/{}/{}/{} of {}", sum->covered[0], sum->covered[1], sum->covered[2],
                          sum->covered[3], sum->with_intervals);
      const std::string gap =
          sum == &mle ? std::string("0") : fmt::format("{:.2g}", sum->loglik_gap / R);
      fmt::print("| {:.0e} | {} | {} | {} | {} | {} | {} | {} | {:.3g} | {:.0f} | {} | {} |\n",
                 static_cast<double>(N), name, R, mean_sd(sum->theta, 0, "{:.3e}"),
                 mean_sd(sum->theta, 1, "{:.4f}"), mean_sd(sum->theta, 2, "{:.4f}"),
                 mean_sd(sum->theta, 3, "{:.4f}"), cov, sum->seconds / R, sum->iterations / R, gap,
                 sum->at_bound > 0 ? fmt::format("{} ({} at bound)", sum->failures, sum->at_bound)
                                   : fmt::format("{}", sum->failures));
    }
    std::fflush(stdout);
  }
  fmt::print(
      "iterations: MLE BFGS iterations, EM E-steps (filter + smoother passes), GMWM Ceres "
      "iterations of the final fit; L = Kalman log-likelihood at the estimate\n");
  for (const auto& n : notes) fmt::print("- {}\n", n);
  return 0;  // failures are reported outcomes; --quick fails only on an exception or crash
}
