// Wavelet and Allan variances against the established R packages (wv 0.1.3, avar 0.1.2) on the
// series of ../shared/data/reference and the ADIS16405 recording (../shared/data/wv_av_tables).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "latent/core/distributions.hpp"
#include "latent/variance/allan_variance.hpp"
#include "latent/variance/wavelet_variance.hpp"
#include "reference_io.hpp"
#include "testing/shared_data.hpp"

namespace lv = latent::variance;
namespace lt = latent::testing;

namespace {

const char* kSets[] = {"sim1_wn_ar1", "sim3_qn_wn_rw_dr"};

struct WvTable {
  std::vector<double> scale, variance, low, high;
};
WvTable read_wv(const std::filesystem::path& p) {
  return {lt::read_column(p, 0, 1), lt::read_column(p, 1, 1), lt::read_column(p, 2, 1),
          lt::read_column(p, 3, 1)};
}

// The DEFECTIVE efficiency of MATHS §9, derived here independently of the library: the same
// biweight-scale efficiency (E[χ'Z])²/(2 Var χ), χ = ψ², but with +8 instead of −8 on the a⁹
// term of E[χ²] = c⁴ E[a²(1 − a)⁸; |Z| ≤ c], a = Z²/c². Moments by composite Simpson on [0, c].
double defective_efficiency(double c) {
  auto moment = [&](int k) {  // E[a^k; |Z| ≤ c]
    const int n = 4000;
    const double h = c / n;
    double s = 0;
    for (int i = 0; i <= n; ++i) {
      const double z = i * h;
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      s += w * std::pow(z * z / (c * c), k) * std::exp(-0.5 * z * z);
    }
    return 2.0 * s * h / 3.0 / std::sqrt(2.0 * M_PI);
  };
  double A[11];
  for (int k = 0; k < 11; ++k) A[k] = moment(k);
  const double m = A[1] - 4 * A[2] + 6 * A[3] - 4 * A[4] + A[5];
  const double m2 = A[2] - 8 * A[3] + 28 * A[4] - 56 * A[5] + 70 * A[6] - 56 * A[7] + 28 * A[8] +
                    8 * A[9] /* the defect: −8 */ + A[10];
  const double g = 2 * A[1] - 16 * A[2] + 36 * A[3] - 32 * A[4] + 10 * A[5];
  return g * g / (2.0 * (m2 - m * m));
}

double defective_tuning_constant(double eff) {
  double lo = 2.0, hi = 20.0;  // the defective efficiency increases with c on this bracket
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (defective_efficiency(mid) < eff ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(RPackagesReference, ClassicalWaveletVarianceAndInterval) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  for (const char* set : kSets) {
    SCOPED_TRACE(set);
    const auto dir = shared / "reference" / set;
    const auto x = lt::read_column(dir / "series_x.csv.gz", 0, 1);
    ASSERT_EQ(x.size(), 100000u);
    const auto ref = read_wv(dir / "wvar_default.csv");
    const auto wv = lv::wavelet_variance(x);
    ASSERT_EQ(wv.levels(), static_cast<int>(ref.scale.size()));  // J = ⌊log₂N⌋ − 1 = 15
    for (int j = 0; j < wv.levels(); ++j) {
      // README: a correct classical implementation agrees to ~1e-10 relative, and so do the η₃
      // bounds (wv computes them as η ν̂²/χ²_η(1 − α/2), η ν̂²/χ²_η(α/2), η = max(M/2^j, 1)).
      EXPECT_EQ(wv.scales[j], ref.scale[j]);
      EXPECT_NEAR(wv.variance[j] / ref.variance[j], 1.0, 1e-10) << "level " << j + 1;
      EXPECT_NEAR(wv.ci_low[j] / ref.low[j], 1.0, 1e-10) << "level " << j + 1;
      EXPECT_NEAR(wv.ci_high[j] / ref.high[j], 1.0, 1e-10) << "level " << j + 1;
    }
  }
}

TEST(RPackagesReference, RobustWaveletVarianceDiffersByTheDefectiveConstant) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const double c_def = defective_tuning_constant(0.6);
  // The defective formula asks c ≈ 4.97 for "0.6", whose true efficiency is ≈ 0.73 (MATHS §9).
  EXPECT_NEAR(c_def, 4.9734, 1e-3);
  EXPECT_NEAR(lv::biweight_scale_efficiency(c_def), 0.727, 1e-3);
  for (const char* set : kSets) {
    SCOPED_TRACE(set);
    const auto dir = shared / "reference" / set;
    const auto x = lt::read_column(dir / "series_x.csv.gz", 0, 1);
    const auto ref = read_wv(dir / "wvar_robust_eff0.6.csv");
    lv::WaveletVarianceOptions def;
    def.robust = true;
    def.tuning_constant = c_def;
    const auto with_defect = lv::wavelet_variance(x, def);
    lv::WaveletVarianceOptions ours;
    ours.robust = true;  // efficiency 0.6, correct c ≈ 4.400
    const auto correct = lv::wavelet_variance(x, ours);
    EXPECT_NEAR(correct.tuning_constant, 4.400, 5e-4);
    // Levels where wv's solver converged to the consistent root (all but the last two of sim3).
    const int agree = std::string(set) == "sim3_qn_wn_rw_dr" ? 13 : correct.levels();
    double max_rel_def = 0, max_rel_ours = 0;
    for (int j = 0; j < agree; ++j) {
      max_rel_def = std::max(max_rel_def, std::abs(with_defect.variance[j] / ref.variance[j] - 1));
      max_rel_ours = std::max(max_rel_ours, std::abs(correct.variance[j] / ref.variance[j] - 1));
      // wv inflates the η₃ half-widths by 1/√(requested eff = 0.6), not by the delivered
      // efficiency; reproduced here from the classical η₃ bounds.
      const double eta = with_defect.edf[j];
      const double lo_rel = eta / latent::chi2_quantile(0.975, eta);
      const double hi_rel = eta / latent::chi2_quantile(0.025, eta);
      const double v = with_defect.variance[j];
      EXPECT_NEAR(v * (1 - (1 - lo_rel) / std::sqrt(0.6)) / ref.low[j], 1.0, 1e-5) << j + 1;
      EXPECT_NEAR(v * (1 + (hi_rel - 1) / std::sqrt(0.6)) / ref.high[j], 1.0, 1e-5) << j + 1;
    }
    // The explanation: the defective constant reproduces wv's robust WV to wv's own solver
    // tolerance (measured 5.2e-6 relative; bound 1e-5), the correct constant gives another
    // estimate.
    EXPECT_LT(max_rel_def, 1e-5);
    EXPECT_GT(max_rel_ours, 1e-4);
    if (agree < correct.levels()) {
      // sim3 levels 14–15 (RW + drift dominate, ~3 independent coefficients): the biweight scale
      // equation has two roots. Ours is the root on the decreasing branch (consistent one);
      // wv's level-15 value is the other, lower root, and its level-14 value is no root at all
      // (not converged). Checked from the coefficients computed by definition.
      std::vector<long double> cs(x.size() + 1, 0);
      for (std::size_t i = 0; i < x.size(); ++i) cs[i + 1] = cs[i] + x[i];
      const double c = c_def;
      const double delta = lv::biweight_consistency_constant(c) / (c * c);
      auto g = [&](int level, double variance) {
        const std::size_t tau = std::size_t{1} << level, m = tau / 2;
        const double sc = std::sqrt(variance);
        double acc = 0;
        std::size_t cnt = 0;
        for (std::size_t t = tau - 1; t < x.size(); ++t, ++cnt) {
          const double w =
              static_cast<double>((cs[t + 1] - 2 * cs[t + 1 - m] + cs[t + 1 - tau]) / tau);
          const double a = (w / sc / c) * (w / sc / c);
          if (a < 1) acc += a * std::pow(1 - a, 4);
        }
        return acc / static_cast<double>(cnt) - delta;
      };
      for (int level : {14, 15}) {
        const double ours_v = with_defect.variance[level - 1];
        EXPECT_GT(g(level, ours_v * 0.98), 0) << level;  // decreasing through 0 at ours
        EXPECT_LT(g(level, ours_v * 1.02), 0) << level;
      }
      EXPECT_NEAR(g(15, ref.variance[14]), 0.0, 1e-5);     // wv's level 15: the lower root
      EXPECT_GT(g(15, ref.variance[14] * 1.02), 0);        // … on the increasing branch
      EXPECT_GT(std::abs(g(14, ref.variance[13])), 5e-3);  // wv's level 14: not a root
    }
    RecordProperty(std::string(set) + "_max_rel_ours", std::to_string(max_rel_ours));
  }
}

TEST(RPackagesReference, AllanVarianceOffByOneExplained) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  for (const char* set : kSets) {
    SCOPED_TRACE(set);
    const auto dir = shared / "reference" / set;
    const auto y = lt::read_column(dir / "series_x.csv.gz", 0, 1);
    const auto n = static_cast<std::int64_t>(y.size());
    const auto mo_m = lt::read_column(dir / "avar_mo.csv", 1, 1);
    const auto mo = lt::read_column(dir / "avar_mo.csv", 2, 1);
    const auto to = lt::read_column(dir / "avar_to.csv", 2, 1);
    lv::AllanOptions o;
    o.intervals = false;
    o.taus.kind = lv::TauGridKind::explicit_m;
    for (double m : mo_m) o.taus.m.push_back(static_cast<std::int64_t>(m));
    const auto ours = lv::allan_variance(y, 1.0, o);
    o.type = lv::AllanType::non_overlapping;
    const auto ours_no = lv::allan_variance(y, 1.0, o);
    ASSERT_EQ(ours.m.size(), mo.size());
    std::vector<long double> cs(y.size() + 1, 0);
    for (std::size_t i = 0; i < y.size(); ++i) cs[i + 1] = cs[i] + y[i];
    for (std::size_t i = 0; i < mo.size(); ++i) {
      const std::int64_t m = ours.m[i];
      auto mean = [&](std::int64_t k) { return (cs[k + m] - cs[k]) / m; };  // ȳ at start k
      // avar "mo": sum over k = 0..N−2m−1 (the last difference, k = N − 2m, omitted) divided by
      // the full count 2(N − 2m + 1) (MATHS §9). Reproduced here:
      const std::int64_t terms = n - 2 * m + 1;
      long double s = 0;
      for (std::int64_t k = 0; k + 1 < terms; ++k) s += std::pow(mean(k + m) - mean(k), 2);
      const double r_mo = static_cast<double>(s / (2.0L * terms));
      EXPECT_NEAR(r_mo / mo[i], 1.0, 1e-10) << "m " << m;
      // Ours has all terms: it exceeds theirs by exactly the omitted term / (2 terms).
      const double omitted =
          static_cast<double>(std::pow(mean(terms - 1 + m) - mean(terms - 1), 2) / (2.0L * terms));
      EXPECT_NEAR((ours.variance[i] - mo[i]) / omitted, 1.0, 1e-6) << "m " << m;
      // avar "to": disjoint pairs of clusters only, (1,2), (3,4), … (MATHS §9), reproduced;
      // ours uses every consecutive pair (1,2), (2,3), … and so differs.
      const std::int64_t k_clusters = n / m;
      long double st = 0;
      std::int64_t pairs = 0;
      for (std::int64_t p = 0; p + 1 < k_clusters; p += 2, ++pairs)
        st += std::pow(mean((p + 1) * m) - mean(p * m), 2);
      EXPECT_NEAR(static_cast<double>(st / (2.0L * pairs)) / to[i], 1.0, 1e-10) << "m " << m;
      long double sa = 0;
      for (std::int64_t p = 0; p + 1 < k_clusters; ++p)
        sa += std::pow(mean((p + 1) * m) - mean(p * m), 2);
      EXPECT_NEAR(ours_no.variance[i] / static_cast<double>(sa / (2.0L * (k_clusters - 1))), 1.0,
                  1e-10)
          << "m " << m;
    }
  }
}

