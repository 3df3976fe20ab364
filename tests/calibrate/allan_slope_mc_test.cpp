// Monte Carlo evidence for issue 12: the Allan-slope method against the GMWM on the same series
// (MATHS §3.4: the slope method is inconsistent when processes overlap). Two truths at 100 Hz
// (per-sample parameters): A = WN(1e-6) + RW(1e-12) (N = 1e-4 /√Hz, K = 1e-5 ·√Hz), and
// B = A + GM(β = 0.05 /s, σ²_gm = 1e-8) (T_c = 20 s, between the WN and RW regions). N = 1e5 and
// 1e6 samples, R replicates each (R = kR = 30 in CI; LATENT_SLOPE_MC_R=<R> for the full study of
// docs/validation.md, R ≥ 200). Seeds 7·10⁶ + 10⁵·truth + 10⁴·(N index) + r.
// Estimators of N and K: the slope method on the ranges auto_slope_ranges() finds (a replicate
// without a WN or RW range counts as missing for that quantity), the IEEE 952 read-offs, and the
// GMWM fit of the true model (default options: diagonal Ω, asymptotic intervals).
// Assertions, with MC standard errors SE = sd/√R:
//  1. GMWM is consistent: |mean(N̂)/N − 1| ≤ 4 SE for both truths and both N, and the same for K at
//     N = 1e6 (K is weakly determined at 1e5).
//  2. The slope method is not: under B its N̂ is biased upwards by more than 4 SE at N = 1e6 (the
//     GM lifts the WN region), the inconsistency the course teaches, measured.
// Set LATENT_SLOPE_MC_TABLE=<file> to write the markdown table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "latent/calibrate/allan_slope.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/process/model.hpp"
#include "latent/variance/allan_variance.hpp"

namespace {

using namespace latent;

constexpr int kR = 30;
constexpr std::size_t kNs[] = {100000, 1000000};
constexpr double kRate = 100.0;
constexpr double kN = 1e-4, kK = 1e-5;  // √(σ²/f), √(γ² f)

int replicates() {
  if (const char* e = std::getenv("LATENT_SLOPE_MC_R")) return std::max(10, std::atoi(e));
  return kR;
}

struct Stats {  // of x̂/x − 1
  std::vector<double> v;
  int missing = 0;
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / static_cast<double>(v.size());
  }
  double sd() const {
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return v.size() < 2 ? NAN : std::sqrt(s / static_cast<double>(v.size() - 1));
  }
  double se() const { return sd() / std::sqrt(static_cast<double>(v.size())); }
  double rmse() const {
    double s = 0;
    for (double x : v) s += x * x;
    return v.empty() ? NAN : std::sqrt(s / static_cast<double>(v.size()));
  }
};

struct Cell {
  Stats n[3], k[3];  // slope, read-off, GMWM
};

