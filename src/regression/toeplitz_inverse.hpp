#pragma once
// The inverse of a symmetric positive definite Toeplitz matrix T (first column t) in
// Gohberg–Semencul form, from the Durbin recursion (internal; the MLE baseline of regress.hpp):
//   T⁻¹ = (1/v) [L(a) L(a)ᵀ − L(b) L(b)ᵀ],  a = (1, −φ₁, …, −φ_{n−1}),  b = (0, a_{n−1}, …, a₁),
// φ the order-(n − 1) prediction coefficients, v their prediction-error variance, L(c) the lower
// triangular Toeplitz matrix with first column c. O(n²) to build, log det T = Σ_k log v_k on the
// way, then T⁻¹y in O(n log n) (four FFT convolutions).
#include <complex>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/FFT>

namespace latent::regression::detail {

class ToeplitzInverse {
 public:
  // ok() is false when T is not (numerically) positive definite.
  explicit ToeplitzInverse(std::span<const double> t);
  bool ok() const { return ok_; }
  double log_det() const { return log_det_; }
  Eigen::VectorXd solve(const Eigen::VectorXd& y) const;  // T⁻¹ y
  Eigen::MatrixXd solve(const Eigen::MatrixXd& Y) const;
  // (T⁻¹)_{idx, idx} for strictly increasing indices, from the Gohberg–Semencul sums along each
  // diagonal: (T⁻¹)_{i, i+d} = (1/v) Σ_{l=0}^{i} (a_l a_{l+d} − b_l b_{l+d}), accumulated for all d
  // at once as i grows: O(n · max idx) ≤ O(n²) time, O(n + |idx|²) memory, instead of |idx|
  // products.
  Eigen::MatrixXd block(const std::vector<Eigen::Index>& idx) const;
  // The same, only its lower triangle written, into `out` (resized; its memory reused).
  void block_lower(const std::vector<Eigen::Index>& idx, Eigen::MatrixXd& out) const;

 private:
  Eigen::VectorXd lower(const std::vector<std::complex<double>>& kernel,
                        const Eigen::VectorXd& y) const;  // L(c) y
  std::size_t n_ = 0, L_ = 0;
  bool ok_ = true;
  double log_det_ = 0.0, v_ = 0.0;
  std::vector<double> a_, b_;  // the generators (length n)
  std::vector<std::complex<double>> fa_, fb_;
  mutable Eigen::FFT<double> fft_;  // keeps its twiddle factors between products (not shared
                                    // between threads: one ToeplitzInverse per evaluation)
};

}  // namespace latent::regression::detail
