// GMWM against the established R implementation (simts 0.2.4) on its own WV and its own diagonal
// Ω (../shared/data/reference/*/gmwm_classical_{auto,truestart}*; see that folder's README).
//  1. Its Ω is diag(1/(ci_high − ci_low)²) of its WV's 95 % η₃ interval, which is what
//     Weights::diagonal_ci_width builds (from its interval: 1e-12; from our own WV of the series:
//     within the WV's agreement).
//  2. With the same ν̂ and Ω both minimise the same criterion: our criterion at their estimate must
//     be their reported objective, our minimum must be ≤ the lower of their two fits (random start
//     "auto", start at the truth "truestart"), and our estimate must be where the criterion says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/objective.hpp"
#include "latent/process/model.hpp"
#include "latent/variance/wavelet_variance.hpp"
#include "testing/shared_data.hpp"
#include "variance/reference_io.hpp"

namespace {

using latent::testing::read_column;

std::vector<std::vector<double>> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

struct Shipped {
  latent::variance::WaveletVariance wv;  // their ν̂ and interval (gmwm_classical_auto_wv.csv)
  Eigen::MatrixXd omega;                 // gmwm_classical_auto_omega.csv
};

Shipped read_shipped(const std::filesystem::path& dir) {
  const auto wv_rows = read_csv(dir / "gmwm_classical_auto_wv.csv");
  const auto om_rows = read_csv(dir / "gmwm_classical_auto_omega.csv");
  const int J = static_cast<int>(wv_rows.size());
  EXPECT_EQ(J, 16);  // simts uses ⌊log₂N⌋ levels (MATHS §9); our default is one fewer
  EXPECT_EQ(om_rows.size(), wv_rows.size());
  Shipped s;
  auto& wv = s.wv;
  wv.scales.resize(J);
  wv.variance.resize(J);
  wv.ci_low.resize(J);
  wv.ci_high.resize(J);
  wv.edf = Eigen::VectorXd::Ones(J);
  wv.n = 100000;
  s.omega.resize(J, J);
  for (int i = 0; i < J; ++i) {
    const auto& r = wv_rows[static_cast<std::size_t>(i)];
    wv.scales(i) = r[0];
    wv.variance(i) = r[1];
    wv.ci_low(i) = r[2];
    wv.ci_high(i) = r[3];
    EXPECT_EQ(om_rows[static_cast<std::size_t>(i)].size(), static_cast<std::size_t>(J));
    for (int k = 0; k < J; ++k)
      s.omega(i, k) = om_rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
  }
  return s;
}

const char* kSets[] = {"sim1_wn_ar1", "sim3_qn_wn_rw_dr"};

TEST(GmwmReference, TheirOmegaIsTheInverseSquaredIntervalWidth) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  for (const char* set : kSets) {
    SCOPED_TRACE(set);
    const auto dir = shared / "reference" / set;
    const auto s = read_shipped(dir);
    const int J = s.wv.levels();
    // From their own interval: the same formula on the same numbers, so only rounding (the CSVs
    // carry 17 significant digits; 1/w² of a width w with relative error ε is off by 2ε).
    const Eigen::MatrixXd from_theirs = latent::gmwm::ci_width_weights(s.wv, 1, J);
    int checked = 0;
    for (int i = 0; i < J; ++i) {
      for (int k = 0; k < J; ++k) {
        if (i != k) {
          EXPECT_EQ(s.omega(i, k), 0.0) << i << "," << k;
          continue;
        }
        EXPECT_NEAR(from_theirs(i, i) / s.omega(i, i), 1.0, 1e-12) << "level " << i + 1;
        ++checked;
      }
    }
    EXPECT_EQ(checked, 16);
    // It is not the η₃ variance weights η/(2ν̂²) rescaled: relative to level 1 they differ at the
    // last levels (issue 10: ×0.72, 0.50, 0.20, 0.011 at levels 12–15 on sim1).
    const auto x = read_column(dir / "series_x.csv.gz", 0, 1);
    ASSERT_EQ(x.size(), 100000u);
    const auto ours = latent::variance::wavelet_variance(x);  // J = 15, 95 % η₃ intervals
    ASSERT_EQ(ours.levels(), 15);
    const Eigen::MatrixXd from_ours = latent::gmwm::ci_width_weights(ours, 1, 15);
    const Eigen::MatrixXd eta3 = latent::gmwm::diagonal_weights(ours, 1, 15);
    for (int i = 0; i < 15; ++i) {
      // Our interval ends agree with theirs to 1e-10 relative (r_packages_reference_test), so the
      // width w = hi − lo to 1e-10·(hi + lo)/w and Ω = 1/w² to twice that.
      const double hi = s.wv.ci_high(i), lo = s.wv.ci_low(i);
      const double tol = 2.0 * 1e-10 * (hi + lo) / (hi - lo);
      EXPECT_NEAR(from_ours(i, i) / s.omega(i, i), 1.0, tol) << "level " << i + 1;
    }
    const double ratio15 = (from_ours(14, 14) / from_ours(0, 0)) / (eta3(14, 14) / eta3(0, 0));
    EXPECT_LT(ratio15, 0.05) << "level 15 relative to level 1";
  }
}

