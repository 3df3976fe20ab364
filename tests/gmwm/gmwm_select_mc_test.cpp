// Monte Carlo evidence for issue 11 (model selection, MATHS 4.6). Three truths (1 Hz, per-sample
// parameters), each selected from a right-sized and a too-big maximal model:
//   T1  WN(1) + AR1(φ 0.9, σ² 0.1) + RW(1e-4)  (the course's example)   WN+AR1+RW | WN+2*AR1+RW
//   T2  WN(1) + RW(1e-5) + GM(β 0.1, σ² 0.5) + GM(β 0.005, σ² 0.5)      WN+RW+2*GM | WN+RW+DR+3*GM
//   T3  QN(1) + WN(1) + RW(1e-5) + DR(1e-4)                             QN+WN+RW+DR |
//   QN+WN+RW+DR+GM
// at N = 4e4 and 1e6, R series per (truth, N) (R = kR = 20 in CI; LATENT_SELECT_MC_R=<R> for the
// full-scale study of docs/validation.md, R ≥ 100), the same series for both maximal models.
// Seeds: 110000 + 1000·truth + 100·(N index) + r for r < 100, 2·10⁶ + 10⁵·truth + 10⁴·(N index)
// + r beyond. Each selection is ranked once (default SelectOptions: Ω diagonal two-step of the
// maximal fit, asymptotic optimism); both criteria choose from that one ranking.
// Outcomes: exact (the truth's components), underfit (some true component missing: a model with
// a slow AR1 standing in for the RW counts as missing the RW), overfit (the truth plus spare
// components).
//
// Assertions:
//  1. At N = 1e6 the underfit count of each criterion from each maximal model is at most
//     binomial_upper(R, 0.02, 0.01/12): the "at most 2 %" as a one-sided exact binomial
//     test with a 1 % family-wise false-alarm rate over the 12 cells of the requirement (R = 20:
//     ≤ 3 of 20; R = 100: ≤ 7 of 100). Before the stand-in rule (docs/gmwm.md) WVIC from a too-big
//     maximal model took a spare GM/AR1 standing in for the WN or the RW in 15–26 % of the series.
// LATENT_SELECT_MC_VERBOSE=1 prints, for every WVIC underfit, the top of its ranking and the
// truth's candidate (rank, eligibility, J-test, messages).
//  2. (AsymptoticAndBootstrapOptimismAgree) The asymptotic optimism agrees with the bootstrap
//     optimism (B = 100 series per replicate) of the truth's candidate in the right-sized ranking,
//     at N = 2e5, max(5, R/2) series per truth: their mean paired difference lies within 4
//     standard errors of 0 (SE from the paired differences; 4 SE: a two-sided normal tail of
//     6e-5 per truth). At N = 4e4 the asymptotic one exceeds the bootstrap by 6 % for T1 (a
//     finite-sample gap, 1.3 ± 0.2 over 5 series), which is why the check runs at 2e5.
// Set LATENT_SELECT_MC_TABLE=<file> to write the markdown tables to <file>.
#include <gtest/gtest.h>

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

#include "gmwm/select_internal.hpp"
#include "gmwm_test_util.hpp"
#include "latent/gmwm/select.hpp"
#include "testing/binomial.hpp"

