// Monte Carlo evidence for issue 11's pooled estimator (MGMWM, MATHS 4.7): sets of S = 6 replicates
// of the course's WN(1) + AR1(φ 0.9, σ² 0.1) + RW(1e-4) (1 Hz) with lengths 2e4, 3e4, 2e4, 4e4,
// 3e4, 2e4, fitted with default PooledOptions (each replicate's two-step diagonal Ω, asymptotic
// intervals, 95 %) and the near-stationarity test with B = 19 (p = (1 + #{Q* ≥ Q̂})/20 < 0.05 only
// when no bootstrap objective reaches Q̂: a level of exactly 1/20 for an exact bootstrap).
// R sets under H0 (all replicates alike) and R under H1 (replicate 3 with WN σ² = 2): R = kR = 40
// in CI, LATENT_POOLED_MC_R=<R> for the full-scale study of docs/validation.md (R ≥ 200).
// Seeds: 120000 + 100·set + replicate (H0), 520000 + 100·set + replicate (H1); test seed = set.
// Set LATENT_POOLED_MC_TABLE=<file> to write the markdown table to <file>.
//
// Assertions (exact binomial, 1 % family-wise over the 6 checks, 0.01/6/2 per tail):
//  1. Coverage of the truth by each parameter's pooled interval under H0: Binomial(R, 0.95) band.
//  2. Rejections of the near-stationarity test under H0: Binomial(R, 0.05) band (its level).
//  3. Under H1 the rejection count exceeds the upper end of that band (the test sees the odd
//     replicate); the power itself is reported.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "gmwm_test_util.hpp"
#include "latent/gmwm/pooled.hpp"
#include "testing/binomial.hpp"

