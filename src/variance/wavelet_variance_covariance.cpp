// Covariance of the wavelet-variance vector (MATHS 2.4): from data and exactly from a model.
#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "latent/core/error.hpp"
#include "latent/variance/wavelet_variance.hpp"
#include "variance/haar_pyramid.hpp"

namespace latent::variance {
namespace {

using real = long double;

// Number of pairs (s, t) with s ∈ [a_j, n−1], t ∈ [a_k, n−1] and t − s = h.
real overlap_count(std::int64_t n, std::int64_t a_j, std::int64_t a_k, std::int64_t h) {
  const std::int64_t lo = std::max(a_j, a_k - h);
  const std::int64_t hi = std::min(n - 1, n - 1 - h);
  return hi >= lo ? static_cast<real>(hi - lo + 1) : 0;
}

// v on lags [−e, e] (index h + e). Forward box: Σ_{l<m} v(h − l); backward: Σ_{l<m} v(h + l).
void box_forward(std::vector<real>& v, std::int64_t m) {
  std::vector<real> p(v.size() + 1, 0);
  for (std::size_t i = 0; i < v.size(); ++i) p[i + 1] = p[i] + v[i];
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto lo = static_cast<std::int64_t>(i) - m + 1;
    v[i] = p[i + 1] - p[static_cast<std::size_t>(std::max<std::int64_t>(lo, 0))];
  }
}
void box_backward(std::vector<real>& v, std::int64_t m) {
  std::vector<real> p(v.size() + 1, 0);
  for (std::size_t i = 0; i < v.size(); ++i) p[i + 1] = p[i] + v[i];
  const auto n = static_cast<std::int64_t>(v.size());
  for (std::int64_t i = 0; i < n; ++i) v[i] = p[std::min(i + m, n)] - p[i];
}

void check_levels(int levels, std::int64_t n, const char* fn) {
  if (n < 4)
    throw InvalidArgument(std::string(fn) + ": n = " + std::to_string(n) + ", expected ≥ 4");
  int jmax = 0;
  while ((std::int64_t{2} << jmax) <= n) ++jmax;
  if (levels < 1 || levels > jmax)
    throw InvalidArgument(std::string(fn) + ": levels = " + std::to_string(levels) +
                          ", expected 1.." + std::to_string(jmax) +
                          " for n = " + std::to_string(n));
}

}  // namespace

Eigen::MatrixXd wavelet_variance_covariance_model(const std::function<double(std::int64_t)>& acf,
                                                  double mean_increment, int levels,
                                                  std::int64_t n) {
  check_levels(levels, n, "wavelet_variance_covariance_model");
  if (!acf) throw InvalidArgument("wavelet_variance_covariance_model: empty autocovariance");
  // Support of γ_Δ: evaluate until 64 consecutive lags are negligible (or n − 1).
  std::vector<real> g{static_cast<real>(acf(0))};
  if (!std::isfinite(static_cast<double>(g[0])) || g[0] < 0)
    throw InvalidArgument("wavelet_variance_covariance_model: increment autocovariance(0) = " +
                          std::to_string(static_cast<double>(g[0])) + ", expected finite ≥ 0");
  const real tiny = 1e-17L * std::fabs(g[0]);
  int quiet = 0;
  for (std::int64_t h = 1; h < n && quiet < 64; ++h) {
    const real v = acf(h);
    g.push_back(v);
    quiet = std::fabs(v) <= tiny ? quiet + 1 : 0;
  }
  const auto K = static_cast<std::int64_t>(g.size()) - 1;

  Eigen::MatrixXd cov(levels, levels);
  for (int j = 1; j <= levels; ++j) {
    for (int k = j; k <= levels; ++k) {
      const std::int64_t tj = std::int64_t{1} << j, tk = std::int64_t{1} << k;
      const std::int64_t mj = tj / 2, mk = tk / 2;
      // W_{j,t} = Σ_l g_j(l) ΔX_{t−l}, g_j = (1/τ_j) box_{m_j} ∗ box_{m_j} (triangle), so
      // γ_jk(h) = Cov(W_{j,t}, W_{k,t+h}) = (1/(τ_j τ_k)) F_{m_k}² B_{m_j}² γ_Δ (h).
      const std::int64_t e = std::min(n - 1, K + tj + tk);
      std::vector<real> v(static_cast<std::size_t>(2 * e + 1), 0);
      for (std::int64_t h = -std::min(K, e); h <= std::min(K, e); ++h) v[h + e] = g[std::abs(h)];
      box_backward(v, mj);
      box_backward(v, mj);
      box_forward(v, mk);
      box_forward(v, mk);
      const real scale = 1.0L / (static_cast<real>(tj) * static_cast<real>(tk));
      // μ_j = E[ΔX] Σ_l g_j(l) = E[ΔX] m_j² / τ_j.
      const real mu_j = mean_increment * static_cast<real>(mj) * mj / tj;
      const real mu_k = mean_increment * static_cast<real>(mk) * mk / tk;
      // Isserlis: Cov(W_s², W_t²) = 2γ² + 4μ_jμ_kγ, summed over the overlapping index pairs.
      real s = 0;
      for (std::int64_t h = -e; h <= e; ++h) {
        const real c = v[h + e] * scale;
        const real cnt = overlap_count(n, tj - 1, tk - 1, h);
        if (cnt > 0) s += cnt * (2 * c * c + 4 * mu_j * mu_k * c);
      }
      const real mjc = static_cast<real>(n - tj + 1), mkc = static_cast<real>(n - tk + 1);
      cov(j - 1, k - 1) = cov(k - 1, j - 1) = static_cast<double>(s / (mjc * mkc));
    }
  }
  return cov;
}

