// Monte Carlo coverage of latent allan's EDF intervals (issue 16) for the five power-law noises of
// frequency-stability analysis, per statistic and averaging factor.
//
// Noises (τ₀ = 1 s, unit variance), as the series latent allan is given:
//   α = +2 white PM:   phase x = WN(σ² = 1)          (allan_variance_phase)
//   α = +1 flicker PM: phase x = FL(σ² = 1)          (phase; FL: docs/processes.md)
//   α =  0 white FM:   frequency y = WN(σ² = 1)      (allan_variance)
//   α = −1 flicker FM: frequency y = FL(σ² = 1)
//   α = −2 RW FM:      frequency y = RW(γ² = 1)
// N = 8192 points, seeds Model::simulate(16·10⁶ + 10⁴·noise + r), R replicates per noise
// (LATENT_ALLAN_MC_R, default kDefaultR = 200, the minimum).
//
// Statistics with intervals: overlapping and non-overlapping Allan, modified Allan, overlapping and
// non-overlapping Hadamard, at m = 1, 4, 16, 64, 256; confidence 0.95; with the noise identified
// per τ (latent allan's default, as Stable32) and with α given (AllanOptions::noise_alpha): the
// second isolates the EDF model, the first adds the identification.
//
// The truth. Each statistic is the mean of squared linear combinations c·x of the phase points
// (AVAR: c = (1, −2, 1) at 0, m, 2m over 2τ²; MVAR: the m shifted second differences summed, over
// 2m²τ²; HVAR: (−1, 3, −3, 1) at 0, m, 2m, 3m over 6τ²), Σc = 0 and Σc·i = 0. For a phase process
// with stationary increments, E(c·x)² = −Σ_ij c_i c_j g_x(|i − j|), g_x its semivariogram
// (Model::semivariogram); for frequency data x_i = Σ_{k<i} y_k, so c·x = b·y with b_k = Σ_{i>k} c_i
// (Σb = 0) and E(b·y)² = −Σ b_k b_l g_y(|k − l|). Every term has that expectation, so it is the
// statistic's exact mean (overlapping or not); the deviation's truth is its square root.
//
// Checks. (1) The means: over R replicates the mean of σ̂² is within z·sd/√R of the truth (the
// estimators are unbiased: this checks the truth formula, the simulation and the statistic at
// once). (2) The coverage table (docs/validation.md) — the finding, with the EDF model explaining
// departures. Asserted (3): with α given, the coverage of every cell whose EDF is ≥ 10 is at least
// the lower end of the exact binomial band of R at the nominal 0.95 — the EDF models (Greenhall &
// Riley) are derived for these noises and estimators, so only a too-small EDF (an interval too
// narrow) can fail there; wider intervals (EDF underestimated) are reported, not failed. Bonferroni
// over every check of (1) and (3): 1 % family-wise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "latent/core/distributions.hpp"
#include "latent/process/model.hpp"
#include "latent/variance/allan_variance.hpp"
#include "testing/binomial.hpp"

