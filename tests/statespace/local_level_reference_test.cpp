// Seed example (4): the local-level model X_t = X_{t−1} + U_t, Z_t = X_t + V_t (MATHS 5.5), i.e.
// RW + WN, against statsmodels 0.13.5 `UnobservedComponents(y, 'llevel')` values listed in
// ../shared/data/timeseries/README.md.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "latent/process/model.hpp"
#include "latent/statespace/mle.hpp"
#include "latent/statespace/process_state_space.hpp"
#include "latent/statespace/rts_smoother.hpp"
#include "testing/shared_data.hpp"

namespace ss = latent::statespace;

namespace {

// Tiny CSV reader for these two files (header line, comma-separated numbers).
std::vector<double> read_column(const std::filesystem::path& file, const std::string& column) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  std::size_t col = 0;
  while (col < head.size() && head[col] != column) ++col;
  EXPECT_LT(col, head.size()) << "no column " << column << " in " << file;
  std::vector<double> out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ls(line);
    std::string cell;
    for (std::size_t i = 0; i <= col; ++i) std::getline(ls, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

latent::process::Model local_level(double s2v, double s2u) {
  return latent::process::Model::parse("RW(gamma2=" + std::to_string(s2u) +
                                       ")+WN(sigma2=" + std::to_string(s2v) + ")");
}

double loglik(const std::vector<double>& y, double s2v, double s2u, ss::Initialisation init) {
  ss::FilterOptions o;
  o.initialisation = init;
  o.kappa = 1e6;  // README: approximate diffuse P₀ = 1e6, first observation skipped
  o.store = false;
  const auto f = ss::process_loglik(y, local_level(s2v, s2u), o);
  EXPECT_EQ(f.status, latent::Status::ok);
  return f.loglik;
}

struct Case {
  const char* file;
  const char* column;
  double fixed_v, fixed_u;
  double ll_fixed_exact, ll_fixed_approx;
  double opt_v_exact, opt_u_exact, ll_opt_exact;
  double opt_v_approx, opt_u_approx, ll_opt_approx;
  double param_rtol;  // README: Nile flat near its optimum → 1e-3 relative
};

// All numbers from ../shared/data/timeseries/README.md (statsmodels 0.13.5).
const Case kNile{"nile.csv",     "volume",       15099.0,   1469.1,         -633.464563649,
                 -632.537695048, 15098.523,      1469.1744, -633.464563636, 15108.323,
                 1463.5464,      -632.537685587, 1e-3};
// Inflation optimum printed to 8 digits and well determined: 1e-4 relative (our BFGS tolerance
// gives ~1e-6; 1e-4 leaves room for statsmodels' own stopping rule).
const Case kInflation{"us_inflation_quarterly.csv",
                      "infl",
                      3.4,
                      0.75,
                      -457.634705665,
                      -456.715766792,
                      3.3733948,
                      0.74468896,
                      -457.631732774,
                      3.3733948,
                      0.74468895,
                      -456.712793909,
                      1e-4};

void check_fixed(const Case& c, const std::filesystem::path& dir) {
  const auto y = read_column(dir / "timeseries" / c.file, c.column);
  // README: compare log-likelihoods at fixed parameters to 1e-6.
  EXPECT_NEAR(loglik(y, c.fixed_v, c.fixed_u, ss::Initialisation::exact_diffuse), c.ll_fixed_exact,
              1e-6);
  EXPECT_NEAR(loglik(y, c.fixed_v, c.fixed_u, ss::Initialisation::approximate_diffuse),
              c.ll_fixed_approx, 1e-6);
}

void check_optimum(const Case& c, const std::filesystem::path& dir, ss::Initialisation init) {
  const auto y = read_column(dir / "timeseries" / c.file, c.column);
  ss::MleOptions o;
  o.initialisation = init;
  const bool exact = init == ss::Initialisation::exact_diffuse;
  const auto r =
      ss::fit_mle(latent::SeriesView{y, 1.0, "", ""}, latent::process::Model::parse("RW+WN"), o);
  ASSERT_EQ(r.status, latent::Status::ok) << r.message;
  // theta order: RW.gamma2 (σ²_U), WN.sigma2 (σ²_V).
  const double v = exact ? c.opt_v_exact : c.opt_v_approx;
  const double u = exact ? c.opt_u_exact : c.opt_u_approx;
  const double ll = exact ? c.ll_opt_exact : c.ll_opt_approx;
  EXPECT_NEAR(r.theta[0] / u, 1.0, c.param_rtol);
  EXPECT_NEAR(r.theta[1] / v, 1.0, c.param_rtol);
  // Our maximum is at least statsmodels' (to the 1e-6 of the fixed-parameter check) and not
  // implausibly above it (1e-5: the flat Nile optimum moves the maximum by < 1e-8).
  EXPECT_GT(r.loglik, ll - 1e-6);
  EXPECT_LT(r.loglik, ll + 1e-5);
  // The 95 % intervals contain the estimate and are ordered.
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(r.lower[i], r.theta[i]);
    EXPECT_GT(r.upper[i], r.theta[i]);
  }
}

}  // namespace