namespace {

using latent::gmwm::Criterion;
using latent::gmwm::Selection;
using latent::gmwm::SelectOptions;
using latent::process::Model;

constexpr int kR = 20;
constexpr std::size_t kNs[] = {40000, 1000000};
constexpr std::size_t kOptN = 200000;  // series length of the optimism comparison

struct Truth {
  const char* label;
  const char* text;
  const char* right;
  const char* big;
};
constexpr Truth kTruths[] = {
    {"T1", "WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)", "WN+AR1+RW", "WN+2*AR1+RW"},
    {"T2", "WN(1)+RW(1e-5)+GM(beta=0.1,sigma2_gm=0.5)+GM(beta=0.005,sigma2_gm=0.5)", "WN+RW+2*GM",
     "WN+RW+DR+3*GM"},
    {"T3", "QN(1)+WN(1)+RW(1e-5)+DR(1e-4)", "QN+WN+RW+DR", "QN+WN+RW+DR+GM"},
};

int replicates() {
  const char* e = std::getenv("LATENT_SELECT_MC_R");
  return e ? std::max(1, std::atoi(e)) : kR;
}

std::uint64_t seed_of(int t, int ni, int r) {
  return r < 100 ? 110000u + 1000u * t + 100u * ni + r : 2000000u + 100000u * t + 10000u * ni + r;
}

// Multiset of codes.
std::map<std::string, int> codes(const Model& m) {
  std::map<std::string, int> c;
  for (std::size_t k = 0; k < m.size(); ++k) ++c[std::string(m[k].code())];
  return c;
}

enum Outcome { exact, underfit, overfit };
Outcome classify(const Model& selected, const Model& truth) {
  const auto s = codes(selected), t = codes(truth);
  for (const auto& [code, n] : t) {
    const auto it = s.find(code);
    if (it == s.end() || it->second < n) return underfit;
  }
  return s == t ? exact : overfit;
}

struct Cell {
  int n = 0, counts[2][3] = {};  // [criterion][outcome]
  double seconds = 0;
};

std::string pct(int k, int n) {
  std::ostringstream os;
  os.precision(3);
  os << 100.0 * k / std::max(n, 1) << " %";
  return os.str();
}

TEST(GmwmSelectMc, UnderfitIsRareAtLargeN) {
  const int R = replicates();
  const int bound = latent::testing::binomial_upper(R, 0.02, 0.01 / 12);
  std::map<std::string, Cell> cells;
  for (int t = 0; t < 3; ++t) {
    const Model truth = Model::parse(kTruths[t].text);
    for (int ni = 0; ni < 2; ++ni) {
      const std::size_t N = kNs[ni];
      for (int r = 0; r < R; ++r) {
        const auto x = latent::testing::simulate(kTruths[t].text, N, seed_of(t, ni, r));
        latent::SeriesView v;
        v.samples = x;
        for (int big = 0; big < 2; ++big) {
          const char* maximal = big ? kTruths[t].big : kTruths[t].right;
          SelectOptions o;
          o.fit.ci = latent::gmwm::Intervals::none;
          const auto t0 = std::chrono::steady_clock::now();
          const Selection s = latent::gmwm::select(v, Model::parse(maximal), o);
          auto& cell =
              cells[std::string(kTruths[t].label) + "|" + std::to_string(N) + "|" + maximal];
          cell.seconds +=
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          ++cell.n;
          const Outcome outcome = classify(s.candidates[s.selected].model, truth);
          ++cell.counts[0][outcome];
          if (outcome == underfit && std::getenv("LATENT_SELECT_MC_VERBOSE")) {
            // Which candidate took the truth's place, and why the truth's was not chosen.
            const auto& sel = s.candidates[s.selected];
            std::cerr << kTruths[t].label << " N " << N << " seed " << seed_of(t, ni, r) << " "
                      << maximal << ": selected " << sel.model.to_string() << " (" << sel.message
                      << ")\n";
            for (const auto& c : s.candidates)
              if (c.rank <= 8)
                std::cerr << "  rank " << c.rank << " " << c.text << ": " << c.parameters
                          << " parameters, " << latent::to_string(c.status) << ", eligible "
                          << c.eligible << ", J p " << c.j_test.p_value << " (" << c.message
                          << ")\n";
            for (const auto& c : s.candidates)
              if (latent::gmwm::structure_key(c.model) == latent::gmwm::structure_key(truth))
                std::cerr << "  truth's candidate: rank " << c.rank << ", eligible " << c.eligible
                          << ", " << latent::to_string(c.status) << ", WVIC − "
                          << "selected's " << c.criterion - sel.criterion << ", equivalent "
                          << c.equivalent << " (" << c.message << ")\n";
          }
          SelectOptions sa = o;
          sa.criterion = Criterion::smallest_adequate;
          std::string msg;
          const auto k = latent::gmwm::detail::choose_candidate(s.candidates, sa, msg);
          ++cell.counts[1][classify(s.candidates[k].model, truth)];
        }
      }
    }
  }
  std::ostringstream table;
  table << "| truth | N | maximal | selections | criterion | exact | underfit | overfit | s per "
           "selection |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, cell] : cells) {
    std::string label = key.substr(0, key.find('|'));
    const std::string rest = key.substr(key.find('|') + 1);
    const std::string n = rest.substr(0, rest.find('|'));
    const std::string maximal = rest.substr(rest.find('|') + 1);
    for (int c = 0; c < 2; ++c) {
      table << "| " << label << " | " << n << " | " << maximal << " | " << cell.n << " | "
            << (c ? "smallest-adequate" : "wvic") << " | " << pct(cell.counts[c][exact], cell.n)
            << " | " << pct(cell.counts[c][underfit], cell.n) << " | "
            << pct(cell.counts[c][overfit], cell.n) << " | " << cell.seconds / cell.n << " |\n";
      if (n == "1000000") {
        EXPECT_LE(cell.counts[c][underfit], bound)
            << key << " " << (c ? "smallest-adequate" : "wvic") << ": " << cell.counts[c][underfit]
            << " of " << cell.n << " underfit (bound " << bound << ")";
      }
    }
  }
  std::cout << table.str();
  if (const char* f = std::getenv("LATENT_SELECT_MC_TABLE")) {
    std::ofstream out(f);
    out << "Selection outcomes (R = " << R << " series per truth and N):\n\n" << table.str();
  }
}