Eigen::MatrixXd wavelet_variance_covariance(std::span<const double> x, int levels,
                                            std::int64_t max_lag) {
  const auto n = static_cast<std::int64_t>(x.size());
  check_levels(levels, n, "wavelet_variance_covariance");
  if (max_lag < 0)
    throw InvalidArgument("wavelet_variance_covariance: max_lag = " + std::to_string(max_lag) +
                          ", expected 0 (automatic) or > 0");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw InvalidArgument("wavelet_variance_covariance: x[" + std::to_string(i) +
                            "] is not finite");
  // Coefficient series of every level, aligned on t = 0..n−1 (zeros before τ_j − 1). This
  // estimator keeps O(N·J) memory (intended for GMWM-sized series); WV itself never does.
  const double mean = detail::accurate_mean(x);
  std::vector<double> vprev(x.begin(), x.end());
  for (double& v : vprev) v -= mean;
  std::int64_t fft_n = 1;
  while (fft_n < 2 * n) fft_n *= 2;
  Eigen::FFT<double> fft;
  std::vector<std::vector<std::complex<double>>> spectra(levels);
  std::vector<double> means(levels);
  std::vector<double> vnext(n);
  for (int j = 1; j <= levels; ++j) {
    const std::int64_t m = std::int64_t{1} << (j - 1);
    std::vector<double> w(fft_n, 0.0);
    double s = 0;
    for (std::int64_t t = n - 1; t >= m; --t) {
      w[t] = 0.5 * (vprev[t] - vprev[t - m]);
      vnext[t] = 0.5 * (vprev[t] + vprev[t - m]);
    }
    const std::int64_t a = (std::int64_t{2} << (j - 1)) - 1;
    for (std::int64_t t = 0; t < a; ++t) w[t] = 0;  // boundary coefficients out
    for (std::int64_t t = a; t < n; ++t) s += w[t];
    means[j - 1] = s / static_cast<double>(n - a);
    for (std::int64_t t = a; t < n; ++t) w[t] -= means[j - 1];
    std::copy(vnext.begin() + m, vnext.end(), vprev.begin() + m);
    fft.fwd(spectra[j - 1], w);
  }
  Eigen::MatrixXd cov(levels, levels);
  std::vector<std::complex<double>> prod(fft_n);
  std::vector<double> cc;
  for (int j = 1; j <= levels; ++j)
    for (int k = j; k <= levels; ++k) {
      for (std::int64_t i = 0; i < fft_n; ++i)
        prod[i] = std::conj(spectra[j - 1][i]) * spectra[k - 1][i];
      fft.inv(cc, prod);  // cc[h] = Σ_t W_j(t) W_k(t + h), circular in fft_n ≥ 2n (no wrap)
      const std::int64_t tj = std::int64_t{1} << j, tk = std::int64_t{1} << k;
      const std::int64_t mj = n - tj + 1, mk = n - tk + 1;
      const std::int64_t mmin = std::min(mj, mk);
      // Automatic lag window: the coefficient cross-covariance of white-noise-like inputs is
      // supported on |h| < τ_j + τ_k; beyond it the estimated lags only add noise.
      const std::int64_t L = std::min(mmin - 1, max_lag > 0 ? max_lag : tj + tk);
      long double s = 0;
      for (std::int64_t h = -L; h <= L; ++h) {
        const double c = cc[(h + fft_n) % fft_n] / static_cast<double>(mmin);
        s += 2.0L * c * c + 4.0L * means[j - 1] * means[k - 1] * c;
      }
      cov(j - 1, k - 1) = cov(k - 1, j - 1) = static_cast<double>(s / mmin);
    }
  return cov;
}

}  // namespace latent::variance
