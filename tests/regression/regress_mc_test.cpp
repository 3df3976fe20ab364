// Monte Carlo evidence for issue 14: coverage of the GMWMX trend interval on simulated GNSS series
// (METHODS §2; Cucci et al. 2023). The series of each replicate:
//   20 years of daily positions (7305 days from MJD 51544), in metres: intercept 10 mm, a trend of
//   3 mm/yr about the mid epoch, an annual sinusoid (2 mm sin, 1.5 mm cos), three steps (+5 mm at
//   day 1500, −3 mm at day 3700, +8 mm at day 5900), plus one of two noise truths with realistic
//   GNSS magnitudes (per day): WN σ² = (1.5 mm)² + PL(κ = −0.8, σ² = (1 mm)²), or WN σ² = (1.5 mm)²
//   + FL σ² = (1 mm)²; the fitted noise model is the true one without values (WN+PL, WN+FL).
//   Missing days: none, or 20 % from a two-state Markov chain Z (p1 = P(observed → missing) = 0.05,
//   p2 = P(missing → observed) = 0.2: stationary missing share p1/(p1 + p2) = 0.2, mean gap length
//   1/p2 = 5 days), started from its stationary law; the first and the last day are kept, so the
//   span (and the trend's reference epoch) is the same for every replicate.
// Seeds: the noise of replicate r is Model::simulate(kNoiseSeed + 10⁵·truth + r) (streams 0, 1);
// the gaps come from Rng::derive(kGapSeed, 0, r), a different master seed, so they are independent
// of the noise and of the thread count. The same noise series serves both missing shares (paired).
// Each series is fitted by build_design + regress with Method::gmwmx, Method::gmwmx2 and
// Method::ols (the same design), and the first R_mle replicates also with Method::mle (the exact
// likelihood; of the contrasts for WN+FL); per method we record the trend, its se and whether the
// two-sided 95 % interval covers the truth.
//
// R replicates per noise truth: LATENT_GMWMX_MC_R (default kDefaultR = 60), of which the first
// R_mle = LATENT_GMWMX_MC_MLE_R (default kDefaultMleR = 10, at most R) are also fitted by the MLE
// (≈ 2 s per series without gaps, 8 s with 20 % missing: the MLE is most of the tests' time);
// scripts/gmwmx_study.sh runs the study for docs/validation.md. Set LATENT_GMWMX_MC_TABLE=<prefix>
// to also write the markdown table (<prefix>.<truth>.md).
//
// Assertions (per noise truth and missing share):
//  1. Coverage of GMWMX and GMWMX-2. The count of covering intervals of R independent replicates is
//     Binomial(R, 0.95) if the interval is calibrated; we use the exact binomial band, not a normal
//     approximation (at R ≤ 100 the binomial's lower tail is visibly heavier than the normal's).
//     8 such checks in this file (2 truths × 2 shares × 2 methods), each two-sided at
//     α' = 0.01/8 (Bonferroni: 1 % family-wise false-alarm rate), α'/2 per tail: a count k is
//     accepted unless P(X ≤ k) < α'/2 or P(X ≥ k) < α'/2 (testing::binomial_band). At R = 60
//     that is 50..60, at R = 100 87..100, at R = 500 458..489 (coverage [0.916, 0.978]).
//     A replicate whose fit failed (below) counts as not covering.
//     The MLE's coverage is a second family of 4 checks (2 truths × 2 shares) over its R_mle
//     replicates, each at 0.01/4 two-sided (R_mle = 10: 7..10, 200: 180..198, 500: 459..488).
//  2. OLS's white-noise interval under-covers: its count lies below the band's lower end, i.e. the
//     same check rejects the naive method — the test can fail, and the white-noise standard errors
//     are shown to be too small under coloured noise.
//  3. Fits that fail — status not_converged or numerical_failure, a thrown error, or a non-finite
//     se — are at most ⌈kMaxFailureShare·R⌉ = ⌈R/100⌉ per method and cell (other statuses, e.g.
//     at_bound for a variance at zero, are counted in the table but are not failures: their
//     intervals are computed and enter the coverage).
// The table gives, per method: bias, RMSE, mean se / empirical sd (sd of the R estimates) and the
// coverage, in mm/yr.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "latent/core/random.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/design.hpp"
#include "latent/regression/regress.hpp"
#include "testing/binomial.hpp"