// Their fit with the lower objective (their random start is not always at the minimum).
struct TheirFit {
  Eigen::VectorXd theta;
  Eigen::VectorXd se;
  double objective = 0;
  std::string which;
};
TheirFit best_of_theirs(const std::filesystem::path& dir, const std::vector<std::string>& keys) {
  TheirFit best;
  best.objective = INFINITY;
  for (const char* which : {"auto", "truestart"}) {
    const auto j = nlohmann::json::parse(
        std::ifstream(dir / ("gmwm_classical_" + std::string(which) + ".json")));
    const double f = j.at("obj_fun").get<double>();
    if (f >= best.objective) continue;
    best.objective = f;
    best.which = which;
    best.theta.resize(static_cast<Eigen::Index>(keys.size()));
    best.se.resize(static_cast<Eigen::Index>(keys.size()));
    const auto& table = j.at("summary_asymptotic").at("table");
    for (std::size_t i = 0; i < keys.size(); ++i) {
      best.theta(static_cast<Eigen::Index>(i)) = j.at("estimate").at(keys[i]).get<double>();
      best.se(static_cast<Eigen::Index>(i)) = table.at(keys[i]).at("SE").get<double>();
    }
  }
  return best;
}

void check_fit(const std::filesystem::path& dir, const std::string& model_text,
               const std::vector<std::string>& keys) {
  const auto s = read_shipped(dir);
  const int J = s.wv.levels();
  const auto theirs = best_of_theirs(dir, keys);
  const auto model = latent::process::Model::parse(model_text);
  std::vector<double> taus(s.wv.scales.data(), s.wv.scales.data() + J);

  // Same criterion: ours evaluated at their estimate is their reported objective (their estimates
  // are printed to 15 digits; the criterion is a smooth function of them).
  latent::process::Model at_theirs(model);
  at_theirs.set_values(theirs.theta);
  const double f_at_theirs =
      latent::gmwm::objective(at_theirs, taus, s.wv.variance, s.omega, nullptr);
  EXPECT_NEAR(f_at_theirs / theirs.objective, 1.0, 1e-9) << theirs.which;

  for (const auto weights :
       {latent::gmwm::Weights::user, latent::gmwm::Weights::diagonal_ci_width}) {
    latent::gmwm::Options opt;
    opt.weights = weights;
    opt.omega = s.omega;
    const auto f = latent::gmwm::fit(s.wv, model, opt);
    SCOPED_TRACE(std::string(latent::gmwm::to_string(weights)));
    EXPECT_LE(f.objective, theirs.objective * (1 + 1e-9));
    // Where the estimate must be: at our minimum θ̂ the gradient vanishes, so for θ = θ̂ + d
    // f(θ) − f(θ̂) = dᵀ H d / 2 + O(|d|³), H the Hessian of f. Gauss–Newton H ≈ 2AᵀΩA (A = ∂ν/∂θ
    // at θ̂) ignores the residual-curvature term, which is small where the model fits (J-test
    // passes on both sets); we allow it a factor 2. So dᵀAᵀΩAd ≤ 2 (f(θ_theirs) − f(θ̂)), up to
    // the optimisers' stopping tolerance 1e-9·f.
    Eigen::MatrixXd A;
    latent::process::Model fitted(model);
    fitted.set_values(f.theta);
    fitted.wavelet_variance(taus, &A);
    const Eigen::VectorXd d = theirs.theta - f.theta;
    const double quad = d.dot(A.transpose() * s.omega * A * d);
    const double gap = f_at_theirs - f.objective;
    EXPECT_LE(quad, 2.0 * (std::max(gap, 0.0) + 1e-9 * theirs.objective))
        << "quadratic form " << quad << ", objective gap " << gap;
    ::testing::Test::RecordProperty(std::string(latent::gmwm::to_string(weights)) + "_objectives",
                                    std::to_string(f.objective) + " vs theirs (" + theirs.which +
                                        ") " + std::to_string(theirs.objective) + ", quad " +
                                        std::to_string(quad) + ", gap " + std::to_string(gap));
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      ::testing::Test::RecordProperty(keys[static_cast<std::size_t>(i)] + "_gap_in_se",
                                      std::to_string(d(i) / theirs.se(i)));
    }
  }
}

TEST(GmwmReference, Sim1WnAr1OnTheirOmega) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  // Parameter order of WN+AR1: WN σ², AR1 φ, AR1 σ² (simts: WN, AR1, SIGMA2).
  check_fit(shared / "reference" / "sim1_wn_ar1", "WN+AR1", {"WN", "AR1", "SIGMA2"});
}

TEST(GmwmReference, Sim3QnWnRwDrOnTheirOmega) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  check_fit(shared / "reference" / "sim3_qn_wn_rw_dr", "QN+WN+RW+DR", {"QN", "WN", "RW", "DR"});
}

}  // namespace
