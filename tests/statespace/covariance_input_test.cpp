// Issue 9 row 9: Q, R, P0 (DiscreteModel) and Qc (discretisation) must be symmetric positive
// semi-definite; the error names the matrix and the offending eigenvalue.
#include <string>

#include <gtest/gtest.h>

#include "latent/core/error.hpp"
#include "latent/statespace/covariance_check.hpp"
#include "latent/statespace/discretise.hpp"
#include "latent/statespace/kalman_filter.hpp"

namespace ss = latent::statespace;

namespace {

ss::DiscreteModel two_state() {
  ss::DiscreteModel m;
  m.system.Phi = Eigen::MatrixXd::Identity(2, 2);
  m.system.Q = Eigen::MatrixXd::Identity(2, 2) * 1e-4;
  m.system.H = Eigen::MatrixXd::Ones(1, 2);
  m.system.R = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.P0 = Eigen::MatrixXd::Identity(2, 2);
  return m;
}

// Runs the filter and returns the InvalidArgument message ("" if none was thrown).
std::string filter_error(const ss::DiscreteModel& m) {
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Constant(5, 1, 0.1);
  try {
    ss::kalman_filter(m, Z);
  } catch (const latent::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(CovarianceInput, IndefiniteQIsRejectedNamingQ) {
  // The issue's reproducer: Q = [[1e-8, 2], [2, 1e-8]] has eigenvalues 1e-8 ± 2; the filter used
  // to run with P → −1998 and status ok.
  auto m = two_state();
  m.system.Q << 1e-8, 2, 2, 1e-8;
  const std::string e = filter_error(m);
  EXPECT_TRUE(contains(e, "Q is not positive semi-definite")) << e;
  EXPECT_TRUE(contains(e, "eigenvalue -2")) << e;
  EXPECT_TRUE(contains(e, "expected ≥ 0")) << e;
}

TEST(CovarianceInput, NegativeQRP0AreBadInputNotAnEstimationFailure) {
  // Old behaviour: status "innovation variance S = −0.9998 at step 1" instead of bad input.
  {
    auto m = two_state();
    m.system.Q = -m.system.Q;
    EXPECT_TRUE(contains(filter_error(m), "Q is not positive semi-definite"));
  }
  {
    auto m = two_state();
    m.system.R(0, 0) = -1;
    EXPECT_TRUE(contains(filter_error(m), "R is not positive semi-definite"));
  }
  {
    auto m = two_state();
    m.P0 = -m.P0;
    EXPECT_TRUE(contains(filter_error(m), "P0 is not positive semi-definite"));
  }
}

TEST(CovarianceInput, AsymmetricMatricesAreRejected) {
  auto m = two_state();
  m.P0 << 1, 0.5, 0.2, 1;
  EXPECT_TRUE(contains(filter_error(m), "P0 is not symmetric")) << filter_error(m);
  // Rounding-level asymmetry (relative 1e-14) is accepted.
  m.P0 << 1, 0.5, 0.5 * (1 + 1e-14), 1;
  EXPECT_EQ(filter_error(m), "");
}

TEST(CovarianceInput, SingularButSemiDefiniteIsAccepted) {
  // Rank-deficient Q (one driven state) and R = 0 (exact observation) are legitimate models.
  auto m = two_state();
  m.system.Q << 1, 1, 1, 1;
  EXPECT_EQ(filter_error(m), "");
  m.system.R(0, 0) = 0;
  EXPECT_EQ(filter_error(m), "");
}

TEST(CovarianceInput, DefiniteCheckForCallersThatNeedIt) {
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_NO_THROW(ss::check_covariance(zero, "R", "kf"));
  try {
    ss::check_covariance(zero, "R", "kf", ss::Definiteness::definite);
    ADD_FAILURE();
  } catch (const latent::InvalidArgument& e) {
    EXPECT_TRUE(contains(e.what(), "R is not positive definite")) << e.what();
  }
}

TEST(CovarianceInput, DiscretisationRejectsIndefiniteQc) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2, 2), Qc(2, 2);
  Qc << 1e-8, 2, 2, 1e-8;
  try {
    ss::discretise(F, {}, Qc, 0.1);
    ADD_FAILURE() << "accepted an indefinite Qc";
  } catch (const latent::InvalidArgument& e) {
    EXPECT_TRUE(contains(e.what(), "Qc is not positive semi-definite")) << e.what();
  }
  ss::ContinuousModel cm;
  cm.system.F = F;
  cm.system.Qc = -Eigen::MatrixXd::Identity(2, 2);
  cm.system.H = Eigen::MatrixXd::Ones(1, 2);
  cm.system.R = Eigen::MatrixXd::Ones(1, 1);
  cm.P0 = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(ss::discretise(cm, 0.1), latent::InvalidArgument);
}
