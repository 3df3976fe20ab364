#pragma once
// Expected Haar WV of regression residuals (internal; docs/regression.md "The projected WV").
//
// The residuals on the grid, zero on missing days, are ε̂ = D̃ε with D̃ = diag(Z) − X̃(X̃ᵀX̃)⁻¹X̃ᵀ (X̃
// the design with zero rows on missing days). The Haar coefficient at level j and time t is
// W = w_tᵀε̂ = v_tᵀε with v_t = D̃w_t, and Σ_i v_t(i) = 0 because the intercept is a column. So for
// any noise with stationary increments and semivariogram g,
//   E ν̂_j = (1/M_j) Σ_t Var(v_tᵀε) = −(2/M_j) Σ_{k≥1} g(k) S_j(k),  S_j(k) = Σ_t Σ_i v_t(i)
//   v_t(i+k),
// exact for the observed pattern of gaps. S depends only on the design and the mask: it is computed
// once (O(n·τ_max + J·p·L log L), L the FFT length ≥ 2n), and each evaluation of the criterion is
// then one J × n product.
#include <complex>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/FFT>

#include "latent/regression/design.hpp"

namespace latent::regression::detail {

struct ProjectedWv {
  Eigen::MatrixXd S;  // levels × n: S_j(k)
  Eigen::VectorXd M;  // M_j = n − τ_j + 1 coefficients per level
  // ν_j for the semivariogram g (g.size() == n, g[0] = 0).
  Eigen::VectorXd expected(std::span<const double> g) const;
};

// Throws InvalidArgument if the grid is too short for `levels`.
ProjectedWv projected_wv(const Design& d, int levels);

// y = T x for the symmetric Toeplitz T_{il} = g(|i − l|), x of length n = g.size(), by FFT.
class ToeplitzProduct {
 public:
  explicit ToeplitzProduct(std::span<const double> g);
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd operator()(const Eigen::MatrixXd& X) const;

 private:
  std::size_t n_ = 0, L_ = 0;
  std::vector<std::complex<double>> kernel_;
  mutable Eigen::FFT<double> fft_;  // its twiddle factors are kept between products
};

}  // namespace latent::regression::detail
