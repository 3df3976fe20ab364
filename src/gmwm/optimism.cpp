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
  Eigen::MatrixXd A = jacobian_u(m, u0, taus, free);
  m.set_from_unconstrained(u0);
  const Eigen::VectorXd w = omega * (m.wavelet_variance(taus) - nu_hat);
  const auto nf = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd D(nf, nf);
  // Which parameters are on the identity scale (a drift's ω): their step is relative to |ω|.
  std::vector<bool> identity_scale;
  for (std::size_t k = 0; k < m.size(); ++k)
    for (std::size_t i = 0; i < m[k].size(); ++i)
      identity_scale.push_back(m[k].domain(i) == process::Domain::real);
  for (Eigen::Index l = 0; l < nf; ++l) {
    // u is a log (or a logit-like map) for every other parameter: a step of 1e-4 there is a
    // relative change of about 1e-4 in θ.
    const auto k = free[static_cast<std::size_t>(l)];
    const double h = identity_scale[static_cast<std::size_t>(k)]
                         ? 1e-4 * (u0(k) != 0.0 ? std::abs(u0(k)) : 1e-8)
                         : 1e-4 * std::max(1.0, std::abs(u0(k)));
    Eigen::VectorXd up = u0, dn = u0;
    up(k) += h;
    dn(k) -= h;
    const Eigen::MatrixXd dA =
        (jacobian_u(m, up, taus, free) - jacobian_u(m, dn, taus, free)) / (2 * h);
    D.col(l) = dA.transpose() * w;
  }
  D = 0.5 * (D + D.transpose());
  // H is invariant to a rescaling of the parameters; scale each column of A to unit Ω-norm so
  // that the definiteness checks and the pseudo-inverse see comparable eigenvalues (a drift's ω
  // on the identity scale has an Ω-norm ~1e10 times a log variance's).
  Eigen::MatrixXd G = A.transpose() * omega * A;
  Eigen::VectorXd sc(nf);
  for (Eigen::Index l = 0; l < nf; ++l) sc(l) = G(l, l) > 0 ? 1.0 / std::sqrt(G(l, l)) : 1.0;
  A = A * sc.asDiagonal();
  G = sc.asDiagonal() * G * sc.asDiagonal();
  D = sc.asDiagonal() * D * sc.asDiagonal();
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
