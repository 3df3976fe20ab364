// Monte Carlo validation of GMWM (issue 3): bias, RMSE and 95 % coverage on the four models
// at N = 1e5 with R = 200 replicates each (fixed seeds: 1000·case + r, the same series for every
// method of a case):
//  - asymptotic (sandwich) intervals with the diagonal and optimal Ω (one test), the one-step
//    diagonal Ω of the established implementation (diag 1/(CI width)², Weights::diagonal_ci_width)
//    and the one-step η₃ diagonal Ω (Weights::diagonal_eta3) reported alongside, not asserted;
//  - per model (one test each): bootstrap Ω (B = 99) with asymptotic intervals, and parametric-
//    bootstrap intervals (basic bootstrap, B = 99) with each Ω choice (diagonal, optimal,
//    bootstrap); R = 100 in CI, LATENT_BOOTSTRAP_MC_R=200 for the tables of docs/validation.md.
// Set LATENT_GMWM_MC_TABLE=<prefix> to also write the markdown tables used in docs/validation.md
// (<prefix>.<test name>.md, one file per test so that parallel ctest runs do not interleave).
//
// Two checks per asserted (model, parameter, Ω, interval) cell — kCells = 90 cells, 2·kCells =
// 180 checks over this file — each at level α' = 0.01/180 (Bonferroni: 1 % family-wise
// false-alarm rate), each two-sided with α'/2 per tail:
//  1. Coverage. With R replicates and true coverage 0.95 the count of covering intervals is
//     Binomial(R, 0.95) (exact, no normal approximation): accept a count k unless P(X ≤ k) < α'/2
//     or P(X ≥ k) < α'/2. At R = 200: accept 176..200, i.e. coverage [0.88, 1] (the binomial lower
//     tail is heavier than the normal approximation's [0.888, 1]). The upper tail cannot reject at
//     this R (P(X = 200) = 0.95²⁰⁰ = 3.5e-5 > α'/2 = 2.8e-5): over-wide intervals are caught by
//     check 2, not by coverage.
//  2. Mean SE / SD. The SD of the R estimates is itself random: for a sample variance s²,
//     Var(s²) ≈ σ⁴ (κ − 1)/(R − 1) (κ the kurtosis), so by the delta method
//     Var(log s) ≈ (κ − 1)/(4(R − 1)), which is 1/(2(R − 1)) for Gaussian estimates (relative SE
//     1/√(2(R − 1)) = 5.0 % at R = 200); κ is estimated from the same R estimates. The mean SE has
//     relative variance CV²(SE)/n (its own replicate spread). Ignoring the (positive) correlation
//     of the two, |log(mean SE / SD)| ≤ z √((κ − 1)/(4(R − 1)) + CV²/n), z = Φ⁻¹(1 − α'/2) = 4.03.
// Our goal for coverage is ±2 pp of nominal; the tables give each cell's coverage against it
// ("goal" column: in, or the signed distance outside [0.93, 0.97]); the Monte Carlo SE of a
// coverage at R = 200 is √(0.95·0.05/200) = 1.5 pp, so the goal is not resolved cell by cell.
#include <iostream>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "latent/core/distributions.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/process/model.hpp"

namespace {

using latent::gmwm::Intervals;
using latent::gmwm::Options;
using latent::gmwm::Weights;
using latent::process::Model;

struct Cell {
  std::string name;
  double truth = 0;
  double bias = 0, rmse = 0, sd = 0, coverage = 0;
  double mean_se = 0;   // mean reported standard error (asymptotic, or bootstrap SD)
  double miss_low = 0;  // fraction of replicates whose interval lies entirely below the truth
  double se_cv = 0;     // coefficient of variation of the reported SEs over the replicates
  double kurtosis = 3;  // of the estimates (3 for Gaussian)
  int covered = 0, n_se = 0;