TEST(LocalLevelReference, NileLoglikAtFixedParameters) {
  LATENT_REQUIRE_SHARED_DATA(dir);
  check_fixed(kNile, dir);
}

TEST(LocalLevelReference, InflationLoglikAtFixedParameters) {
  LATENT_REQUIRE_SHARED_DATA(dir);
  check_fixed(kInflation, dir);
}

TEST(LocalLevelReference, NileMleExactDiffuse) {
  LATENT_REQUIRE_SHARED_DATA(dir);
  check_optimum(kNile, dir, ss::Initialisation::exact_diffuse);
}

TEST(LocalLevelReference, NileMleApproximateDiffuse) {
  LATENT_REQUIRE_SHARED_DATA(dir);
  check_optimum(kNile, dir, ss::Initialisation::approximate_diffuse);
}

TEST(LocalLevelReference, InflationMleExactDiffuse) {
  LATENT_REQUIRE_SHARED_DATA(dir);
  check_optimum(kInflation, dir, ss::Initialisation::exact_diffuse);
}

TEST(LocalLevelReference, InflationMleApproximateDiffuse) {
  LATENT_REQUIRE_SHARED_DATA(dir);
  check_optimum(kInflation, dir, ss::Initialisation::approximate_diffuse);
}

// README: inflation, exact diffuse, at the optimum: smoothed level (first three, last three) and
// the last filtered level with its variance, printed to 5–7 digits (tolerance: half a unit of the
// last printed digit).
TEST(LocalLevelReference, InflationSmoothedLevel) {
  LATENT_REQUIRE_SHARED_DATA(dir);
  const auto y = read_column(dir / "timeseries" / "us_inflation_quarterly.csv", "infl");
  const auto s = ss::process_state_space(local_level(3.3733948, 0.74468896));
  const auto f = ss::kalman_filter(s.model, ss::detrended_observations(y, 0.0));
  ASSERT_EQ(f.status, latent::Status::ok);
  const auto sm = ss::rts_smoother(f);
  ASSERT_EQ(sm.status, latent::Status::ok);
  const std::size_t T = y.size();
  ASSERT_EQ(T, 203u);
  EXPECT_NEAR(sm.x[0][0], 1.2058, 5e-5);
  EXPECT_NEAR(sm.x[1][0], 1.47198, 5e-6);
  EXPECT_NEAR(sm.x[2][0], 1.54655, 5e-6);
  EXPECT_NEAR(sm.x[T - 3][0], 0.58948, 5e-6);
  EXPECT_NEAR(sm.x[T - 2][0], 1.41068, 5e-6);
  EXPECT_NEAR(sm.x[T - 1][0], 1.79935, 5e-6);
  EXPECT_NEAR(f.x_filt[T - 1][0], 1.799346, 5e-7);
  EXPECT_NEAR(f.P_filt[T - 1](0, 0), 1.255774, 5e-7);
}