namespace latent::regression {
namespace {

constexpr int kDefaultR = 60;
constexpr int kDefaultMleR = 10;
constexpr int kDays = 7305;  // 20 years
constexpr double kT0 = 51544.0;
constexpr double kYear = 365.25;
constexpr double kTrendMmYr = 3.0;
constexpr double kTrend = kTrendMmYr * 1e-3 / kYear;  // m/day, the design's unit
constexpr double kStepDays[] = {1500, 3700, 5900};
constexpr double kStepSize[] = {5e-3, -3e-3, 8e-3};
constexpr double kP1 = 0.05, kP2 = 0.2;  // observed → missing, missing → observed
constexpr std::uint64_t kNoiseSeed = 14'000'000, kGapSeed = 14'900'000;
constexpr double kMaxFailureShare = 0.01;
constexpr int kChecks = 8;  // coverage checks of GMWMX and GMWMX-2 in this file (header, 1)
constexpr double kTail = 0.01 / kChecks / 2;
constexpr int kMleChecks = 4;
constexpr double kMleTail = 0.01 / kMleChecks / 2;

constexpr Method kMethods[] = {Method::gmwmx, Method::gmwmx2, Method::ols, Method::mle};
constexpr int kNMethods = 4;
constexpr int kMle = 3;  // index of Method::mle
constexpr double kMissingShares[] = {0.0, 0.2};

int replicates() {
  if (const char* e = std::getenv("LATENT_GMWMX_MC_R")) return std::max(10, std::atoi(e));
  return kDefaultR;
}
int mle_replicates() {
  int r = kDefaultMleR;
  if (const char* e = std::getenv("LATENT_GMWMX_MC_MLE_R")) r = std::max(10, std::atoi(e));
  return std::min(r, replicates());
}

struct Truth {
  const char* label;
  const char* simulate;
  const char* fit;
};
constexpr Truth kTruths[] = {
    {"WN+PL", "WN(sigma2=2.25e-6)+PL(kappa=-0.8,sigma2=1e-6)", "WN+PL"},
    {"WN+FL", "WN(sigma2=2.25e-6)+FL(sigma2=1e-6)", "WN+FL"},
};

// Observation mask of the two-state Markov chain (header); day 0 and the last day observed.
std::vector<unsigned char> markov_mask(int r, double share) {
  std::vector<unsigned char> obs(kDays, 1);
  if (share == 0.0) return obs;
  Rng rng = Rng::derive(kGapSeed, 0, static_cast<std::uint64_t>(r));
  bool missing = rng.uniform() < kP1 / (kP1 + kP2);
  for (int k = 0; k < kDays; ++k) {
    if (k > 0) missing = missing ? !(rng.uniform() < kP2) : rng.uniform() < kP1;
    obs[static_cast<std::size_t>(k)] = missing ? 0 : 1;
  }
  obs.front() = obs.back() = 1;
  return obs;
}

double signal(double t) {
  const double tmid = kT0 + (kDays - 1) / 2.0;
  double y = 0.01 + kTrend * (t - tmid) + 2e-3 * std::sin(2 * M_PI * t / kYear) +
             1.5e-3 * std::cos(2 * M_PI * t / kYear);
  for (int j = 0; j < 3; ++j)
    if (t >= kT0 + kStepDays[j]) y += kStepSize[j];
  return y;
}

struct Fit {  // one method on one replicate
  double trend = NAN, se = NAN, seconds = NAN;
  bool covered = false, failed = true;
  Status status = Status::numerical_failure;
};

struct Replicate {
  double missing = 0.0;  // realised share
  Fit fit[kNMethods];
};

Replicate run_replicate(const std::vector<double>& noise, const std::vector<unsigned char>& obs,
                        const process::Model& fit_model, bool with_mle) {
  std::vector<double> t, y;
  for (int k = 0; k < kDays; ++k) {
    if (!obs[static_cast<std::size_t>(k)]) continue;
    const double tk = kT0 + k;
    t.push_back(tk);
    y.push_back(signal(tk) + noise[static_cast<std::size_t>(k)]);
  }
  TrajectoryModel tm;
  tm.seasonal = 1;
  for (double s : kStepDays) tm.steps_mjd.push_back(kT0 + s);
  Replicate rep;
  const Design d = build_design(t, y, tm);
  rep.missing = d.missing_fraction();
  for (int m = 0; m < kNMethods; ++m) {
    Fit& f = rep.fit[m];
    if (m == kMle && !with_mle) continue;
    Options o;
    o.method = kMethods[m];
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const Result r = regress(d, fit_model, o);
      f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      f.status = r.status;
      const Estimate& e = r.coefficients.at(1);
      f.trend = e.value;
      f.se = e.se;
      f.failed = r.status == Status::not_converged || r.status == Status::numerical_failure ||
                 !std::isfinite(e.se) || !std::isfinite(e.value);
      f.covered = !f.failed && e.ci_low <= kTrend && kTrend <= e.ci_high;
    } catch (const std::exception&) {
      f.failed = true;  // counted as a failure and as not covering
    }
  }
  return rep;
}

struct Summary {  // one (truth, share, method) cell over its R replicates, in mm/yr
  int R = 0, used = 0, covered = 0, failed = 0;
  double bias = NAN, rmse = NAN, sd = NAN, mean_se = NAN, median_seconds = NAN;
  std::map<Status, int> statuses;
};

Summary summarise(const std::vector<Replicate>& reps, int m, int R) {
  constexpr double kToMmYr = 1e3 * kYear;
  Summary s;
  s.R = R;
  std::vector<double> err, se, secs;
  for (int r = 0; r < R; ++r) {
    const Fit& f = reps[static_cast<std::size_t>(r)].fit[m];
    if (std::isfinite(f.seconds)) {
      ++s.statuses[f.status];
      secs.push_back(f.seconds);
    }
    s.failed += f.failed ? 1 : 0;
    s.covered += f.covered ? 1 : 0;
    if (f.failed) continue;
    err.push_back((f.trend - kTrend) * kToMmYr);
    se.push_back(f.se * kToMmYr);
  }
  s.used = static_cast<int>(err.size());
  if (s.used > 1) {
    double me = 0, ms = 0, sq = 0;
    for (std::size_t i = 0; i < err.size(); ++i) {
      me += err[i];
      ms += se[i];
      sq += err[i] * err[i];
    }
    me /= s.used;
    s.bias = me;
    s.mean_se = ms / s.used;
    s.rmse = std::sqrt(sq / s.used);
    double v = 0;
    for (double e : err) v += (e - me) * (e - me);
    s.sd = std::sqrt(v / (s.used - 1));
  }
  if (!secs.empty()) {
    std::sort(secs.begin(), secs.end());
    s.median_seconds = secs[secs.size() / 2];
  }
  return s;
}

std::string num(double x, int digits = 3) {
  std::ostringstream o;
  o.precision(digits);
  o << x;
  return o.str();
}

std::string status_text(const Summary& s) {
  std::string out;
  for (const auto& [st, count] : s.statuses) {
    if (!out.empty()) out += ", ";
    out += std::string(to_string(st)) + " " + std::to_string(count);
  }
  return out.empty() ? "–" : out;
}

void run_truth(const Truth& truth, int ti) {
  const int R = replicates(), R_mle = mle_replicates();
  const auto [lo, hi] = latent::testing::binomial_band(R, 0.95, kTail);
  const auto [mlo, mhi] = latent::testing::binomial_band(R_mle, 0.95, kMleTail);
  const auto sim = process::Model::parse(truth.simulate);
  const auto fit_model = process::Model::parse(truth.fit);

  std::vector<std::vector<Replicate>> reps(std::size(kMissingShares), std::vector<Replicate>(R));
  const auto t_start = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic, 1)
  for (int r = 0; r < R; ++r) {
    std::vector<double> noise(kDays);
    sim.simulate(kNoiseSeed + 100000ull * static_cast<unsigned>(ti) + static_cast<unsigned>(r),
                 noise);
    for (std::size_t s = 0; s < std::size(kMissingShares); ++s)
      reps[s][static_cast<std::size_t>(r)] =
          run_replicate(noise, markov_mask(r, kMissingShares[s]), fit_model, r < R_mle);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  std::ostringstream table;
  table << "**" << truth.label << "** (simulated `" << truth.simulate << "`, fitted `" << truth.fit
        << "`), R = " << R << " replicates per missing share; exact binomial band for 95 % "
        << "coverage " << lo << ".." << hi << " of " << R << " ([" << num(double(lo) / R) << ", "
        << num(double(hi) / R) << "]), two-sided, Bonferroni over " << kChecks
        << " checks; the MLE on the first " << R_mle << " of them, band " << mlo << ".." << mhi
        << " (Bonferroni over " << kMleChecks << "); trend truth " << kTrendMmYr << " mm/yr; "
        << num(wall, 3) << " s wall\n\n"
        << "| missing | method | R | bias [mm/yr] | RMSE [mm/yr] | mean se [mm/yr] | sd [mm/yr] | "
           "se/sd | coverage 95 % | in band | failed | statuses | median s/fit |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::vector<Summary>> sums(std::size(kMissingShares));
  for (std::size_t s = 0; s < std::size(kMissingShares); ++s) {
    double miss = 0;
    for (const auto& rep : reps[s]) miss += rep.missing;
    miss /= R;
    for (int m = 0; m < kNMethods; ++m) {
      const int Rm = m == kMle ? R_mle : R;
      const Summary sm = summarise(reps[s], m, Rm);
      sums[s].push_back(sm);
      const int blo = m == kMle ? mlo : lo, bhi = m == kMle ? mhi : hi;
      const bool in = sm.covered >= blo && sm.covered <= bhi;
      table << "| " << num(100 * miss, 3) << " % | " << to_string(kMethods[m]) << " | " << Rm
            << " | " << num(sm.bias) << " | " << num(sm.rmse) << " | " << num(sm.mean_se) << " | "
            << num(sm.sd) << " | " << num(sm.mean_se / sm.sd) << " | "
            << num(double(sm.covered) / Rm) << " (" << sm.covered << "/" << Rm << ") | "
            << (in ? "yes" : (sm.covered < blo ? "below" : "above")) << " | " << sm.failed << " | "
            << status_text(sm) << " | " << num(sm.median_seconds, 2) << " |\n";
    }
  }
  table << "\n";
  std::cout << table.str() << std::flush;
  if (const char* prefix = std::getenv("LATENT_GMWMX_MC_TABLE"))
    std::ofstream(std::string(prefix) + "." + truth.label + ".md") << table.str();

  for (std::size_t s = 0; s < std::size(kMissingShares); ++s) {
    const std::string cell =
        std::string(truth.label) + ", missing " + num(100 * kMissingShares[s]) + " %";
    for (int m = 0; m < kNMethods; ++m) {
      const Summary& sm = sums[s][static_cast<std::size_t>(m)];
      const int max_failed = static_cast<int>(std::ceil(kMaxFailureShare * sm.R));
      EXPECT_LE(sm.failed, max_failed) << cell << ", " << to_string(kMethods[m]);
    }
    const Summary& ml = sums[s][kMle];  // the likelihood baseline: calibrated too
    EXPECT_GE(ml.covered, mlo) << cell << ", mle";
    EXPECT_LE(ml.covered, mhi) << cell << ", mle";
    for (int m : {0, 1}) {  // GMWMX, GMWMX-2: calibrated
      const Summary& sm = sums[s][static_cast<std::size_t>(m)];
      EXPECT_GE(sm.covered, lo) << cell << ", " << to_string(kMethods[m]);
      EXPECT_LE(sm.covered, hi) << cell << ", " << to_string(kMethods[m]);
    }
    // OLS: the white-noise interval is rejected by the same band.
    EXPECT_LT(sums[s][2].covered, lo) << cell << ", ols";
  }
}

TEST(GmwmxMonteCarlo, TrendCoverageWhiteAndPowerLawNoise) { run_truth(kTruths[0], 0); }
TEST(GmwmxMonteCarlo, TrendCoverageWhiteAndFlickerNoise) { run_truth(kTruths[1], 1); }

}  // namespace
}  // namespace latent::regression
