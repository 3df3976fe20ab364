// Total, modified total, time total, Hadamard total, Theo1, MTIE and TIE rms against Stable32
// (../shared/data/stable32, manifest.json): every table of these statistics. Tolerances from
// stable32/README.md and the manifest: deviations 1e-4 relative (5 printed digits), n exactly
// (Theo1: 5e-5 relative, printed with 5 digits), intervals at the manifest's tolerance_ci_rel
// (1e-3 unless it says otherwise) with Stable32's own α, and α identified as Stable32 did.
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "latent/variance/allan_variance.hpp"
#include "reference_io.hpp"
#include "testing/shared_data.hpp"

namespace lv = latent::variance;
namespace lt = latent::testing;

namespace {

struct Kind {
  lv::AllanType type;
  bool time;  // TTOT = τ·MTOT/√3
};

const std::map<std::string, Kind>& kinds() {
  static const std::map<std::string, Kind> k{
      {"totdev", {lv::AllanType::total, false}},
      {"mtotdev", {lv::AllanType::modified_total, false}},
      {"ttotdev", {lv::AllanType::modified_total, true}},
      {"htotdev", {lv::AllanType::hadamard_total, false}},
      {"theo1", {lv::AllanType::theo1, false}},
      {"mtie", {lv::AllanType::mtie, false}},
      {"tierms", {lv::AllanType::tie_rms, false}},
  };
  return k;
}

using Case = lt::Stable32Case;

std::vector<Case> cases(const std::filesystem::path& dir) {
  return lt::stable32_cases(dir, [](const std::string& s) { return kinds().count(s) > 0; });
}

// Stable32 options the manifest names as known differences (not errors): the factor by which its
// printed deviation differs from the plain statistic, per row. The bias-corrected Mod Totvar
// tables divide by the bias of the α Stable32 identified at that row (the manifest says 0.73 on
// every row; that holds for its α = 0 rows, and its α = 1 rows, AF 69–71 and others, need 0.83):
// the Mod Totvar bias factors of SP 1065, 0.94 0.83 0.73 0.70 0.69 for α = 2 … −2.
double stable32_factor(const std::string& file, long long af, int alpha) {
  if (file == "phasedat/phase_dat_mtotdev.txt" || file == "phasedat/phase_dat_ttotdev_all.txt") {
    constexpr double bias[] = {0.69, 0.70, 0.73, 0.83, 0.94};
    return 1.0 / std::sqrt(bias[alpha + 2]);
  }
  if (file == "phasedat/phase_dat_htotdev_octave.txt") return af >= 2 ? 1.0 / std::sqrt(0.995) : 1;
  if (file == "phasedat/phase_dat_theo1.txt") return std::sqrt(1.0 / 1.659);  // "Alpha = 1"
  return 1.0;
}

lv::AllanResult run(const Case& c, const std::vector<double>& data,
                    const std::vector<std::int64_t>& m, std::optional<int> alpha, bool intervals) {
  const Kind k = kinds().at(c.statistic);
  lv::AllanOptions o;
  o.type = k.type;
  o.taus.kind = lv::TauGridKind::explicit_m;
  o.taus.m = m;
  o.intervals = intervals;
  o.noise_alpha = alpha;
  auto r = c.data_type == "phase" ? lv::allan_variance_phase(data, c.tau0, o)
                                  : lv::allan_variance(data, 1.0 / c.tau0, o);
  return k.time ? lv::time_deviation(r) : r;
}

}  // namespace

