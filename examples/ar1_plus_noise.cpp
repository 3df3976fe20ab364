// Seed example (5): AR(1) + white noise, ρ = 0.9, σ_u² = 1, σ_v² = 2 (model "AR1+WN").
// (a) the Kalman filter at the truth: log-likelihood, mean NIS against its χ² band;
// (b) one MLE and one EM fit at n = 2000;
// (c) a Monte Carlo of B replicates (default 500) at n = 200 and n = 2000 with bias, spread,
//     failures and time of the MLE. Usage: example_ar1_plus_noise [B]
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "latent/process/model.hpp"
#include "latent/statespace/consistency.hpp"
#include "latent/statespace/em.hpp"
#include "latent/statespace/mle.hpp"
#include "latent/statespace/process_state_space.hpp"

namespace ss = latent::statespace;
using latent::process::Model;

int main(int argc, char** argv) {
  const int B = argc > 1 ? std::atoi(argv[1]) : 500;
  const Model truth = Model::parse("AR1(phi=0.9,sigma2=1)+WN(sigma2=2)");
  const Eigen::Vector3d th(0.9, 1.0, 2.0);

  std::vector<double> y(2000);
  truth.simulate(1, y);
  ss::FilterOptions fo;
  const auto f = ss::process_loglik(y, truth, fo);
  const double mean_nis = f.nis.mean();
  const auto band = ss::average_chi2_band(1, static_cast<int>(y.size()));
  fmt::print(
      "(a) filter at the truth, n = {}: loglik {:.4f}, mean NIS {:.4f} (95% band {:.4f} .. "
      "{:.4f})\n",
      y.size(), f.loglik, mean_nis, band.lower, band.upper);

  const latent::SeriesView s{y, 1.0, "", ""};
  const auto mle = ss::fit_mle(s, Model::parse("AR1+WN"));
  fmt::print("(b) MLE: {}  loglik {:.4f}, {} iterations, {:.3f} s, status {}\n",
             mle.model.to_string(), mle.loglik, mle.iterations, mle.elapsed_s,
             latent::to_string(mle.status));
  for (Eigen::Index i = 0; i < 3; ++i)
    fmt::print("    {:<12} {:10.5f}  95% [{:.5f}, {:.5f}]\n",
               mle.names[static_cast<std::size_t>(i)], mle.theta[i], mle.lower[i], mle.upper[i]);
  const auto em = ss::fit_em(s, Model::parse("AR1+WN"));
  fmt::print("    EM: {}  loglik {:.4f}, {} iterations, {:.3f} s, status {}\n",
             em.model.to_string(), em.loglik, em.iterations, em.elapsed_s,
             latent::to_string(em.status));

  fmt::print("(c) Monte Carlo, B = {} replicates per n (MLE; bias and sd of the estimates)\n", B);
  fmt::print("| n | param | truth | bias | sd | 95% CI coverage | failures | time/fit [s] |\n");
  fmt::print("|---|---|---|---|---|---|---|---|\n");
  for (int n : {200, 2000}) {
    std::vector<Eigen::Vector3d> est(static_cast<std::size_t>(B));
    std::vector<Eigen::Vector3i> cover(static_cast<std::size_t>(B), Eigen::Vector3i::Zero());
    std::vector<int> ok(static_cast<std::size_t>(B), 0);
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic)
    for (int b = 0; b < B; ++b) {
      std::vector<double> yb(static_cast<std::size_t>(n));
      truth.simulate(1000 + static_cast<std::uint64_t>(b), yb);  // replicate b: its own stream
      const auto r = ss::fit_mle(latent::SeriesView{yb, 1.0, "", ""}, Model::parse("AR1+WN"));
      est[static_cast<std::size_t>(b)] = r.theta;
      ok[static_cast<std::size_t>(b)] = r.status == latent::Status::ok;
      for (int i = 0; i < 3; ++i)
        cover[static_cast<std::size_t>(b)][i] = r.lower[i] <= th[i] && th[i] <= r.upper[i];
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    int good = 0;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), m2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d cov = Eigen::Vector3d::Zero();
    for (int b = 0; b < B; ++b) {
      if (!ok[static_cast<std::size_t>(b)]) continue;
      ++good;
      mean += est[static_cast<std::size_t>(b)];
      cov += cover[static_cast<std::size_t>(b)].cast<double>();
    }
    mean /= good;
    for (int b = 0; b < B; ++b)
      if (ok[static_cast<std::size_t>(b)])
        m2 += (est[static_cast<std::size_t>(b)] - mean).cwiseAbs2();
    const char* names[] = {"phi", "sigma2 (AR1)", "sigma2 (WN)"};
    for (int i = 0; i < 3; ++i)
      fmt::print("| {} | {} | {} | {:+.4f} | {:.4f} | {:.3f} | {} | {:.4f} |\n", n, names[i], th[i],
                 mean[i] - th[i], std::sqrt(m2[i] / (good - 1)), cov[i] / good, B - good, secs / B);
  }
  return 0;
}