namespace {

using latent::process::Model;

constexpr int kR = 40;
constexpr double kTail = 0.01 / 6 / 2;
constexpr std::size_t kLengths[] = {20000, 30000, 20000, 40000, 30000, 20000};
const char* const kTruth = "WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)";
const char* const kOdd = "WN(2)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)";

int replicate_sets() {
  const char* e = std::getenv("LATENT_POOLED_MC_R");
  return e ? std::max(1, std::atoi(e)) : kR;
}

// One set: replicate 3 from `odd` (nullptr: all from the truth), seeds base + 100·set + replicate.
latent::gmwm::PooledFit run_set(const char* odd, std::uint64_t base, int set) {
  std::vector<std::vector<double>> data;
  std::vector<latent::SeriesView> views;
  for (std::size_t i = 0; i < 6; ++i) {
    const char* truth = odd && i == 2 ? odd : kTruth;
    const std::uint64_t seed = base + 100u * static_cast<std::uint64_t>(set) + i;
    data.push_back(latent::testing::simulate(truth, kLengths[i], seed));
  }
  for (const auto& d : data) {
    latent::SeriesView v;
    v.samples = d;
    views.push_back(v);
  }
  latent::gmwm::PooledOptions o;
  o.stationarity_test = true;
  o.stationarity_replicates = 19;
  o.fit.seed = static_cast<std::uint64_t>(set);
  return latent::gmwm::fit_pooled(views, Model::parse("WN+AR1+RW"), o);
}
latent::gmwm::PooledFit run_set(bool odd, int set) {
  return odd ? run_set(kOdd, 520000u, set) : run_set(nullptr, 120000u, set);
}

TEST(GmwmPooledMc, IntervalsCoverAndTheStationarityTestHoldsItsLevel) {
  const int R = replicate_sets();
  const Eigen::VectorXd truth = Model::parse(kTruth).values();
  std::vector<int> covered(4, 0);
  std::vector<std::string> names;
  int rejected_h0 = 0, rejected_h1 = 0, ok_h0 = 0;
  for (int set = 0; set < R; ++set) {
    const auto h0 = run_set(false, set);
    ok_h0 += h0.fit.status == latent::Status::ok;
    if (names.empty())
      for (const auto& p : h0.fit.parameters) names.push_back(p.name);
    for (std::size_t i = 0; i < 4; ++i) {
      const auto& p = h0.fit.parameters[i];
      covered[i] += p.ci_low <= truth(static_cast<Eigen::Index>(i)) &&
                    truth(static_cast<Eigen::Index>(i)) <= p.ci_high;
    }
    rejected_h0 += h0.stationarity.rejected;
    rejected_h1 += run_set(true, set).stationarity.rejected;
  }
  std::ostringstream md;
  md << "| quantity | count of " << R << " | rate | exact binomial band |\n|---|---|---|---|\n";
  const auto [clo, chi] = latent::testing::binomial_band(R, 0.95, kTail);
  for (std::size_t i = 0; i < 4; ++i) {
    md << "| coverage " << names[i] << " | " << covered[i] << " | "
       << static_cast<double>(covered[i]) / R << " | " << clo << "–" << chi << " |\n";
    EXPECT_GE(covered[i], clo) << names[i];
    EXPECT_LE(covered[i], chi) << names[i];
  }
  const auto [rlo, rhi] = latent::testing::binomial_band(R, 0.05, kTail);
  md << "| near-stationarity test rejects, H0 (level) | " << rejected_h0 << " | "
     << static_cast<double>(rejected_h0) / R << " | " << rlo << "–" << rhi << " |\n";
  md << "| near-stationarity test rejects, H1: replicate 3 with WN σ² = 2 (power) | " << rejected_h1
     << " | " << static_cast<double>(rejected_h1) / R << " | > " << rhi << " |\n";
  md << "| pooled fits with status ok (H0) | " << ok_h0 << " | " << static_cast<double>(ok_h0) / R
     << " | |\n";
  EXPECT_GE(rejected_h0, rlo);
  EXPECT_LE(rejected_h0, rhi);
  EXPECT_GT(rejected_h1, rhi);
  std::cout << md.str();
  if (const char* f = std::getenv("LATENT_POOLED_MC_TABLE")) {
    std::ofstream out(f);
    out << md.str();
  }
}

// The power curve of the near-stationarity test against smaller differences in one replicate
// (replicate 3's WN σ², AR1 σ² or RW γ² times a factor), R sets each, seeds 900000 + 10⁵·row +
// 100·set + replicate. A study, not a CI check: it runs when LATENT_POOLED_MC_POWER_TABLE=<file>
// is set (scripts/selection_study.sh) and writes the table there; it asserts only that the power
// grows with the difference (each row's count at least the previous row's of the same parameter
// minus a binomial allowance: 3 standard deviations of the difference of two counts).
TEST(GmwmPooledMc, PowerAgainstSmallDifferences) {
  const char* file = std::getenv("LATENT_POOLED_MC_POWER_TABLE");
  if (!file) GTEST_SKIP() << "set LATENT_POOLED_MC_POWER_TABLE=<file> to run the power study";
  const int R = replicate_sets();
  struct Row {
    const char* what;
    const char* odd;
  };
  const Row rows[] = {
      {"WN σ² × 1.05", "WN(1.05)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)"},
      {"WN σ² × 1.1", "WN(1.1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)"},
      {"WN σ² × 1.2", "WN(1.2)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)"},
      {"AR1 σ² × 1.2", "WN(1)+AR1(phi=0.9,sigma2=0.12)+RW(1e-4)"},
      {"AR1 σ² × 1.5", "WN(1)+AR1(phi=0.9,sigma2=0.15)+RW(1e-4)"},
      {"RW γ² × 1.5", "WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1.5e-4)"},
      {"RW γ² × 2", "WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(2e-4)"},
  };
  std::ostringstream md;
  md << "| replicate 3 differs by | sets | rejections at α = 0.05 | power |\n|---|---|---|---|\n";
  int previous = -1;
  std::string previous_kind;
  for (std::size_t k = 0; k < std::size(rows); ++k) {
    int rejected = 0;
    for (int set = 0; set < R; ++set)
      rejected += run_set(rows[k].odd, 900000u + 100000u * k, set).stationarity.rejected;
    md << "| " << rows[k].what << " | " << R << " | " << rejected << " | "
       << static_cast<double>(rejected) / R << " |\n";
    const std::string kind = std::string(rows[k].what).substr(0, 3);
    if (kind == previous_kind) {
      // Var(a − b) ≤ R/2 for two independent binomial counts (p(1 − p) ≤ 1/4 each).
      EXPECT_GE(rejected, previous - 3.0 * std::sqrt(R / 2.0)) << rows[k].what;
    }
    previous = rejected;
    previous_kind = kind;
  }
  std::cout << md.str();
  std::ofstream(file) << md.str();
}

}  // namespace
