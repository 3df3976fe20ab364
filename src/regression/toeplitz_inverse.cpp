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
  std::vector<double> phi(n_, 0.0), tmp(n_, 0.0);
  double v = t[0];
  log_det_ = std::log(v);
  for (std::size_t k = 1; k < n_; ++k) {
    // Σ_{j=1}^{k−1} φ_j t_{k−j}: Eigen's vectorised dot (several partial sums) of φ with t
    // reversed.
    const auto km = static_cast<Eigen::Index>(k) - 1;
    const double acc =
        t[k] - (km > 0 ? Eigen::Map<const Eigen::VectorXd>(phi.data() + 1, km)
                             .dot(Eigen::Map<const Eigen::VectorXd>(t.data() + 1, km).reverse())
                       : 0.0);
    const double r = acc / v;  // reflection coefficient
    if (!(std::abs(r) < 1.0) || !std::isfinite(r)) {
      ok_ = false;
      return;
    }
    phi[k] = r;
    if (km > 0) {  // φ_j ← φ_j − r φ_{k−j}, j < k (vectorised, through a reversed copy)
      Eigen::Map<Eigen::VectorXd> head(phi.data() + 1, km), rev(tmp.data(), km);
      rev = head.reverse();
      head -= r * rev;
    }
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
  Eigen::MatrixXd out;
  block_lower(idx, out);
  out.triangularView<Eigen::StrictlyUpper>() = out.transpose();
  return out;
}

void ToeplitzInverse::block_lower(const std::vector<Eigen::Index>& idx,
                                  Eigen::MatrixXd& out) const {
  const auto k = static_cast<Eigen::Index>(idx.size());
  out.resize(k, k);
  // S[d] = Σ_{l ≤ i} (a_l a_{l+d} − b_l b_{l+d}) for every difference d, advanced row by row (idx
  // increasing): (T⁻¹)_{i, i+d} = S[d] / v. Each l is added once: O(n²/2) multiply-adds in
  // contiguous runs, one buffer of n; column r of `out` is written from row r down (contiguous).
  std::vector<double> S(n_, 0.0);
  std::size_t l = 0;
  for (Eigen::Index r = 0; r < k; ++r) {
    const auto i = static_cast<std::size_t>(idx[static_cast<std::size_t>(r)]);
    for (; l <= i; ++l) {
      const double al = a_[l], bl = b_[l];
      const double* ap = a_.data() + l;
      const double* bp = b_.data() + l;
      const std::size_t m = n_ - l;
      for (std::size_t d = 0; d < m; ++d) S[d] += al * ap[d] - bl * bp[d];
    }
    double* col = out.col(r).data();
    for (Eigen::Index c = r; c < k; ++c)
      col[c] = S[static_cast<std::size_t>(idx[static_cast<std::size_t>(c)]) - i] / v_;
  }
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
