// Seed example (6): latent regression y_t = ω t + ε_t + AR1, i.e. "DR+WN+AR1" with DR(ω = 5e-5),
// WN(σ² = 1), AR1(φ = 0.6, σ² = 0.1) (MATHS 5.5), estimated by MLE and by EM through the Kalman
// filter at N = 1e3, 1e4, 1e5: estimates (mean over R replicates), MLE intervals of the first
// replicate, time per fit and failures. Usage: example_latent_regression [R_small R_large]
#include <chrono>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "latent/process/model.hpp"
#include "latent/statespace/em.hpp"
#include "latent/statespace/mle.hpp"

namespace ss = latent::statespace;
using latent::process::Model;

int main(int argc, char** argv) {
  const int r_small = argc > 1 ? std::atoi(argv[1]) : 10;
  const int r_large = argc > 2 ? std::atoi(argv[2]) : 3;
  const Model truth = Model::parse("DR(omega=5e-5)+WN(sigma2=1)+AR1(phi=0.6,sigma2=0.1)");
  fmt::print("truth {}\n", truth.to_string());
  fmt::print(
      "| N | method | R | omega | sigma2 WN | phi | sigma2 AR1 | time/fit [s] | iterations | "
      "failures |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|\n");
  for (int N : {1000, 10000, 100000}) {
    const int R = N >= 100000 ? r_large : r_small;
    for (const char* method : {"MLE", "EM"}) {
      Eigen::VectorXd mean = Eigen::VectorXd::Zero(4);
      double secs = 0;
      int fails = 0, iters = 0;
      Eigen::VectorXd lo, hi;
      for (int r = 0; r < R; ++r) {
        std::vector<double> y(static_cast<std::size_t>(N));
        truth.simulate(77 + static_cast<std::uint64_t>(r), y);
        const latent::SeriesView s{y, 1.0, "", ""};
        Eigen::VectorXd th;
        latent::Status st;
        if (method[0] == 'M') {
          const auto m = ss::fit_mle(s, Model::parse("DR+WN+AR1"));
          th = m.theta, st = m.status, secs += m.elapsed_s, iters += m.iterations;
          if (r == 0) lo = m.lower, hi = m.upper;
        } else {
          const auto e = ss::fit_em(s, Model::parse("DR+WN+AR1"));
          th = e.theta, st = e.status, secs += e.elapsed_s, iters += e.iterations;
        }
        if (st != latent::Status::ok) ++fails;
        mean += th;
      }
      mean /= R;
      fmt::print("| {} | {} | {} | {:.3e} | {:.4f} | {:.4f} | {:.4e} | {:.3f} | {:.0f} | {} |\n", N,
                 method, R, mean[0], mean[1], mean[2], mean[3], secs / R,
                 static_cast<double>(iters) / R, fails);
      if (lo.size() == 4)
        fmt::print(
            "|  | MLE 95% CI (replicate 1) |  | [{:.2e}, {:.2e}] | [{:.4f}, {:.4f}] | [{:.4f}, "
            "{:.4f}] | [{:.3e}, {:.3e}] |  |  |  |\n",
            lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], lo[3], hi[3]);
      lo.resize(0);
    }
  }
  return 0;
}
