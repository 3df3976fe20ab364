// S_j(k) of projected_wv.hpp: the summed lag-k autocorrelation of v_t = D̃w_t over the coefficients
// t of level j. With u_t = Z∘w_t and c_t = A X̃ᵀw_t (A = (X̃ᵀX̃)⁻¹), v_t = u_t − X̃c_t and
//   S_j(k) = Σ_t acf_k(u_t) − Σ_b [xcorr(G_b, X̃_b) + xcorr(X̃_b, G_b)](k) + Σ_ab C_ab xcorr(X̃_a,
//   X̃_b)(k)
// with G_b = Σ_t c_{t,b} u_t and C = Σ_t c_t c_tᵀ; xcorr(x, y)(k) = Σ_i x(i) y(i + k).
// The first term needs lags k < τ only (u_t spans τ days) and comes from prefix sums of Z_i
// Z_{i+k}; the others are one FFT correlation per level.
#include "regression/projected_wv.hpp"

#include <cmath>
#include <complex>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <unsupported/Eigen/FFT>

#include "latent/core/error.hpp"

namespace latent::regression::detail {
namespace {

std::size_t fft_length(std::size_t n) {
  std::size_t L = 1;
  while (L < 2 * n) L *= 2;
  return L;
}

}  // namespace

Eigen::VectorXd ProjectedWv::expected(std::span<const double> g) const {
  LATENT_ASSERT(static_cast<Eigen::Index>(g.size()) == S.cols(), "semivariogram length");
  const Eigen::Map<const Eigen::VectorXd> gv(g.data(), static_cast<Eigen::Index>(g.size()));
  // g(0) = 0, so the k = 0 column drops out.
  return (-2.0 * (S * gv)).cwiseQuotient(M);
}

ProjectedWv projected_wv(const Design& d, int levels) {
  const auto n = d.grid_mjd.size();
  const auto N = static_cast<Eigen::Index>(n);
  const Eigen::Index p = d.X.cols();
  if (levels < 1 || (std::size_t{1} << levels) > n)
    throw InvalidArgument(
        fmt::format("{} WV levels need at least {} grid days; the series spans {}", levels,
                    std::size_t{1} << std::max(levels, 0), n));
  const Eigen::MatrixXd& X = d.X;  // zero rows on missing days
  const Eigen::MatrixXd A = (X.transpose() * X).ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  std::vector<double> Z(n);
  for (std::size_t i = 0; i < n; ++i) Z[i] = d.observed[i] ? 1.0 : 0.0;

  ProjectedWv out;
  out.S = Eigen::MatrixXd::Zero(levels, N);
  out.M.resize(levels);

  // Prefix sums of the columns (P(i) = Σ_{l<i} X̃(l)) for the Haar filter outputs X̃ᵀw_t.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(N + 1, p);
  for (Eigen::Index i = 0; i < N; ++i) P.row(i + 1) = P.row(i) + X.row(i);

  const std::size_t L = fft_length(n);
  Eigen::FFT<double> fft;
  std::vector<std::vector<std::complex<double>>> FX(static_cast<std::size_t>(p));
  {
    std::vector<double> buf(L);
    for (Eigen::Index a = 0; a < p; ++a) {
      std::fill(buf.begin(), buf.end(), 0.0);
      for (Eigen::Index i = 0; i < N; ++i) buf[static_cast<std::size_t>(i)] = X(i, a);
      fft.fwd(FX[static_cast<std::size_t>(a)], buf);
    }
  }

  std::vector<double> buf(L), corr;
  std::vector<std::complex<double>> FG, spec(L);
  for (int j = 1; j <= levels; ++j) {
    const Eigen::Index tau = Eigen::Index{1} << j, m = tau / 2, M = N - tau + 1;
    out.M(j - 1) = static_cast<double>(M);
    // F(t) = X̃ᵀ w_t for t = τ − 1 .. n − 1 (row t − τ + 1), w_t = −1/τ on the first half of the
    // window [t − τ + 1, t], +1/τ on the second.
    Eigen::MatrixXd F(M, p);
    for (Eigen::Index r = 0; r < M; ++r) {
      const Eigen::Index t = r + tau - 1;
      F.row(r) = ((P.row(t + 1) - P.row(t - m + 1)) - (P.row(t - m + 1) - P.row(t - tau + 1))) /
                 static_cast<double>(tau);
    }
    const Eigen::MatrixXd C = F * A;  // rows c_tᵀ
    const Eigen::MatrixXd CC = C.transpose() * C;
    // Prefix sums of c over t, for G_b(i) = (Z_i/τ)[Σ_{t ∈ [i, i+m−1]} c_t − Σ_{t ∈ [i+m, i+τ−1]}
    // c_t] (t restricted to the valid range τ − 1 .. n − 1).
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(M + 1, p);
    for (Eigen::Index r = 0; r < M; ++r) Q.row(r + 1) = Q.row(r) + C.row(r);
    auto csum = [&](Eigen::Index t_lo, Eigen::Index t_hi) -> Eigen::RowVectorXd {
      // Σ_{t = t_lo}^{t_hi} c_t over valid t.
      const Eigen::Index lo = std::max<Eigen::Index>(t_lo, tau - 1) - (tau - 1);
      const Eigen::Index hi = std::min<Eigen::Index>(t_hi, N - 1) - (tau - 1);
      if (hi < lo) return Eigen::RowVectorXd::Zero(p);
      return Q.row(hi + 1) - Q.row(lo);
    };
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, p);
    for (Eigen::Index i = 0; i < N; ++i) {
      if (Z[static_cast<std::size_t>(i)])
        G.row(i) = (csum(i, i + m - 1) - csum(i + m, i + tau - 1)) / static_cast<double>(tau);
    }
    std::fill(spec.begin(), spec.end(), std::complex<double>(0.0, 0.0));
    for (Eigen::Index b = 0; b < p; ++b) {
      std::fill(buf.begin(), buf.end(), 0.0);
      for (Eigen::Index i = 0; i < N; ++i) buf[static_cast<std::size_t>(i)] = G(i, b);
      fft.fwd(FG, buf);
      const auto& fx = FX[static_cast<std::size_t>(b)];
      for (std::size_t f = 0; f < L; ++f)
        spec[f] -= std::conj(FG[f]) * fx[f] + std::conj(fx[f]) * FG[f];
      for (Eigen::Index a = 0; a < p; ++a) {
        const double cab = CC(a, b);
        const auto& fa = FX[static_cast<std::size_t>(a)];
        for (std::size_t f = 0; f < L; ++f) spec[f] += cab * std::conj(fa[f]) * fx[f];
      }
    }
    fft.inv(corr, spec);
    for (Eigen::Index k = 0; k < N; ++k) out.S(j - 1, k) = corr[static_cast<std::size_t>(k)];
  }