namespace latent::variance {
namespace {

constexpr int kDefaultR = 200;
constexpr int kN = 8192;
constexpr double kConfidence = 0.95;
constexpr std::int64_t kM[] = {1, 4, 16, 64, 256};

struct Noise {
  const char* label;
  int alpha;
  const char* model;
  bool phase;
};
constexpr Noise kNoises[] = {
    {"white PM (α = 2)", 2, "WN(sigma2=1)", true},
    {"flicker PM (α = 1)", 1, "FL(sigma2=1)", true},
    {"white FM (α = 0)", 0, "WN(sigma2=1)", false},
    {"flicker FM (α = −1)", -1, "FL(sigma2=1)", false},
    {"RW FM (α = −2)", -2, "RW(gamma2=1)", false},
};

struct Stat {
  const char* label;
  AllanType type;
};
constexpr Stat kStats[] = {
    {"overlapping Allan", AllanType::overlapping},
    {"non-overlapping Allan", AllanType::non_overlapping},
    {"modified Allan", AllanType::modified},
    {"overlapping Hadamard", AllanType::hadamard},
    {"non-overlapping Hadamard", AllanType::hadamard_non_overlapping},
};

int replicates() {
  if (const char* e = std::getenv("LATENT_ALLAN_MC_R")) return std::max(20, std::atoi(e));
  return kDefaultR;
}

// The phase coefficients of one term and its normalisation (σ² = E(c·x)² / norm), τ₀ = 1.
std::vector<double> coefficients(AllanType t, std::int64_t m, double& norm) {
  const auto mm = static_cast<std::size_t>(m);
  const double tau = static_cast<double>(m);
  std::vector<double> c;
  if (t == AllanType::overlapping || t == AllanType::non_overlapping) {
    c.assign(2 * mm + 1, 0.0);
    c[0] = 1;
    c[mm] = -2;
    c[2 * mm] = 1;
    norm = 2 * tau * tau;
  } else if (t == AllanType::modified) {
    c.assign(3 * mm, 0.0);
    for (std::size_t j = 0; j < mm; ++j) {
      c[j] += 1;
      c[j + mm] -= 2;
      c[j + 2 * mm] += 1;
    }
    norm = 2 * tau * tau * tau * tau;  // 2 m² τ²
  } else {
    c.assign(3 * mm + 1, 0.0);
    c[0] = -1;
    c[mm] = 3;
    c[2 * mm] = -3;
    c[3 * mm] = 1;
    norm = 6 * tau * tau;
  }
  return c;
}

// E σ̂² for the noise (exact; header).
double truth(const Noise& noise, AllanType t, std::int64_t m) {
  double norm = 1.0;
  std::vector<double> w = coefficients(t, m, norm);
  if (!noise.phase) {  // on y: b_k = Σ_{i>k} c_i
    std::vector<double> b(w.size() - 1, 0.0);
    double s = 0.0;
    for (std::size_t k = w.size() - 1; k-- > 0;) {
      s += w[k + 1];
      b[k] = s;
    }
    w = b;
  }
  std::vector<double> g(w.size());
  process::Model::parse(noise.model).semivariogram(g);
  double e = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t j = 0; j < w.size(); ++j) e -= w[i] * w[j] * g[i > j ? i - j : j - i];
  return e / norm;
}

struct Cell {
  int covered_identified = 0, covered_given = 0;
  double sum = 0, sum2 = 0, edf_given = 0;
  int used = 0;
};

TEST(AllanIntervalCoverage, FivePowerLawNoisesEveryStatistic) {
  const int R = replicates();
  constexpr int kNS = std::size(kNoises), kST = std::size(kStats), kTM = std::size(kM);
  std::vector<Cell> cells(kNS * kST * kTM);
  auto at = [&](int n, int s, int t) -> Cell& { return cells[(n * kST + s) * kTM + t]; };
  std::vector<double> truths(cells.size());
  for (int n = 0; n < kNS; ++n)
    for (int s = 0; s < kST; ++s)
      for (int t = 0; t < kTM; ++t)
        truths[(n * kST + s) * kTM + t] = truth(kNoises[n], kStats[s].type, kM[t]);

  for (int n = 0; n < kNS; ++n) {
    const auto model = process::Model::parse(kNoises[n].model);
    std::vector<std::vector<Cell>> part(static_cast<std::size_t>(R));
#pragma omp parallel for schedule(dynamic, 4)
    for (int r = 0; r < R; ++r) {
      std::vector<double> v(kN);
      model.simulate(
          16'000'000ull + 10'000ull * static_cast<unsigned>(n) + static_cast<unsigned>(r), v);
      auto& mine = part[static_cast<std::size_t>(r)];
      mine.assign(kST * kTM, Cell{});
      for (int s = 0; s < kST; ++s) {
        AllanOptions o;
        o.type = kStats[s].type;
        o.taus.kind = TauGridKind::explicit_m;
        o.taus.m.assign(std::begin(kM), std::end(kM));
        o.confidence = kConfidence;
        AllanResult id, given;
        const auto run = [&](const AllanOptions& opt) {
          return kNoises[n].phase ? allan_variance_phase(v, 1.0, opt) : allan_variance(v, 1.0, opt);
        };
        id = run(o);
        o.noise_alpha = kNoises[n].alpha;
        given = run(o);
        for (int t = 0; t < kTM; ++t) {
          const auto k =
              static_cast<std::size_t>(std::find(id.m.begin(), id.m.end(), kM[t]) - id.m.begin());
          if (k >= id.m.size()) continue;
          const double dev = std::sqrt(truths[(n * kST + s) * kTM + t]);
          Cell& c = mine[static_cast<std::size_t>(s * kTM + t)];
          c.used = 1;
          c.sum = id.variance[static_cast<Eigen::Index>(k)];
          c.covered_identified = id.dev_low[static_cast<Eigen::Index>(k)] <= dev &&
                                 dev <= id.dev_high[static_cast<Eigen::Index>(k)];
          c.covered_given = given.dev_low[static_cast<Eigen::Index>(k)] <= dev &&
                            dev <= given.dev_high[static_cast<Eigen::Index>(k)];
          c.edf_given = given.edf[static_cast<Eigen::Index>(k)];
        }
      }
    }
    for (int r = 0; r < R; ++r)
      for (int s = 0; s < kST; ++s)
        for (int t = 0; t < kTM; ++t) {
          const Cell& c = part[static_cast<std::size_t>(r)][static_cast<std::size_t>(s * kTM + t)];
          if (!c.used) continue;
          Cell& a = at(n, s, t);
          ++a.used;
          a.sum += c.sum;
          a.sum2 += c.sum * c.sum;
          a.covered_identified += c.covered_identified;
          a.covered_given += c.covered_given;
          a.edf_given += c.edf_given / R;
        }
  }

  // Checks (header): (1) means, (3) coverage with α given where EDF ≥ 10.
  int checks = 0;
  for (const Cell& c : cells)
    if (c.used == R) checks += 1 + (c.edf_given >= 10 ? 1 : 0);
  const double a = 0.01 / checks;
  const double z = normal_quantile(1.0 - a / 2.0);
  const auto [lo, hi] = latent::testing::binomial_band(R, kConfidence, a);
  (void)hi;

  std::ostringstream table;
  table << "R = " << R << " replicates of N = " << kN << " points per noise; 95 % intervals; "
        << "coverage with the noise identified per τ / with α given; mean EDF (α given); exact "
        << "binomial lower bound " << lo << " of " << R << " (Bonferroni over " << checks
        << " checks); '–' where m is beyond the statistic's stop ratio.\n\n";
  table << "| noise | statistic |";
  for (auto m : kM) table << " m = " << m << " |";
  table << "\n|---|---|";
  for (std::size_t t = 0; t < std::size(kM); ++t) table << "---|";
  table << "\n";
  for (int n = 0; n < kNS; ++n)
    for (int s = 0; s < kST; ++s) {
      table << "| " << kNoises[n].label << " | " << kStats[s].label << " |";
      for (int t = 0; t < kTM; ++t) {
        const Cell& c = at(n, s, t);
        if (c.used < R) {
          table << " – |";
          continue;
        }
        std::ostringstream cell;
        cell.precision(3);
        cell << double(c.covered_identified) / R << " / " << double(c.covered_given) / R << " ("
             << std::lround(c.edf_given) << ")";
        table << " " << cell.str() << " |";
        const double tr = truths[(n * kST + s) * kTM + t];
        const double mean = c.sum / R;
        const double sd = std::sqrt(std::max(0.0, c.sum2 / R - mean * mean) * R / (R - 1));
        EXPECT_LE(std::abs(mean - tr), z * sd / std::sqrt(double(R)))
            << kNoises[n].label << ", " << kStats[s].label << ", m = " << kM[t] << ": mean " << mean
            << ", truth " << tr;
        if (c.edf_given >= 10) {
          EXPECT_GE(c.covered_given, lo)
              << kNoises[n].label << ", " << kStats[s].label << ", m = " << kM[t]
              << " (α given, EDF " << c.edf_given << ")";
        }
      }
      table << "\n";
    }
  std::cout << table.str() << std::flush;
  if (const char* f = std::getenv("LATENT_ALLAN_MC_TABLE")) std::ofstream(f) << table.str();
}

}  // namespace
}  // namespace latent::variance
