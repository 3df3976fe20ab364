// The likelihood baseline: the Gohberg–Semencul inverse against dense algebra, and Method::mle
// against the dense Gaussian likelihood of the observed days.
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

TEST(RegressMle, NonStationaryNoiseIsRefused) {
  std::vector<double> t(100), y(100, 0.0);
  for (int k = 0; k < 100; ++k) {
    t[static_cast<std::size_t>(k)] = 55000.5 + k;
    y[static_cast<std::size_t>(k)] = std::sin(0.3 * k);
  }
  TrajectoryModel tm;
  tm.seasonal = 0;
  const auto d = build_design(t, y, tm);
  Options o;
  o.method = Method::mle;
  try {
    (void)regress(d, process::Model::parse("WN+FL"), o);
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("stationary"));
  }
}

}  // namespace
}  // namespace latent::regression
