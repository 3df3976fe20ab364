// Several replicates of one sensor (MGMWM, MATHS 4.7): the pooled estimator, its intervals and
// the near-stationarity test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gmwm_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/pooled.hpp"
#include "latent/gmwm/select.hpp"

namespace latent::gmwm {
namespace {

using ::testing::HasSubstr;

struct Replicates {
  std::vector<std::vector<double>> data;
  std::vector<SeriesView> views;
  Replicates(const std::vector<std::string>& truths, const std::vector<std::size_t>& n,
             std::uint64_t seed) {
    for (std::size_t i = 0; i < truths.size(); ++i)
      data.push_back(testing::simulate(truths[i], n[i], seed + i));
    for (auto& d : data) {
      SeriesView v;
      v.samples = d;
      v.rate_hz = 1.0;
      views.push_back(v);
    }
  }
};

const std::string kTruth = "WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)";

TEST(GmwmPooled, RefusesWhatCannotBePooled) {
  Replicates r({kTruth, kTruth}, {4096, 4096}, 1);
  const auto m = process::Model::parse("WN+AR1+RW");
  try {
    (void)fit_pooled(std::span<const SeriesView>(r.views.data(), 1), m);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected at least two"));
  }
  auto v = r.views;
  v[1].rate_hz = 2.0;
  try {
    (void)fit_pooled(v, m);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected one rate"));
  }
  v = r.views;
  v[0].unit = "rad/s";
  v[1].unit = "deg/s";
  try {
    (void)fit_pooled(v, m);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected one unit"));
  }
  v = r.views;
  std::vector<double> nan_series = r.data[1];
  nan_series[7] = std::nan("");
  v[1].samples = nan_series;
  try {
    (void)fit_pooled(v, m);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("replicate 2"));
  }
}

// Two copies of one series: Q(θ) = 2 q(θ), so the pooled estimate is the single fit's.
TEST(GmwmPooled, TwoCopiesOfOneSeriesGiveItsFit) {
  Replicates r({kTruth}, {50000}, 3);
  const std::vector<SeriesView> two = {r.views[0], r.views[0]};
  Options o;
  o.ci = Intervals::none;
  PooledOptions po;
  po.fit = o;
  const auto m = process::Model::parse("WN+AR1+RW");
  const Fit single = fit(r.views[0], m, o);
  const PooledFit pooled = fit_pooled(two, m, po);
  ASSERT_EQ(single.status, Status::ok) << single.message;
  ASSERT_EQ(pooled.fit.status, Status::ok) << pooled.fit.message;
  for (Eigen::Index i = 0; i < single.theta.size(); ++i)
    EXPECT_NEAR(pooled.fit.theta(i), single.theta(i), 1e-5 * std::abs(single.theta(i))) << i;
  EXPECT_NEAR(pooled.fit.objective, 2 * single.objective, 1e-6 * single.objective);
  ASSERT_EQ(pooled.replicate_objectives.size(), 2u);
  EXPECT_NEAR(pooled.replicate_objectives[0], single.objective, 1e-6 * single.objective);
}

TEST(GmwmPooled, SixReplicatesOfDifferentLengthsNarrowTheIntervals) {
  const std::vector<std::size_t> n = {20000, 40000, 30000, 20000, 50000, 40000};
  Replicates r(std::vector<std::string>(6, kTruth), n, 10);
  const auto m = process::Model::parse("WN+AR1+RW");
  PooledOptions po;
  const PooledFit p = fit_pooled(r.views, m, po);
  ASSERT_EQ(p.fit.status, Status::ok) << p.fit.message;
  ASSERT_EQ(p.replicates.size(), 6u);
  const Fit one = fit(r.views[4], m);  // the longest replicate alone
  const Eigen::VectorXd truth = process::Model::parse(kTruth).values();
  for (std::size_t i = 0; i < p.fit.parameters.size(); ++i) {
    const auto& pp = p.fit.parameters[i];
    const auto& ps = one.parameters[i];
    // 200 000 samples in all against 50 000: intervals about half as wide (√4); 0.8 allows for
    // the shorter replicates' fewer levels.
    EXPECT_LT(pp.ci_high - pp.ci_low, 0.8 * (ps.ci_high - ps.ci_low)) << pp.name;
    EXPECT_LE(pp.ci_low, pp.value);
    EXPECT_GE(pp.ci_high, pp.value);
    // Within 4 SE of the truth (fixed seeds; a 4-SE miss has probability 6e-5).
    EXPECT_NEAR(pp.value, truth(static_cast<Eigen::Index>(i)), 4 * pp.se) << pp.name;
  }
  // The J-test spans every replicate's levels: Σ L_i − p degrees of freedom.
  int levels = 0;
  for (const auto& f : p.replicates) levels += f.last_level - f.first_level + 1;
  EXPECT_EQ(p.fit.j_test.dof, levels - 4);
}

TEST(GmwmPooled, StationarityTestRejectsAReplicateWithAnotherWhiteNoise) {
  const std::vector<std::size_t> n(4, 20000);
  const auto m = process::Model::parse("WN+AR1+RW");
  PooledOptions po;
  po.fit.ci = Intervals::none;
  po.stationarity_test = true;
  po.stationarity_replicates = 39;  // smallest p-value (1 + 0)/40 = 0.025 < 0.05
  Replicates same(std::vector<std::string>(4, kTruth), n, 30);
  const PooledFit h0 = fit_pooled(same.views, m, po);
  ASSERT_TRUE(h0.stationarity.computed);
  EXPECT_EQ(h0.stationarity.replicates, 39);
  // Under H0 p is uniform on {1/40, ..., 1}: this fixed seed happens to give a non-rejection; the
  // level is checked by the Monte Carlo (gmwm_pooled_mc_test).
  EXPECT_FALSE(h0.stationarity.rejected) << h0.stationarity.p_value;
  std::vector<std::string> t(4, kTruth);
  t[2] = "WN(2)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)";  // twice the white noise in replicate 3
  Replicates diff(t, n, 30);
  const PooledFit h1 = fit_pooled(diff.views, m, po);
  ASSERT_TRUE(h1.stationarity.computed);
  EXPECT_TRUE(h1.stationarity.rejected) << h1.stationarity.p_value;
  EXPECT_NEAR(h1.stationarity.p_value, 1.0 / 40, 1e-12);
  EXPECT_GT(h1.replicate_objectives[2], h1.replicate_objectives[0]);
}

TEST(GmwmPooled, ResamplingReplicatesGivesIntervalsAroundTheEstimate) {
  const std::vector<std::size_t> n(6, 20000);
  Replicates r(std::vector<std::string>(6, kTruth), n, 50);
  PooledOptions po;
  po.fit.ci = Intervals::bootstrap;
  po.fit.bootstrap_replicates = 50;
  po.fit.seed = 7;
  const PooledFit a = fit_pooled(r.views, process::Model::parse("WN+AR1+RW"), po);
  ASSERT_EQ(a.fit.status, Status::ok) << a.fit.message;
  EXPECT_EQ(a.bootstrap_replicates, 50);
  for (const auto& pe : a.fit.parameters) {
    EXPECT_LT(pe.ci_low, pe.ci_high) << pe.name;
    EXPECT_GT(pe.se, 0) << pe.name;
  }
  for (const auto& e : a.fit.engineering) EXPECT_LE(e.ci_low, e.ci_high) << e.name;
  // Seeded: the same intervals again.
  const PooledFit b = fit_pooled(r.views, process::Model::parse("WN+AR1+RW"), po);
  for (std::size_t i = 0; i < a.fit.parameters.size(); ++i)
    EXPECT_EQ(a.fit.parameters[i].ci_low, b.fit.parameters[i].ci_low);
}

}  // namespace
}  // namespace latent::gmwm