  int used = 0;
};

struct McResult {
  std::vector<Cell> cells;
  int failed = 0;
  // Series on which the automatic start reached a higher objective than a start at the truth
  // (issue 3: "on every test series"), under the same Ω; counted when check_basin.
  int basin_misses = 0;
  std::map<std::string, int> statuses;  // Fit::status counts
};

McResult run(const std::string& truth_text, const std::string& model_text, std::int64_t n, int R,
             std::uint64_t seed, Options opt, bool check_basin = false) {
  const Model truth = Model::parse(truth_text);
  const Eigen::VectorXd theta0 = truth.values();
  const auto p = theta0.size();
  std::vector<Eigen::VectorXd> est(static_cast<std::size_t>(R)), lo(est.size()), hi(est.size()),
      se(est.size());
  std::vector<char> ok(est.size(), 0), basin_miss(est.size(), 0);
  std::vector<std::string> status(est.size());
#pragma omp parallel for schedule(dynamic)
  for (int r = 0; r < R; ++r) {
    std::vector<double> x(static_cast<std::size_t>(n));
    truth.simulate(seed + static_cast<std::uint64_t>(r), x);
    // Each replicate gets its own bootstrap streams (Options::seed): with one seed for all, every
    // replicate's bootstrap reused the same B simulated noises, so the bootstrap's own Monte
    // Carlo error was common to all R replicates and did not average out of the coverage.
    Options o = opt;
    o.seed = opt.seed + 1000003 * static_cast<std::uint64_t>(r + 1);
    const auto f = latent::gmwm::fit(x, Model::parse(model_text), o, 1.0);
    if (check_basin) {
      // The truth-start fit minimises under the automatic fit's Ω (a two-step Ω depends on the
      // first fit's last digits); 1e-9 relative is the optimiser's stopping tolerance.
      Options t;
      t.weights = Weights::user;
      t.omega = f.omega;
      t.use_start = true;
      t.ci = Intervals::none;
      const auto g = latent::gmwm::fit(x, truth, t, 1.0);
      basin_miss[static_cast<std::size_t>(r)] = f.objective > g.objective * (1 + 1e-9) + 1e-300;
    }
    Eigen::VectorXd e(p), l(p), h(p), s(p);
    for (Eigen::Index i = 0; i < p; ++i) {
      e(i) = f.parameters[static_cast<std::size_t>(i)].value;
      l(i) = f.parameters[static_cast<std::size_t>(i)].ci_low;
      h(i) = f.parameters[static_cast<std::size_t>(i)].ci_high;
      s(i) = f.parameters[static_cast<std::size_t>(i)].se;
    }
    se[static_cast<std::size_t>(r)] = s;
    status[static_cast<std::size_t>(r)] = std::string(latent::to_string(f.status));
    est[static_cast<std::size_t>(r)] = e;
    lo[static_cast<std::size_t>(r)] = l;
    hi[static_cast<std::size_t>(r)] = h;
    ok[static_cast<std::size_t>(r)] = e.allFinite() && l.allFinite() && h.allFinite();
  }
  McResult out;
  const auto names = truth.parameter_names();
  for (Eigen::Index i = 0; i < p; ++i) {
    Cell c;
    c.name = names[static_cast<std::size_t>(i)];
    c.truth = theta0(i);
    double s = 0, s2 = 0, cov = 0, sum_se = 0, sum_se2 = 0, below = 0;
    int n_se = 0;
    for (int r = 0; r < R; ++r) {
      if (!ok[static_cast<std::size_t>(r)]) continue;
      const double d = est[static_cast<std::size_t>(r)](i) - theta0(i);
      s += d;
      s2 += d * d;
      cov += lo[static_cast<std::size_t>(r)](i) <= theta0(i) &&
             theta0(i) <= hi[static_cast<std::size_t>(r)](i);
      // A one-sided interval (collapsed drift) has no SE: the mean is over finite SEs.
      if (std::isfinite(se[static_cast<std::size_t>(r)](i))) {
        sum_se += se[static_cast<std::size_t>(r)](i);
        sum_se2 += se[static_cast<std::size_t>(r)](i) * se[static_cast<std::size_t>(r)](i);
        ++n_se;
      }
      below += hi[static_cast<std::size_t>(r)](i) < theta0(i);
      ++c.used;
    }
    c.mean_se = n_se > 0 ? sum_se / n_se : std::numeric_limits<double>::quiet_NaN();
    c.miss_low = below / c.used;
    c.bias = s / c.used;
    c.rmse = std::sqrt(s2 / c.used);
    c.sd = std::sqrt(std::max(s2 / c.used - c.bias * c.bias, 0.0));
    c.coverage = cov / c.used;
    c.covered = static_cast<int>(cov);
    c.n_se = n_se;
    if (n_se > 1) {
      const double var_se = std::max(sum_se2 / n_se - c.mean_se * c.mean_se, 0.0);
      c.se_cv = std::sqrt(var_se) / c.mean_se;
    }
    double m4 = 0, m2 = 0;
    const double mean_d = c.bias;
    for (int r = 0; r < R; ++r) {
      if (!ok[static_cast<std::size_t>(r)]) continue;
      const double d = est[static_cast<std::size_t>(r)](i) - theta0(i) - mean_d;
      m2 += d * d;
      m4 += d * d * d * d;
    }
    if (m2 > 0) c.kurtosis = m4 / c.used / ((m2 / c.used) * (m2 / c.used));
    out.cells.push_back(c);
  }
  for (char o : ok) out.failed += !o;
  for (char b : basin_miss) out.basin_misses += b;
  for (const auto& st : status) ++out.statuses[st];
  return out;
}

// α'/2 of the header comment: 1 % family-wise over 2 checks of 90 cells, two-sided (checked
// against kCells below).
constexpr double kAlphaTail = 0.01 / (2 * 90) / 2;

// log P(X = k), X ~ Binomial(n, p).
double log_binom_pmf(int k, int n, double p) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
         (n - k) * std::log1p(-p);
}