TEST(Stable32TotalReference, DeviationsAndCounts) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto dir = shared / "stable32";
  int n_sets = 0, n_rows = 0;
  for (const auto& c : cases(dir)) {
    SCOPED_TRACE(c.result_file);
    const auto data = lt::read_column(dir / c.data);
    const auto rows = lt::read_stable32(dir / c.result_file);
    ASSERT_FALSE(rows.empty());
    std::vector<std::int64_t> m;
    for (const auto& r : rows) m.push_back(r.af);
    const auto res = run(c, data, m, std::nullopt, false);
    ASSERT_EQ(res.m.size(), rows.size());
    const bool theo = c.statistic == "theo1";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double f = stable32_factor(c.result_file, rows[i].af, rows[i].alpha);
      EXPECT_NEAR(res.deviation[i] * f / rows[i].sigma, 1.0, 1e-4) << "AF " << rows[i].af;
      if (theo) {
        EXPECT_NEAR(double(res.n_terms[i]) / double(rows[i].n), 1.0, 5e-5) << "AF " << rows[i].af;
      } else {
        EXPECT_EQ(res.n_terms[i], rows[i].n) << "AF " << rows[i].af;
      }
      EXPECT_NEAR(res.tau_s[i] / rows[i].tau, 1.0, 1e-4) << "AF " << rows[i].af;
      ++n_rows;
    }
    ++n_sets;
  }
  // The totdev (5), mtotdev (4), ttotdev (3), htotdev (2), theo1 (3), mtie (1) and tierms (2)
  // entries of manifest.json.
  EXPECT_EQ(n_sets, 20);
  RecordProperty("rows", n_rows);
}

namespace {

// With automatic identification, rows where fewer than 8 cluster means remain (N/m < 8) are not
// compared: Stable32's few-point rule is not documented well enough to reproduce (as in
// stable32_reference_test.cpp). Six rows: Keysight AF 8192 and 16384, GPS AF 32768 and 65536
// (where our B1 ratio picks another α) and phase.dat AF 128 and 256 (where it agrees).
bool few_points(const Case& c, std::size_t n_data, long long af) {
  return static_cast<double>(n_data) / static_cast<double>(af) < 8.0 && c.statistic == "totdev";
}

// Every totdev row with an interval (the other statistics of this file have none in latent yet),
// with Stable32's α; then with α identified by us, which must be Stable32's. Returns the rows
// compared (a misparsed column cannot pass vacuously).
int check_intervals(const std::filesystem::path& dir, bool identify) {
  int compared = 0;
  for (const auto& c : cases(dir)) {
    if (c.statistic != "totdev") continue;
    SCOPED_TRACE(c.result_file);
    const auto data = lt::read_column(dir / c.data);
    const auto rows = lt::read_stable32(dir / c.result_file);
    std::vector<std::int64_t> ms;
    for (const auto& r : rows) ms.push_back(r.af);
    const auto all = identify ? run(c, data, ms, std::nullopt, true) : lv::AllanResult{};
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& row = rows[i];
      if (row.min_sigma <= 0) continue;
      if (identify && few_points(c, data.size(), row.af)) continue;
      const double f = stable32_factor(c.result_file, row.af, row.alpha);
      const auto one = identify ? all : run(c, data, {row.af}, row.alpha, true);
      const std::size_t k = identify ? i : 0;
      if (identify) {
        EXPECT_EQ(one.alpha[k], row.alpha) << "AF " << row.af;
      }
      EXPECT_NEAR(one.dev_low[k] * f / row.min_sigma, 1.0, c.ci_tol)
          << "AF " << row.af << " alpha " << row.alpha << " edf " << one.edf[k];
      EXPECT_NEAR(one.dev_high[k] * f / row.max_sigma, 1.0, c.ci_tol)
          << "AF " << row.af << " alpha " << row.alpha << " edf " << one.edf[k];
      ++compared;
    }
  }
  return compared;
}

}  // namespace

TEST(Stable32TotalReference, IntervalsWithStable32Alpha) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  // 41 totdev rows with intervals: 9 phase.dat octave, 17 GPS octave, 15 Keysight (counted from
  // the files).
  EXPECT_EQ(check_intervals(shared / "stable32", false), 41);
}

TEST(Stable32TotalReference, AutomaticNoiseIdentification) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  EXPECT_EQ(check_intervals(shared / "stable32", true), 41 - 6);
}