TEST(RPackagesReference, Adis16405RealDataWaveletVariance) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  const auto table = shared / "wv_av_tables" / "wv_pkg_imu_wv.csv";
  const auto lines = lt::read_lines(table);
  const char* channels[] = {"Gyro. X", "Gyro. Y", "Gyro. Z", "Accel. X", "Accel. Y", "Accel. Z"};
  const auto cols = lt::read_columns(shared / "imu/adis16405/adis16405_imu1_100Hz.csv.gz", 6, 1);
  for (int c = 0; c < 6; ++c) {
    SCOPED_TRACE(channels[c]);
    const auto& x = cols[c];
    ASSERT_EQ(x.size(), 1000000u);
    const auto wv = lv::wavelet_variance(x, {}, 100.0);
    std::vector<std::vector<double>> rows;
    const std::string key = std::string("\"ADIS 16405 IMU 100 Hz\",\"") + channels[c] + "\"";
    for (const auto& l : lines) {
      if (l.rfind(key, 0) != 0) continue;
      std::vector<double> v;
      std::size_t pos = key.size();
      while (pos < l.size()) {
        ++pos;  // comma
        v.push_back(std::strtod(l.c_str() + pos, nullptr));
        pos = l.find(',', pos);
        if (pos == std::string::npos) break;
      }
      rows.push_back(v);  // freq, N, scale [s], variance, ci_low, ci_high
    }
    ASSERT_EQ(rows.size(), 18u);
    {
      long double acc = 0;  // level 1 by definition, in extended precision
      for (std::size_t t = 1; t < x.size(); ++t) {
        const long double w = (static_cast<long double>(x[t]) - x[t - 1]) / 2;
        acc += w * w;
      }
      EXPECT_NEAR(wv.variance[0] / static_cast<double>(acc / (x.size() - 1)), 1.0, 1e-14);
    }
    ASSERT_EQ(wv.levels(), 18);
    for (int j = 0; j < 18; ++j) {
      EXPECT_NEAR(wv.scales[j] / wv.rate_hz, rows[j][2], 1e-12);
      // README says "to ~1e-15"; measured: wv's own values carry up to 1.22e-11 relative rounding
      // error (ours agree with a long-double/__float128 evaluation of the definition to ~2e-16,
      // checked at levels 1–8 during development, and below at level 1), so the bound is 2e-11.
      EXPECT_NEAR(wv.variance[j] / rows[j][3], 1.0, 2e-11) << "level " << j + 1;
      EXPECT_NEAR(wv.ci_low[j] / rows[j][4], 1.0, 2e-11) << "level " << j + 1;
      EXPECT_NEAR(wv.ci_high[j] / rows[j][5], 1.0, 2e-11) << "level " << j + 1;
    }
  }
}