// Exact two-sided binomial acceptance of `covered` of `n` at nominal 0.95 (header comment, 1).
bool coverage_accepted(int covered, int n) {
  double lower = 0, upper = 0;  // P(X ≤ covered), P(X ≥ covered)
  for (int k = 0; k <= n; ++k) {
    const double pk = std::exp(log_binom_pmf(k, n, 0.95));
    if (k <= covered) lower += pk;
    if (k >= covered) upper += pk;
  }
  return lower >= kAlphaTail && upper >= kAlphaTail;
}

// Acceptance half-width of |log(mean SE / SD)| (header comment, 2).
double se_sd_half_width(const Cell& c) {
  const double z = latent::normal_quantile(1 - kAlphaTail);
  const double var_log_sd = (c.kurtosis - 1) / (4.0 * (c.used - 1));
  const double var_log_se = c.n_se > 0 ? c.se_cv * c.se_cv / c.n_se : 0.0;
  return z * std::sqrt(var_log_sd + var_log_se);
}

// Both checks of one asserted cell; `what` names it in a failure.
void expect_cell(const Cell& c, const std::string& what) {
  EXPECT_TRUE(coverage_accepted(c.covered, c.used))
      << what << " " << c.name << ": coverage " << c.covered << "/" << c.used;
  const double half = se_sd_half_width(c);
  EXPECT_LE(std::abs(std::log(c.mean_se / c.sd)), half)
      << what << " " << c.name << ": mean SE " << c.mean_se << ", SD " << c.sd << ", ratio "
      << c.mean_se / c.sd << ", band [" << std::exp(-half) << ", " << std::exp(half) << "]";
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

void append_table(std::ostringstream& md, const std::string& title, const McResult& a,
                  const std::string& omega, int R) {
  md << "\n**" << title << "**, Ω = " << omega << ", R = " << R << " (" << a.failed
     << " replicates with a non-finite interval; statuses:";
  for (const auto& [k, v] : a.statuses) md << " " << k << " " << v;
  md << ")\n\n| parameter | truth | bias | SD | mean SE | SE/SD [band] | RMSE | coverage 95 % | "
        "goal ±2 pp | interval below truth |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : a.cells) {
    const double half = se_sd_half_width(c);
    const double goal = c.coverage < 0.93   ? c.coverage - 0.93
                        : c.coverage > 0.97 ? c.coverage - 0.97
                                            : 0.0;
    md << "| " << c.name << " | " << fmt(c.truth) << " | " << fmt(c.bias) << " | " << fmt(c.sd)
       << " | " << fmt(c.mean_se) << " | " << fmt(c.mean_se / c.sd) << " [" << fmt(std::exp(-half))
       << ", " << fmt(std::exp(half)) << "] | " << fmt(c.rmse) << " | " << fmt(c.coverage) << " | "
       << (goal == 0.0 ? std::string("in") : (goal > 0 ? "+" : "") + fmt(100 * goal) + " pp")
       << " | " << fmt(c.miss_low) << " |\n";
  }
}