namespace latent::gmwm {
namespace {

TEST(GmwmPooledSelect, CrossValidatesOverReplicateSplits) {
  const std::vector<std::size_t> n = {20000, 30000, 20000, 40000, 30000, 20000};
  Replicates r(std::vector<std::string>(6, kTruth), n, 70);
  SelectOptions o;
  o.fit.ci = Intervals::none;
  const PooledSelection s = select_pooled(r.views, process::Model::parse("WN+2*AR1+RW"), o);
  EXPECT_EQ(s.splits, 20);  // C(6, 3)
  EXPECT_EQ(s.estimation, 3);
  ASSERT_EQ(s.candidates.size(), 11u);
  const auto& sel = s.candidates[s.selected];
  EXPECT_TRUE(sel.eligible);
  EXPECT_TRUE(sel.equivalent);
  // No true component missing: a slow part (RW or a second, slow AR1), the AR1 and the WN.
  const auto key = structure_key(sel.model);
  EXPECT_THAT(key, HasSubstr("WN"));
  EXPECT_THAT(key, HasSubstr("AR1"));
  EXPECT_TRUE(key.find("RW") != std::string::npos || key.find("AR1+AR1") != std::string::npos)
      << key;
  for (std::size_t i = 0; i < s.candidates.size(); ++i) {
    const auto& c = s.candidates[i];
    if (i > 0) {
      EXPECT_LE(s.candidates[i - 1].criterion, c.criterion);
    }
    const auto k = structure_key(c.model);
    if (k == "AR1+WN" || k == "RW+WN" || k == "AR1+RW" || k == "WN") {
      EXPECT_FALSE(c.equivalent) << c.text;
    }
  }
  EXPECT_EQ(s.fit.replicates.size(), 6u);
  EXPECT_EQ(s.fit.fit.status, Status::ok) << s.fit.fit.message;
}

TEST(GmwmPooledSelect, TwoReplicatesGiveTwoSplits) {
  Replicates r({kTruth, kTruth}, {20000, 20000}, 80);
  SelectOptions o;
  o.fit.ci = Intervals::none;
  const PooledSelection s = select_pooled(r.views, process::Model::parse("WN+AR1+RW"), o);
  EXPECT_EQ(s.splits, 2);
  EXPECT_EQ(s.estimation, 1);
  EXPECT_THROW((void)select_pooled(std::span<const SeriesView>(r.views.data(), 1),
                                   process::Model::parse("WN+RW"), o),
               InvalidArgument);
}

}  // namespace
}  // namespace latent::gmwm
