// Circulant embedding: with c the first row of the M×M circulant C whose top-left n×n block is the
// Toeplitz covariance, C = F diag(λ) F*/M with λ = DFT(c) real. If every λ_k ≥ 0 and Z_k = A_k +
// iB_k with A, B iid N(0, 1), then Y = DFT(√(λ/M) ∘ Z) has Re Y ~ N(0, C) exactly; its first n
// entries are the series.
#include "process/circulant.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "latent/core/error.hpp"
#include "process/number_text.hpp"

namespace latent::process::detail {
namespace {

std::size_t next_pow2(std::size_t n) {
  std::size_t m = 2;
  while (m < n) m *= 2;
  return m;
}

}  // namespace

void simulate_circulant_add(Rng& rng, std::span<double> out, const AutocovarianceSequence& gamma,
                            std::string_view code, std::size_t min_size) {
  const std::size_t n = out.size();
  if (n == 0) return;
  if (n == 1) {
    double g0 = 0.0;
    gamma(std::span<double>(&g0, 1));
    out[0] += std::sqrt(g0) * rng.normal();
    return;
  }
  const std::size_t M0 = next_pow2(std::max(2 * n, min_size));
  Eigen::FFT<double> fft;
  std::vector<double> c, lam(0);
  std::vector<std::complex<double>> spec;
  std::size_t M = M0;
  double worst = 0.0;
  for (; M <= 8 * M0; M *= 2) {
    std::vector<double> half(M / 2 + 1);
    gamma(half);
    c.assign(M, 0.0);
    for (std::size_t k = 0; k <= M / 2; ++k) c[k] = half[k];
    for (std::size_t k = 1; k < M / 2; ++k) c[M - k] = half[k];
    fft.fwd(spec, c);
    // Rounding of an M-point FFT: ≲ eps·log2(M)·Σ|c_k|; a margin of 16 above that.
    double abs_sum = 0.0;
    for (double v : c) abs_sum += std::abs(v);
    const double tol =
        16.0 * std::numeric_limits<double>::epsilon() * std::log2(double(M)) * abs_sum;
    worst = 0.0;
    for (const auto& z : spec) worst = std::min(worst, z.real());
    if (worst >= -tol) break;
  }
  if (M > 8 * M0) {
    throw InvalidArgument(
        std::string(code) + " simulate: the circulant embedding of its " +
        "autocovariance is not non-negative definite for n = " + std::to_string(n) +
        " even at size " + std::to_string(8 * M0) + " (most negative eigenvalue " +
        format_double(worst) + "); expected a shorter series or a shorter correlation range");
  }
  std::vector<double> z(2 * M);
  rng.fill_normal(z);
  std::vector<std::complex<double>> w(M), y;
  const double inv_m = 1.0 / static_cast<double>(M);
  for (std::size_t k = 0; k < M; ++k) {
    const double s = std::sqrt(std::max(spec[k].real(), 0.0) * inv_m);
    w[k] = {s * z[2 * k], s * z[2 * k + 1]};
  }
  fft.fwd(y, w);
  for (std::size_t i = 0; i < n; ++i) out[i] += y[i].real();
}

}  // namespace latent::process::detail