struct Case {
  const char* title;
  const char* truth;
  const char* model;
};

constexpr Case kCases[] = {
    {"WN + AR1", "WN(sigma2=1)+AR1(phi=0.99,sigma2=0.01)", "WN+AR1"},
    {"WN + RW + AR1", "WN(sigma2=1)+RW(gamma2=1e-4)+AR1(phi=0.9,sigma2=0.05)", "WN+RW+AR1"},
    {"QN + WN + RW + DR", "QN(q2=2)+WN(sigma2=1)+RW(gamma2=1e-4)+DR(omega=1e-4)", "QN+WN+RW+DR"},
    {"DR + WN + AR1", "DR(omega=5e-5)+WN(sigma2=1)+AR1(phi=0.6,sigma2=0.1)", "DR+WN+AR1"},
};

constexpr int kR = 200;
constexpr std::int64_t kN = 100000;
// Asserted coverage cells (15 parameters over the four models): 2 Ω choices with asymptotic
// intervals, bootstrap Ω with asymptotic intervals, bootstrap intervals with 3 Ω choices.
constexpr int kParameters = 3 + 4 + 4 + 4;
constexpr int kCells = kParameters * (2 + 1 + 3);
static_assert(kCells == 90);
static_assert(kAlphaTail == 0.01 / (2 * kCells) / 2);  // α'/2 (header comment)

void write_table(const std::string& test, const std::string& md) {
  std::cout << md;  // the CI log keeps the table
  if (const char* prefix = std::getenv("LATENT_GMWM_MC_TABLE")) {
    std::ofstream(std::string(prefix) + "." + test + ".md") << md;
  }
}

TEST(GmwmMonteCarlo, AsymptoticCoverageBiasRmseForEachOmega) {
  std::ostringstream md;
  int lo = 0, hi = kR;
  while (!coverage_accepted(lo, kR)) ++lo;
  while (!coverage_accepted(hi, kR)) --hi;
  md << "N = " << kN << ", seeds 1000·case + r; asymptotic (sandwich) intervals, two-sided 95 %; "
     << "exact binomial acceptance band for coverage [" << fmt(double(lo) / kR) << ", "
     << fmt(double(hi) / kR) << "] (" << lo << ".." << hi << " of " << kR
     << "), two-sided, Bonferroni over " << 2 * kCells << " checks; SE/SD band per cell.\n";
  std::uint64_t case_seed = 1000;
  for (const auto& c : kCases) {
    Options diag;
    diag.weights = Weights::diagonal;
    Options optimal;
    optimal.weights = Weights::optimal;
    Options established;
    established.weights = Weights::diagonal_ci_width;
    Options eta3;
    eta3.weights = Weights::diagonal_eta3;
    const auto a = run(c.truth, c.model, kN, kR, case_seed, diag, true);
    const auto b = run(c.truth, c.model, kN, kR, case_seed, optimal, true);  // same series
    const auto w = run(c.truth, c.model, kN, kR, case_seed, established);
    const auto e = run(c.truth, c.model, kN, kR, case_seed, eta3);
    case_seed += 1000;
    append_table(md, c.title, a, "diagonal", kR);
    append_table(md, c.title, b, "optimal", kR);
    append_table(md, c.title, w,
                 "diagonal-ci-width (one-step 1/(CI width)², the established implementation's; "
                 "not asserted)",
                 kR);
    append_table(md, c.title, e, "diagonal-eta3 (one-step η/(2ν̂²); not asserted)", kR);
    for (std::size_t i = 0; i < a.cells.size(); ++i) {
      expect_cell(a.cells[i], std::string(c.title) + " diagonal");
      expect_cell(b.cells[i], std::string(c.title) + " optimal");
      // Optimal Ω must not be worse than diagonal. Same series (paired); the relative MC
      // standard error of an RMSE at R = 200 is ≈ 1/√(2R) = 5 %: allow 2 SE.
      EXPECT_LE(b.cells[i].rmse, 1.10 * a.cells[i].rmse) << c.title << " " << a.cells[i].name;
      // Bias is reported (docs/validation.md), not bounded: the GMWM is only asymptotically
      // unbiased and its finite-N bias is part of what the coverage check judges.
    }
    // A replicate without a finite interval (status reported in Fit) counts against the method:
    // at most 1 % of R.
    EXPECT_LE(a.failed, kR / 100) << c.title;
    EXPECT_LE(b.failed, kR / 100) << c.title;
    // The optimiser found the basin on every series (not a statistical bound: zero).
    EXPECT_EQ(a.basin_misses, 0) << c.title << " diagonal";
    EXPECT_EQ(b.basin_misses, 0) << c.title << " optimal";
    md << "\nAutomatic start vs a start at the truth (same Ω), " << c.title
       << ": objective higher on " << a.basin_misses << " (diagonal) and " << b.basin_misses
       << " (optimal) of " << kR << " series.\n";
  }
  write_table("asymptotic", md.str());
}

