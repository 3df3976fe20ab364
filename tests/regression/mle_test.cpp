// The likelihood baseline: the Gohberg–Semencul inverse against dense algebra, and Method::mle
// against the dense Gaussian likelihood of the observed days (stationary noise) or of their
// contrasts (FL, RW), and its coefficients against the dense GLS.
#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "latent/core/error.hpp"
#include "latent/process/model.hpp"
#include "latent/regression/regress.hpp"
#include "regression/toeplitz_inverse.hpp"

namespace latent::regression {
namespace {

TEST(ToeplitzInverse, MatchesDenseInverseAndLogDeterminant) {
  for (const char* text : {"AR1(0.9,1)+WN(0.5)", "PL(kappa=-0.8,sigma2=1)+WN(0.1)", "MA1(0.6,1)"}) {
    const auto m = process::Model::parse(text);
    const int n = 61;
    std::vector<double> t(n);
    for (int h = 0; h < n; ++h) t[static_cast<std::size_t>(h)] = m.autocovariance(h);
    Eigen::MatrixXd T(n, n);
    for (int i = 0; i < n; ++i)
      for (int l = 0; l < n; ++l) T(i, l) = t[static_cast<std::size_t>(std::abs(i - l))];
    const detail::ToeplitzInverse Ti(t);
    ASSERT_TRUE(Ti.ok()) << text;
    const Eigen::MatrixXd Y = Eigen::MatrixXd::Random(n, 3);
    const Eigen::MatrixXd X = T.llt().solve(Y);
    EXPECT_LT((Ti.solve(Y) - X).cwiseAbs().maxCoeff(), 1e-9 * X.cwiseAbs().maxCoeff()) << text;
    const std::vector<Eigen::Index> idx = {0, 3, 4, 17, 40, 59, 60};
    const Eigen::MatrixXd Tinv = T.inverse();
    const Eigen::MatrixXd blk = Ti.block(idx);
    for (std::size_t r = 0; r < idx.size(); ++r)
      for (std::size_t c = 0; c < idx.size(); ++c)
        EXPECT_NEAR(blk(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)),
                    Tinv(idx[r], idx[c]), 1e-9 * Tinv.cwiseAbs().maxCoeff())
            << text;
    const double ld = 2.0 * Eigen::MatrixXd(T.llt().matrixL()).diagonal().array().log().sum();
    EXPECT_NEAR(Ti.log_det(), ld, 1e-9 * std::abs(ld) + 1e-9) << text;
  }
  EXPECT_FALSE(detail::ToeplitzInverse(std::vector<double>{1.0, 2.0, 0.0}).ok());  // indefinite
}

// −2 log L of the observed days, dense, profiled over β by GLS.
double dense_m2ll(const Design& d, const process::Model& m) {
  std::vector<Eigen::Index> obs;
  for (std::size_t i = 0; i < d.observed.size(); ++i)
    if (d.observed[i]) obs.push_back(static_cast<Eigen::Index>(i));
  const auto k = static_cast<Eigen::Index>(obs.size());
  Eigen::MatrixXd S(k, k), X(k, d.X.cols());
  Eigen::VectorXd y(k);
  for (Eigen::Index a = 0; a < k; ++a) {
    X.row(a) = d.X.row(obs[static_cast<std::size_t>(a)]);
    y(a) = d.y(obs[static_cast<std::size_t>(a)]);
    for (Eigen::Index b = 0; b < k; ++b)
      S(a, b) = m.autocovariance(
          std::abs(obs[static_cast<std::size_t>(a)] - obs[static_cast<std::size_t>(b)]));
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd SiX = llt.solve(X);
  const Eigen::VectorXd beta = (X.transpose() * SiX).lu().solve(SiX.transpose() * y);
  const Eigen::VectorXd r = y - X * beta;
  const double ld = 2.0 * Eigen::MatrixXd(llt.matrixL()).diagonal().array().log().sum();
  return ld + r.dot(llt.solve(r)) + static_cast<double>(k) * std::log(2 * M_PI);
}

TEST(RegressMle, IsTheMaximumOfTheDenseLikelihood) {
  const auto truth = process::Model::parse("WN(1e-6)+AR1(0.9,4e-7)");
  const int days = 700;
  std::vector<double> e(days);
  truth.simulate(21, e);
  std::vector<double> t, y;
  for (int k = 0; k < days; ++k) {
    if (k % 11 == 2 || (k > 300 && k < 320)) continue;
    t.push_back(55000.5 + k);
    y.push_back(1e-5 * k + e[static_cast<std::size_t>(k)]);
  }
  TrajectoryModel tm;
  tm.seasonal = 1;
  tm.steps_mjd = {55400.0};
  const auto d = build_design(t, y, tm);
  Options o;
  o.method = Method::mle;
  const auto r = regress(d, process::Model::parse("WN+AR1"), o);
  ASSERT_EQ(r.status, Status::ok) << r.message << " " << r.noise.to_string();
  const double at_max = dense_m2ll(d, r.noise);
  EXPECT_NEAR(-2.0 * r.log_likelihood, at_max, 1e-6 * std::abs(at_max));
  // Every step of 0.05 in a transformed parameter lowers the likelihood.
  const Eigen::VectorXd u = r.noise.to_unconstrained();
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    for (double s : {-0.05, 0.05}) {
      process::Model m(r.noise);
      Eigen::VectorXd w = u;
      w(i) += s;
      m.set_from_unconstrained(w);
      EXPECT_GT(dense_m2ll(d, m), at_max) << "parameter " << i << " step " << s;
    }
  }
  // Intervals exist and hold the estimates; β is the GLS at the estimate.
  for (const auto& p : r.noise_parameters) {
    EXPECT_LT(p.ci_low, p.value) << p.name;
    EXPECT_GT(p.ci_high, p.value) << p.name;
  }
  EXPECT_LT(std::abs(r.coefficients[1].value - 1e-5), 4 * r.coefficients[1].se);
}

// Non-stationary noise: the design and series of a station with gaps, and dense references.
struct Dense {
  Eigen::MatrixXd X;  // observed rows
  Eigen::VectorXd y;
  std::vector<Eigen::Index> obs;  // grid indices
};
Dense observed_rows(const Design& d) {
  Dense o;
  for (std::size_t i = 0; i < d.observed.size(); ++i)
    if (d.observed[i]) o.obs.push_back(static_cast<Eigen::Index>(i));
  const auto k = static_cast<Eigen::Index>(o.obs.size());
  o.X.resize(k, d.X.cols());
  o.y.resize(k);
  for (Eigen::Index a = 0; a < k; ++a) {
    o.X.row(a) = d.X.row(o.obs[static_cast<std::size_t>(a)]);
    o.y(a) = d.y(o.obs[static_cast<std::size_t>(a)]);
  }
  return o;
}

// −2 log L of the contrasts v_i = y_i − y_0 (observed days after the first), dense: Cov(v_i, v_j)
// = g(t_i) + g(t_j) − g(|t_i − t_j|) for noise with stationary increments (g the semivariogram, t
// from the first day), profiled over the non-intercept β by GLS.
double dense_contrast_m2ll(const Design& d, const process::Model& m) {
  const Dense o = observed_rows(d);
  std::vector<double> g(d.grid_mjd.size());
  m.semivariogram(g);
  const auto k = static_cast<Eigen::Index>(o.obs.size()) - 1;
  Eigen::MatrixXd S(k, k), X(k, d.X.cols() - 1);
  Eigen::VectorXd v(k);
  for (Eigen::Index a = 0; a < k; ++a) {
    const auto ia = o.obs[static_cast<std::size_t>(a + 1)];
    X.row(a) = (o.X.row(a + 1) - o.X.row(0)).tail(d.X.cols() - 1);  // column 0: the intercept
    v(a) = o.y(a + 1) - o.y(0);
    for (Eigen::Index b = 0; b < k; ++b) {
      const auto ib = o.obs[static_cast<std::size_t>(b + 1)];
      S(a, b) = g[static_cast<std::size_t>(ia)] + g[static_cast<std::size_t>(ib)] -
                g[static_cast<std::size_t>(std::abs(ia - ib))];
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd SiX = llt.solve(X);
  const Eigen::VectorXd beta = (X.transpose() * SiX).lu().solve(SiX.transpose() * v);
  const Eigen::VectorXd r = v - X * beta;
  const double ld = 2.0 * Eigen::MatrixXd(llt.matrixL()).diagonal().array().log().sum();
  return ld + r.dot(llt.solve(r)) + static_cast<double>(k) * std::log(2 * M_PI);
}

Design station_with_gaps(const char* truth_text, int days, unsigned seed) {
  const auto truth = process::Model::parse(truth_text);
  std::vector<double> e(static_cast<std::size_t>(days));
  truth.simulate(seed, e);
  std::vector<double> t, y;
  for (int k = 0; k < days; ++k) {
    if (k % 13 == 5 || (k > 200 && k < 231) || k == days - 2) continue;
    t.push_back(55000.5 + k);
    y.push_back(2e-3 + 1e-5 * k + e[static_cast<std::size_t>(k)]);
  }
  TrajectoryModel tm;
  tm.seasonal = 1;
  tm.steps_mjd = {55000.5 + days / 2};
  return build_design(t, y, tm);
}

TEST(RegressMle, NonStationaryNoiseMaximisesTheContrastLikelihood) {
  struct Case {
    const char *truth, *fit;
  };
  for (const Case c : {Case{"WN(1e-6)+FL(2e-6)", "WN+FL"}, Case{"WN(1e-6)+RW(1e-8)", "WN+RW"},
                       Case{"WN(1e-6)+AR1(0.8,1e-6)+RW(1e-8)", "WN+AR1+RW"}}) {
    const auto d = station_with_gaps(c.truth, 500, 31);
    Options o;
    o.method = Method::mle;
    const auto r = regress(d, process::Model::parse(c.fit), o);
    ASSERT_TRUE(r.status == Status::ok || r.status == Status::at_bound)
        << c.fit << ": " << r.message << " " << r.noise.to_string();
    const double at_max = dense_contrast_m2ll(d, r.noise);
    EXPECT_NEAR(-2.0 * r.log_likelihood, at_max, 1e-6 * std::abs(at_max)) << c.fit;
    // Each free parameter: a step of 0.05 in its transformed value lowers the likelihood. A held
    // one (a component gone to zero: the likelihood is flat there) has no interval and is named.
    const Eigen::VectorXd u = r.noise.to_unconstrained();
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const auto& par = r.noise_parameters[static_cast<std::size_t>(i)];
      if (std::isnan(par.se)) {
        EXPECT_EQ(r.status, Status::at_bound) << c.fit;
        EXPECT_THAT(r.message, ::testing::HasSubstr(par.name)) << c.fit;
        continue;
      }
      for (double s : {-0.05, 0.05}) {
        process::Model m(r.noise);
        Eigen::VectorXd w = u;
        w(i) += s;
        m.set_from_unconstrained(w);
        EXPECT_GT(dense_contrast_m2ll(d, m), at_max) << c.fit << " " << par.name << " step " << s;
      }
    }
  }
}

// With the fitted noise anchored at zero on the first grid day, Cov(y_i, y_j) = γ₀ + g_ns(i) +
// g_ns(j) − g(|i − j|): the full dense GLS gives every coefficient, and the non-intercept ones must
// equal the contrasts' GLS (the same β̂ and covariance), the intercept its GLS given them.
TEST(RegressMle, NonStationaryNoiseCoefficientsAreTheAnchoredGls) {
  const auto d = station_with_gaps("WN(1e-6)+FL(2e-6)", 500, 32);
  Options o;
  o.method = Method::mle;
  const auto r = regress(d, process::Model::parse("WN+FL"), o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  const Dense ob = observed_rows(d);
  const auto n = d.grid_mjd.size();
  std::vector<double> g(n, 0.0), gns(n, 0.0), one(n);
  double g0 = 0.0;
  for (std::size_t c = 0; c < r.noise.size(); ++c) {
    r.noise[c].semivariogram(one);
    for (std::size_t h = 0; h < n; ++h) {
      g[h] += one[h];
      if (!r.noise[c].stationary()) gns[h] += one[h];
    }
    if (r.noise[c].stationary()) g0 += r.noise[c].autocovariance(0);
  }
  const auto k = static_cast<Eigen::Index>(ob.obs.size());
  Eigen::MatrixXd S(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b) {
      const auto ia = static_cast<std::size_t>(ob.obs[static_cast<std::size_t>(a)]);
      const auto ib = static_cast<std::size_t>(ob.obs[static_cast<std::size_t>(b)]);
      S(a, b) = g0 + gns[ia] + gns[ib] - g[ia > ib ? ia - ib : ib - ia];
    }
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd info = ob.X.transpose() * llt.solve(ob.X);
  const Eigen::MatrixXd cov = info.inverse();
  const Eigen::VectorXd beta = cov * (ob.X.transpose() * llt.solve(ob.y));
  for (Eigen::Index c = 0; c < beta.size(); ++c) {
    EXPECT_NEAR(r.beta(c), beta(c), 1e-6 * std::sqrt(cov(c, c))) << d.names[c];
    for (Eigen::Index e = 0; e < beta.size(); ++e)
      EXPECT_NEAR(r.beta_covariance(c, e), cov(c, e), 1e-6 * std::sqrt(cov(c, c) * cov(e, e)))
          << d.names[c] << ", " << d.names[e];
  }
}

}  // namespace
}  // namespace latent::regression
