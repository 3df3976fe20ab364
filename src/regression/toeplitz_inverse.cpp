// Durbin recursion and the Gohberg–Semencul products (toeplitz_inverse.hpp).
#include "regression/toeplitz_inverse.hpp"

#include <cmath>

namespace latent::regression::detail {

ToeplitzInverse::ToeplitzInverse(std::span<const double> t) : n_(t.size()) {
  L_ = 1;
  while (L_ < 2 * n_) L_ *= 2;
  if (n_ == 0 || !(t[0] > 0.0)) {
    ok_ = false;
    return;
  }
  // Durbin: φ^{(k)} solves the order-k Yule–Walker equations; v_k its prediction-error variance.
  std::vector<double> phi(n_, 0.0), prev(n_, 0.0);
  double v = t[0];
  log_det_ = std::log(v);
  for (std::size_t k = 1; k < n_; ++k) {
    double acc = t[k];
    for (std::size_t j = 1; j < k; ++j) acc -= phi[j] * t[k - j];
    const double r = acc / v;  // reflection coefficient
    if (!(std::abs(r) < 1.0) || !std::isfinite(r)) {
      ok_ = false;
      return;
    }
    prev = phi;
    phi[k] = r;
    for (std::size_t j = 1; j < k; ++j) phi[j] = prev[j] - r * prev[k - j];
    v *= (1.0 - r * r);
    if (!(v > 0.0)) {
      ok_ = false;
      return;
    }
    log_det_ += std::log(v);
  }
  v_ = v;
  std::vector<double> a(L_, 0.0), b(L_, 0.0);
  a[0] = 1.0;
  for (std::size_t j = 1; j < n_; ++j) a[j] = -phi[j];
  for (std::size_t j = 1; j < n_; ++j) b[j] = a[n_ - j];
  fft_.fwd(fa_, a);
  fft_.fwd(fb_, b);
  a_.assign(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(n_));
  b_.assign(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n_));
}

Eigen::MatrixXd ToeplitzInverse::block(const std::vector<Eigen::Index>& idx) const {
  const auto k = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd out(k, k);
  // Pairs (r ≤ c) by difference d = idx[c] − idx[r]; within a bucket in increasing idx[r].
  std::vector<std::vector<std::pair<Eigen::Index, Eigen::Index>>> by_d(n_);
  for (Eigen::Index r = 0; r < k; ++r)
    for (Eigen::Index c = r; c < k; ++c)
      by_d[static_cast<std::size_t>(idx[static_cast<std::size_t>(c)] -
                                    idx[static_cast<std::size_t>(r)])]
          .push_back({r, c});
  for (std::size_t d = 0; d < n_; ++d) {
    const auto& pairs = by_d[d];
    if (pairs.empty()) continue;
    double sum = 0.0;
    std::size_t l = 0;
    for (const auto& [r, c] : pairs) {
      const auto i = static_cast<std::size_t>(idx[static_cast<std::size_t>(r)]);
      for (; l <= i; ++l) sum += a_[l] * a_[l + d] - b_[l] * b_[l + d];
      out(r, c) = out(c, r) = sum / v_;
    }
  }
  return out;
}

Eigen::VectorXd ToeplitzInverse::lower(const std::vector<std::complex<double>>& kernel,
                                       const Eigen::VectorXd& y) const {
  std::vector<double> buf(L_, 0.0), out;
  for (std::size_t i = 0; i < n_; ++i) buf[i] = y(static_cast<Eigen::Index>(i));
  std::vector<std::complex<double>> f;
  fft_.fwd(f, buf);
  for (std::size_t k = 0; k < L_; ++k) f[k] *= kernel[k];
  fft_.inv(out, f);
  Eigen::VectorXd r(static_cast<Eigen::Index>(n_));
  for (std::size_t i = 0; i < n_; ++i) r(static_cast<Eigen::Index>(i)) = out[i];
  return r;
}

Eigen::VectorXd ToeplitzInverse::solve(const Eigen::VectorXd& y) const {
  // L(c)ᵀ = J L(c) J (J the reversal).
  auto lower_t = [&](const std::vector<std::complex<double>>& k, const Eigen::VectorXd& x) {
    return Eigen::VectorXd(lower(k, x.reverse()).reverse());
  };
  return (lower(fa_, lower_t(fa_, y)) - lower(fb_, lower_t(fb_, y))) / v_;
}

Eigen::MatrixXd ToeplitzInverse::solve(const Eigen::MatrixXd& Y) const {
  Eigen::MatrixXd X(Y.rows(), Y.cols());
  for (Eigen::Index c = 0; c < Y.cols(); ++c) X.col(c) = solve(Eigen::VectorXd(Y.col(c)));
  return X;
}

}  // namespace latent::regression::detail
