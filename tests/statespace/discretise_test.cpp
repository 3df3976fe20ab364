#include "latent/statespace/discretise.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "latent/core/error.hpp"

namespace ss = latent::statespace;

// MATHS 5.2 test values (10 digits printed there, so 1e-9 absolute).
TEST(Discretise, VanLoanMatchesMathsValues) {
  Eigen::MatrixXd F(2, 2), G(2, 1), Qc(1, 1);
  F << 0, 1, -1, 0;
  G << 0, 2;
  Qc << 1;
  const ss::Discretised d = ss::discretise(F, G, Qc, 0.1);
  Eigen::MatrixXd Phi(2, 2), Q(2, 2);
  Phi << 0.9950041653, 0.0998334166, -0.0998334166, 0.9950041653;
  Q << 0.0013306692, 0.0199334222, 0.0199334222, 0.3986693308;
  EXPECT_LT((d.Phi - Phi).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((d.Q - Q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(d.Q, d.Q.transpose());
}

// Integrated white noise (F = [[0,1],[0,0]], G = e_2): closed form Q = q[[Δt³/3, Δt²/2],[Δt²/2,
// Δt]].
TEST(Discretise, IntegratedWhiteNoiseClosedForm) {
  Eigen::MatrixXd F(2, 2), G(2, 1), Qc(1, 1);
  F << 0, 1, 0, 0;
  G << 0, 1;
  Qc << 0.3;
  const double dt = 2.5;
  const ss::Discretised d = ss::discretise(F, G, Qc, dt);
  Eigen::MatrixXd Q(2, 2);
  Q << dt * dt * dt / 3, dt * dt / 2, dt * dt / 2, dt;
  Q *= 0.3;
  EXPECT_LT((d.Q - Q).cwiseAbs().maxCoeff(), 1e-12);  // rounding only (Q entries ≈ 1)
  EXPECT_NEAR(d.Phi(0, 1), dt, 1e-12);
}

// The Taylor option converges to the exact result at the rate of its order: error of order k is
// O(Δt^{k+1}); halving Δt must divide it by about 2^{k+1} (we accept ≥ 0.7·2^{k+1}).
TEST(Discretise, TaylorConvergesAtItsOrder) {
  Eigen::MatrixXd F(2, 2), G(2, 1), Qc(1, 1);
  F << 0, 1, -1, -0.3;
  G << 0, 1;
  Qc << 1;
  for (int k = 1; k <= 3; ++k) {
    ss::DiscretisationOptions o;
    o.method = ss::DiscretisationMethod::taylor;
    o.taylor_order = k;
    auto err = [&](double dt) {
      const auto e = ss::discretise(F, G, Qc, dt);
      const auto t = ss::discretise(F, G, Qc, dt, o);
      return std::max((e.Phi - t.Phi).norm(), (e.Q - t.Q).norm());
    };
    const double ratio = err(0.02) / err(0.01);
    EXPECT_GT(ratio, 0.7 * std::pow(2.0, k + 1)) << "order " << k;
  }
}

TEST(Discretise, InputGainIsIntegralOfExponential) {
  Eigen::MatrixXd F(1, 1), L(1, 1), Qc(1, 1);
  F << -2.0;
  L << 3.0;
  Qc << 1.0;
  const double dt = 0.4;
  const auto d = ss::discretise(F, Eigen::MatrixXd(), Qc, dt, {}, L);
  // ∫_0^Δt e^{−2s} ds · 3 = 3 (1 − e^{−0.8}) / 2; GM variance σ²(1 − e^{−2βΔt})/(2β)·… : Q = (1 −
  // e^{−4Δt})/4
  EXPECT_NEAR(d.B(0, 0), 1.5 * (1 - std::exp(-0.8)), 1e-13);
  EXPECT_NEAR(d.Q(0, 0), (1 - std::exp(-1.6)) / 4, 1e-13);
}

TEST(Discretise, TimeVaryingModelIsRediscretisedPerStep) {
  ss::ContinuousModel m;
  m.system.F = Eigen::MatrixXd::Zero(1, 1);
  m.system.Qc = Eigen::MatrixXd::Ones(1, 1);
  m.system.H = Eigen::MatrixXd::Ones(1, 1);
  m.system.R = Eigen::MatrixXd::Ones(1, 1);
  m.P0 = Eigen::MatrixXd::Ones(1, 1);
  m.at = [base = m.system](double t) {
    auto s = base;
    s.F(0, 0) = -t;  // decay rate grows with time
    return s;
  };
  const auto d = ss::discretise(m, 0.5);
  ss::DiscreteSystem s = d.system;
  d.at(4, s);  // t = 2 s
  EXPECT_NEAR(s.Phi(0, 0), std::exp(-2.0 * 0.5), 1e-14);
}

TEST(Discretise, RejectsBadInput) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(ss::discretise(F, {}, Eigen::MatrixXd::Identity(2, 2), 0.1),
               latent::InvalidArgument);
  Eigen::MatrixXd F2 = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_THROW(ss::discretise(F2, {}, Eigen::MatrixXd::Identity(2, 2), 0.0),
               latent::InvalidArgument);
  EXPECT_THROW(ss::discretise(F2, {}, Eigen::MatrixXd::Identity(3, 3), 0.1),
               latent::InvalidArgument);
  EXPECT_THROW(ss::discretise(F2, {}, Eigen::MatrixXd::Identity(2, 2), std::nan("")),
               latent::InvalidArgument);
}

TEST(CompanionForm, LastRowIsMinusCoefficients) {
  Eigen::VectorXd a(3);
  a << 2, 3, 4;
  const auto s = ss::companion_form(a);
  Eigen::MatrixXd F(3, 3);
  F << 0, 1, 0, 0, 0, 1, -2, -3, -4;
  EXPECT_EQ(s.F, F);
  EXPECT_EQ(s.G(2, 0), 1.0);
  // Eigenvalues of F are the roots of s³ + 4s² + 3s + 2 (characteristic polynomial of the ODE).
  const Eigen::VectorXcd ev = s.F.eigenvalues();
  for (Eigen::Index i = 0; i < 3; ++i) {
    const std::complex<double> l = ev[i];
    EXPECT_LT(std::abs(l * l * l + 4.0 * l * l + 3.0 * l + 2.0), 1e-12);
  }
}