Cell run_cell(const char* truth, const char* structure, int t, int ni, std::size_t n, int R) {
  Cell cell;
  std::vector<double> nhat[3], khat[3];
  for (int m = 0; m < 3; ++m) {
    nhat[m].assign(static_cast<std::size_t>(R), NAN);
    khat[m].assign(static_cast<std::size_t>(R), NAN);
  }
  const auto model = process::Model::parse(structure);
#pragma omp parallel for schedule(dynamic, 1)
  for (int r = 0; r < R; ++r) {
    auto truth_model = process::Model::parse(truth);
    truth_model.set_rate_hz(kRate);
    std::vector<double> x(n);
    truth_model.simulate(7000000ull + 100000ull * t + 10000ull * ni + static_cast<unsigned>(r), x);
    variance::AllanOptions ao;
    ao.confidence = 0.95;
    const auto av = variance::allan_variance(x, kRate, ao);
    calibrate::AllanCurve c{std::vector<double>(av.tau_s.begin(), av.tau_s.end()),
                            std::vector<double>(av.deviation.begin(), av.deviation.end()),
                            std::vector<double>(av.edf.begin(), av.edf.end())};
    const auto i = static_cast<std::size_t>(r);
    for (const auto& range : calibrate::auto_slope_ranges(c)) {
      const auto e = calibrate::slope_estimate(std::span(&c, 1), range, "");
      if (range.term == calibrate::SlopeTerm::WN) nhat[0][i] = e.value;
      if (range.term == calibrate::SlopeTerm::RW) khat[0][i] = e.value;
    }
    for (const auto& ro : calibrate::ieee952_readoffs(c, "")) {
      if (ro.symbol == "N") nhat[1][i] = ro.value;
      if (ro.symbol == "K") khat[1][i] = ro.value;
    }
    const auto f = gmwm::fit(x, model, gmwm::Options{}, kRate);
    for (const auto& e : f.engineering) {
      const std::string code(f.model[e.component].code());
      if (code == "WN" && e.name == "noise_density") nhat[2][i] = e.value;
      if (code == "RW" && e.name == "rate_random_walk") khat[2][i] = e.value;
    }
  }
  auto add = [](Stats& s, double v, double truth) {
    if (std::isfinite(v)) {
      s.v.push_back(v / truth - 1);
    } else {
      ++s.missing;
    }
  };
  for (int m = 0; m < 3; ++m) {
    for (int r = 0; r < R; ++r) {
      add(cell.n[m], nhat[m][static_cast<std::size_t>(r)], kN);
      add(cell.k[m], khat[m][static_cast<std::size_t>(r)], kK);
    }
  }
  return cell;
}

std::string pct(double x) {
  std::ostringstream s;
  s.precision(3);
  s << 100 * x;
  return s.str();
}

TEST(AllanSlopeMc, SlopeMethodIsBiasedWhereProcessesOverlapGmwmIsNot) {
  const int R = replicates();
  const char* truths[] = {"WN(1e-6)+RW(1e-12)", "WN(1e-6)+RW(1e-12)+GM(beta=0.05,sigma2_gm=1e-8)"};
  const char* structures[] = {"WN+RW", "WN+RW+GM"};
  const char* labels[] = {"A: WN + RW", "B: WN + RW + GM(T_c 20 s)"};
  const char* methods[] = {"Allan slope (auto ranges)", "IEEE 952 read-off", "GMWM"};
  std::ostringstream table;
  table << "R = " << R << " replicates per row; relative bias and RMSE of N̂ and K̂ in %, "
        << "(missing: replicates without a range for the term)\n\n"
        << "| truth | N | method | bias N | RMSE N | bias K | RMSE K | missing N/K |\n"
        << "|---|---|---|---|---|---|---|---|\n";
  for (int t = 0; t < 2; ++t) {
    for (int ni = 0; ni < 2; ++ni) {
      const Cell c = run_cell(truths[t], structures[t], t, ni, kNs[ni], R);
      for (int m = 0; m < 3; ++m)
        table << "| " << labels[t] << " | " << kNs[ni] << " | " << methods[m] << " | "
              << pct(c.n[m].mean()) << " ± " << pct(c.n[m].se()) << " | " << pct(c.n[m].rmse())
              << " | " << pct(c.k[m].mean()) << " ± " << pct(c.k[m].se()) << " | "
              << pct(c.k[m].rmse()) << " | " << c.n[m].missing << "/" << c.k[m].missing << " |\n";
      // 1. GMWM consistent.
      EXPECT_LE(std::abs(c.n[2].mean()), 4 * c.n[2].se())
          << labels[t] << " N = " << kNs[ni] << ": GMWM N bias " << c.n[2].mean();
      if (ni == 1) {
        EXPECT_LE(std::abs(c.k[2].mean()), 4 * c.k[2].se())
            << labels[t] << ": GMWM K bias " << c.k[2].mean();
      }
      // 2. Slope method inconsistent under overlap.
      if (t == 1 && ni == 1) {
        ASSERT_GE(c.n[0].v.size(), 2u);
        EXPECT_GT(c.n[0].mean(), 4 * c.n[0].se())
            << "slope-method N bias " << c.n[0].mean() << " ± " << c.n[0].se();
      }
    }
  }
  std::cout << table.str();
  if (const char* path = std::getenv("LATENT_SLOPE_MC_TABLE")) std::ofstream(path) << table.str();
}

}  // namespace