TEST(GmwmSelectMc, AsymptoticAndBootstrapOptimismAgree) {
  const int R = std::max(5, replicates() / 2);
  const std::size_t N = kOptN;
  std::ostringstream opt_table;
  opt_table << "| truth | N | replicates | mean asymptotic optimism | mean bootstrap optimism | "
               "mean difference ± SE |\n|---|---|---|---|---|---|\n";
  for (int t = 0; t < 3; ++t) {
    const Model truth = Model::parse(kTruths[t].text);
    const auto key = latent::gmwm::structure_key(truth);
    std::vector<double> d_opt, a_opt, b_opt;
    for (int r = 0; r < R; ++r) {
      const auto x = latent::testing::simulate(kTruths[t].text, N, 3000000u + 10000u * t + r);
      latent::SeriesView v;
      v.samples = x;
      SelectOptions o;
      o.fit.ci = latent::gmwm::Intervals::none;
      o.fit.seed = 3000000u + 10000u * t + r;
      const Selection s = latent::gmwm::select(v, Model::parse(kTruths[t].right), o);
      o.optimism = latent::gmwm::Optimism::bootstrap;
      o.optimism_replicates = 100;
      const Selection sb = latent::gmwm::select(v, Model::parse(kTruths[t].right), o);
      double a = NAN, b = NAN;
      for (const auto& c : s.candidates)
        if (latent::gmwm::structure_key(c.model) == key) a = c.optimism;
      for (const auto& c : sb.candidates)
        if (latent::gmwm::structure_key(c.model) == key) b = c.optimism;
      a_opt.push_back(a);
      b_opt.push_back(b);
      d_opt.push_back(a - b);
    }
    const double n = static_cast<double>(d_opt.size());
    double md = 0, ma = 0, mb = 0, ss = 0;
    for (std::size_t i = 0; i < d_opt.size(); ++i) {
      md += d_opt[i] / n;
      ma += a_opt[i] / n;
      mb += b_opt[i] / n;
    }
    for (const double d : d_opt) ss += (d - md) * (d - md);
    const double se = std::sqrt(ss / std::max(n - 1, 1.0) / n);
    opt_table << "| " << kTruths[t].label << " | " << N << " | " << d_opt.size() << " | " << ma
              << " | " << mb << " | " << md << " ± " << se << " |\n";
    EXPECT_LE(std::abs(md), 4 * se + 1e-12)
        << kTruths[t].label << ": asymptotic " << ma << " vs bootstrap " << mb;
  }
  std::cout << opt_table.str();
  if (const char* f = std::getenv("LATENT_SELECT_MC_OPT_TABLE")) {
    std::ofstream out(f);
    out << "Optimism of the truth's candidate, asymptotic vs bootstrap (B = 100):\n\n"
        << opt_table.str();
  }
}

}  // namespace