  // Σ_t acf_k(u_t) for k < τ_j: with i = t − τ + 1 + r, the filter product w(r)w(r + k) is ±1/τ²
  // (+ when r and r + k fall in the same half) and Σ_t Z_{i} Z_{i+k} is a window sum of the prefix
  // sums PQ_k of Z_i Z_{i+k}.
  const Eigen::Index tau_max = Eigen::Index{1} << levels;
  std::vector<double> PQ(n + 1);
  for (Eigen::Index k = 0; k < std::min(tau_max, N); ++k) {
    PQ[0] = 0.0;
    for (Eigen::Index i = 0; i + k < N; ++i)
      PQ[static_cast<std::size_t>(i + 1)] =
          PQ[static_cast<std::size_t>(i)] +
          Z[static_cast<std::size_t>(i)] * Z[static_cast<std::size_t>(i + k)];
    for (int j = 1; j <= levels; ++j) {
      const Eigen::Index tau = Eigen::Index{1} << j, m = tau / 2;
      if (k >= tau) continue;
      double s = 0.0;
      for (Eigen::Index r = 0; r + k < tau; ++r) {
        const double window =
            PQ[static_cast<std::size_t>(N - tau + r + 1)] - PQ[static_cast<std::size_t>(r)];
        s += ((r < m) == (r + k < m)) ? window : -window;
      }
      out.S(j - 1, k) += s / static_cast<double>(tau * tau);
    }
  }
  return out;
}

ToeplitzProduct::ToeplitzProduct(std::span<const double> g) : n_(g.size()), L_(fft_length(n_)) {
  std::vector<double> ker(L_, 0.0);
  for (std::size_t k = 0; k < n_; ++k) ker[k] = g[k];
  for (std::size_t k = 1; k < n_; ++k) ker[L_ - k] = g[k];
  fft_.fwd(kernel_, ker);
}

Eigen::VectorXd ToeplitzProduct::operator()(const Eigen::VectorXd& x) const {
  LATENT_ASSERT(static_cast<std::size_t>(x.size()) == n_, "Toeplitz product size");
  std::vector<double> buf(L_, 0.0), res;
  for (std::size_t i = 0; i < n_; ++i) buf[i] = x(static_cast<Eigen::Index>(i));
  std::vector<std::complex<double>> fx;
  fft_.fwd(fx, buf);
  for (std::size_t f = 0; f < L_; ++f) fx[f] *= kernel_[f];
  fft_.inv(res, fx);
  Eigen::VectorXd y(static_cast<Eigen::Index>(n_));
  for (std::size_t i = 0; i < n_; ++i) y(static_cast<Eigen::Index>(i)) = res[i];
  return y;
}

Eigen::MatrixXd ToeplitzProduct::operator()(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd Y(X.rows(), X.cols());
  for (Eigen::Index c = 0; c < X.cols(); ++c) Y.col(c) = (*this)(Eigen::VectorXd(X.col(c)));
  return Y;
}

}  // namespace latent::regression::detail
