#include "optimism.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "latent/core/random.hpp"

namespace latent::gmwm::detail {
namespace {

// A = ∂ν/∂uᵀ over the free parameters at unconstrained point u of model m (m is modified).
Eigen::MatrixXd jacobian_u(process::Model& m, const Eigen::VectorXd& u,
                           std::span<const double> taus, const std::vector<Eigen::Index>& free) {
  m.set_from_unconstrained(u);
  Eigen::MatrixXd A;
  m.wavelet_variance(taus, &A);
  const Eigen::VectorXd dv = m.d_values_d_unconstrained();
  Eigen::MatrixXd Af(A.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t a = 0; a < free.size(); ++a) {
    const auto k = free[a];
    Af.col(static_cast<Eigen::Index>(a)) = A.col(k) * dv(k);
  }
  return Af;
}

// Inverse of a symmetric positive semi-definite matrix, pseudo-inverse below a relative floor.
Eigen::MatrixXd psd_inverse(const Eigen::MatrixXd& M) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()));
  const Eigen::VectorXd ev = es.eigenvalues();
  const double floor = 1e-12 * std::max(ev.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::VectorXd inv(ev.size());
  for (Eigen::Index i = 0; i < ev.size(); ++i) inv(i) = ev(i) > floor ? 1.0 / ev(i) : 0.0;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

HatMatrix hat_matrix(const process::Model& m0, std::span<const double> taus,
                     const Eigen::VectorXd& nu_hat, const Eigen::MatrixXd& omega,
                     const std::vector<Eigen::Index>& free) {
  const auto L = static_cast<Eigen::Index>(taus.size());
  HatMatrix out;
  if (free.empty()) {
    out.H = Eigen::MatrixXd::Zero(L, L);
    return out;
  }
  process::Model m(m0);
  const Eigen::VectorXd u0 = m.to_unconstrained();
  const Eigen::MatrixXd A = jacobian_u(m, u0, taus, free);
  m.set_from_unconstrained(u0);
  const Eigen::VectorXd w = omega * (m.wavelet_variance(taus) - nu_hat);
  const auto nf = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd D(nf, nf);
  for (Eigen::Index l = 0; l < nf; ++l) {
    // u is a log for variances and β: a step of 1e-4 is a relative change of 1e-4 in θ.
    const double h = 1e-4 * std::max(1.0, std::abs(u0(free[static_cast<std::size_t>(l)])));
    Eigen::VectorXd up = u0, dn = u0;
    up(free[static_cast<std::size_t>(l)]) += h;
    dn(free[static_cast<std::size_t>(l)]) -= h;
    const Eigen::MatrixXd dA =
        (jacobian_u(m, up, taus, free) - jacobian_u(m, dn, taus, free)) / (2 * h);
    D.col(l) = dA.transpose() * w;
  }
  D = 0.5 * (D + D.transpose());
  const Eigen::MatrixXd G = A.transpose() * omega * A;
  Eigen::MatrixXd M = G + D;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  bool pd = ldlt.info() == Eigen::Success && ldlt.isPositive();
  if (pd) {
    const Eigen::VectorXd d = ldlt.vectorD();
    pd = d.minCoeff() > 1e-12 * d.cwiseAbs().maxCoeff();
  }
  if (pd) {
    out.H = A * ldlt.solve(A.transpose() * omega);
  } else {
    out.curvature = false;
    out.H = A * psd_inverse(G) * A.transpose() * omega;
  }
  return out;
}

double asymptotic_optimism(const Eigen::MatrixXd& H, const Eigen::MatrixXd& omega,
                           const Eigen::MatrixXd& V) {
  return 2.0 * (omega * H * V).trace();
}

double bootstrap_optimism(const Eigen::MatrixXd& nu_star, const Eigen::MatrixXd& fitted_star,
                          const Eigen::MatrixXd& omega) {
  const auto B = nu_star.rows();
  if (B < 2) return 0.0;
  const Eigen::MatrixXd X = nu_star.rowwise() - nu_star.colwise().mean();
  const Eigen::MatrixXd Y = fitted_star.rowwise() - fitted_star.colwise().mean();
  const Eigen::MatrixXd C = X.transpose() * Y / static_cast<double>(B - 1);  // Cov(ν̂*, ν(θ̂*))
  return 2.0 * (C * omega).trace();
}

Eigen::MatrixXd gaussian_draws(const Eigen::MatrixXd& V, int draws, std::uint64_t seed,
                               std::uint64_t stream) {
  const auto L = V.rows();
  Eigen::MatrixXd S;  // V = S Sᵀ
  Eigen::LLT<Eigen::MatrixXd> llt(V);
  if (llt.info() == Eigen::Success) {
    S = llt.matrixL();
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (V + V.transpose()));
    S = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  Eigen::MatrixXd E(draws, L);
  Eigen::VectorXd z(L);
  for (int b = 0; b < draws; ++b) {
    Rng rng = Rng::derive(seed, stream, static_cast<std::uint64_t>(b));
    rng.fill_normal(std::span<double>(z.data(), static_cast<std::size_t>(L)));
    E.row(b) = (S * z).transpose();
  }
  return E;
}

Eigen::VectorXd linearised_objectives(const Eigen::VectorXd& r, const Eigen::MatrixXd& H,
                                      const Eigen::MatrixXd& omega, const Eigen::MatrixXd& E) {
  const auto L = r.size();
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(L, L) - H;
  // Rows: r + P e_b.
  const Eigen::MatrixXd R = (E * P.transpose()).rowwise() + r.transpose();
  return ((R * omega).array() * R.array()).rowwise().sum();
}

}  // namespace latent::gmwm::detail