// Bootstrap Ω with asymptotic intervals, and bootstrap intervals with each Ω, for one
// of kCases (same series as the asymptotic test).
// The bootstrap tests' replicate count: R = 100 by default (CI: four cases × four variants at
// B = 99 took 300–430 s each at R = 200); LATENT_BOOTSTRAP_MC_R=200 for the full study whose
// tables are in docs/validation.md. Every bound follows the replicates used.
int bootstrap_mc_replicates() {
  if (const char* e = std::getenv("LATENT_BOOTSTRAP_MC_R")) return std::max(20, std::atoi(e));
  return 100;
}

void bootstrap_case(std::size_t case_index) {
  const auto& c = kCases[case_index];
  const int R = bootstrap_mc_replicates();
  const std::uint64_t seed = 1000 * (case_index + 1);
  struct Variant {
    const char* label;
    Weights weights;
    Intervals ci;
  };
  constexpr Variant variants[] = {
      {"bootstrap (B = 99), asymptotic intervals", Weights::bootstrap, Intervals::asymptotic},
      {"diagonal, bootstrap intervals (B = 99)", Weights::diagonal, Intervals::bootstrap},
      {"optimal, bootstrap intervals (B = 99)", Weights::optimal, Intervals::bootstrap},
      {"bootstrap (B = 99), bootstrap intervals (B = 99)", Weights::bootstrap,
       Intervals::bootstrap},
  };
  std::ostringstream md;
  for (const auto& v : variants) {
    Options opt;
    opt.weights = v.weights;
    opt.ci = v.ci;
    // One B serves Ω and the intervals of a fit (Options::bootstrap_replicates): B = 99, about
    // the CLI's default of 100. With B = 49 the 2.5 % and 97.5 % quantiles of the draws are so
    // noisy that the intervals came out short: coverage 0.88–0.93 in WN + AR1, for basic and
    // percentile intervals alike.
    opt.bootstrap_replicates = 99;
    opt.threads = 1;  // the replicates already run in parallel
    opt.seed = 7;     // base: run() gives each replicate its own bootstrap streams
    const auto a = run(c.truth, c.model, kN, R, seed, opt);
    append_table(md, c.title, a, v.label, R);
    for (const auto& cell : a.cells) expect_cell(cell, std::string(c.title) + " " + v.label);
    EXPECT_LE(a.failed, std::max(1, R / 100)) << c.title << " " << v.label;
  }
  write_table(std::string("bootstrap_") + std::to_string(case_index), md.str());
}

TEST(GmwmMonteCarlo, BootstrapWnAr1) { bootstrap_case(0); }
TEST(GmwmMonteCarlo, BootstrapWnRwAr1) { bootstrap_case(1); }
TEST(GmwmMonteCarlo, BootstrapQnWnRwDr) { bootstrap_case(2); }
TEST(GmwmMonteCarlo, BootstrapDrWnAr1) { bootstrap_case(3); }

}  // namespace
