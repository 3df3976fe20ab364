// Pieces of GMWM inference that need no process implementation: sandwich covariance (MATHS 4.4)
// and the Ω = V⁻¹ construction (MATHS 4.2).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "latent/core/random.hpp"
#include "latent/gmwm/inference.hpp"
#include "latent/gmwm/objective.hpp"

namespace {

Eigen::MatrixXd random_matrix(latent::Rng& rng, int r, int c) {
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = rng.normal();
  return m;
}

// An SPD matrix with a given spread of scales, like the covariance of a WV vector.
Eigen::MatrixXd random_spd(latent::Rng& rng, int n) {
  const Eigen::MatrixXd G = random_matrix(rng, n, n);
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = std::pow(10.0, -0.5 * i);
  return d.asDiagonal() * (G * G.transpose() + n * Eigen::MatrixXd::Identity(n, n)) *
         d.asDiagonal();
}

TEST(GmwmSandwich, ReducesToInverseFisherWhenOmegaIsVInverse) {
  latent::Rng rng(11, 0);
  for (int rep = 0; rep < 5; ++rep) {
    const int J = 12, p = 4;
    const Eigen::MatrixXd A = random_matrix(rng, J, p);
    const Eigen::MatrixXd V = random_spd(rng, J);
    const Eigen::MatrixXd Vinv = V.llt().solve(Eigen::MatrixXd::Identity(J, J));
    const auto s = latent::gmwm::sandwich_covariance(A, Vinv, V);
    ASSERT_EQ(s.status, latent::Status::ok);
    const Eigen::MatrixXd expected =
        (A.transpose() * Vinv * A).llt().solve(Eigen::MatrixXd::Identity(p, p));
    // Tolerance: a few solves of 12×12 systems with condition ≈ 1e6 (scales spread 10^5.5):
    // rounding ≈ 1e-16·1e6; 1e-8 relative leaves margin.
    EXPECT_LT((s.covariance - expected).norm(), 1e-8 * expected.norm());
  }
}

TEST(GmwmSandwich, GeneralFormMatchesDirectFormula) {
  latent::Rng rng(12, 0);
  const int J = 10, p = 3;
  const Eigen::MatrixXd A = random_matrix(rng, J, p);
  const Eigen::MatrixXd V = random_spd(rng, J);
  const Eigen::MatrixXd Om = random_spd(rng, J);
  const auto s = latent::gmwm::sandwich_covariance(A, Om, V);
  const Eigen::MatrixXd Hinv = (A.transpose() * Om * A).inverse();
  const Eigen::MatrixXd expected = Hinv * A.transpose() * Om * V * Om * A * Hinv;
  EXPECT_LT((s.covariance - expected).norm(), 1e-8 * expected.norm());
}

TEST(GmwmSandwich, SingularJacobianIsReported) {
  Eigen::MatrixXd A(4, 2);
  A << 1, 2, 2, 4, 3, 6, 4, 8;  // rank 1: parameters not identifiable
  const auto s = latent::gmwm::sandwich_covariance(A, Eigen::MatrixXd::Identity(4, 4),
                                                   Eigen::MatrixXd::Identity(4, 4));
  EXPECT_EQ(s.status, latent::Status::not_positive_definite);
}

TEST(GmwmWeights, InverseWeightsInvertsWellConditionedCovariance) {
  latent::Rng rng(13, 0);
  const Eigen::MatrixXd V = random_spd(rng, 8);
  const auto iw = latent::gmwm::inverse_weights(V);
  ASSERT_TRUE(iw.ok);
  EXPECT_FALSE(iw.regularised);
  const Eigen::MatrixXd I = iw.omega * V;
  EXPECT_LT((I - Eigen::MatrixXd::Identity(8, 8)).norm(), 1e-9);
}

TEST(GmwmWeights, InverseWeightsRegularisesSingularCovariance) {
  // Rank-deficient V (fewer bootstrap draws than levels): Ω must stay finite and SPD.
  latent::Rng rng(14, 0);
  const Eigen::MatrixXd X = random_matrix(rng, 3, 6);
  const Eigen::MatrixXd V = X.transpose() * X;
  const auto iw = latent::gmwm::inverse_weights(V);
  ASSERT_TRUE(iw.ok);
  EXPECT_TRUE(iw.regularised);
  EXPECT_TRUE(iw.omega.allFinite());
  Eigen::LLT<Eigen::MatrixXd> llt(iw.omega);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(GmwmWeights, InverseWeightsRejectsNonPositiveDiagonal) {
  Eigen::MatrixXd V = Eigen::MatrixXd::Identity(3, 3);
  V(1, 1) = 0.0;
  EXPECT_FALSE(latent::gmwm::inverse_weights(V).ok);
}

TEST(GmwmWeights, DiagonalWeightsFollowChiSquareVariance) {
  latent::variance::WaveletVariance wv;
  wv.scales = Eigen::Vector3d(2, 4, 8);
  wv.variance = Eigen::Vector3d(0.5, 0.25, 0.125);
  wv.edf = Eigen::Vector3d(1000, 500, 250);
  wv.n = 2001;
  const auto om = latent::gmwm::diagonal_weights(wv, 2, 3);
  ASSERT_EQ(om.rows(), 2);
  // Var(ν̂) = 2ν²/η (MATHS 2.3): level 2: 2·0.0625/500 = 2.5e-4.
  EXPECT_DOUBLE_EQ(om(0, 0), 1.0 / 2.5e-4);
  EXPECT_DOUBLE_EQ(om(1, 1), 1.0 / (2 * 0.125 * 0.125 / 250));
  EXPECT_EQ(om(0, 1), 0.0);
  wv.robust = true;
  wv.efficiency = 0.6;  // MATHS 4.8: V/eff ⇒ Ω·eff
  EXPECT_DOUBLE_EQ(latent::gmwm::diagonal_weights(wv, 2, 3)(0, 0), 0.6 / 2.5e-4);
}

}  // namespace
