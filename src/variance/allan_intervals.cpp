// Confidence intervals of Allan-type deviations as Stable32 computes them: power-law noise α per τ
// (given, or identified by the lag-1 autocorrelation method of Riley & Greenhall 2004, with the
// B1 bias-ratio method when too few averaged points remain), EDF by Greenhall & Riley (2003), and
// χ² quantiles at the requested confidence.
#include <algorithm>
#include <cmath>
#include <vector>

#include "latent/core/distributions.hpp"
#include "variance/allan_intervals.hpp"

namespace latent::variance::detail {
namespace {

// Lag-1 autocorrelation of the d-th difference w_k = Σ_j (−1)^{d−j} C(d, j) z_{k+j} of the series
// z_0..z_{n−1} given by `z(k)`, without storing either (two passes: mean, then the sums).
template <class Z>
double lag1_of_difference(const Z& z, std::int64_t n, int d) {
  double c[4] = {1, 0, 0, 0};  // coefficients of (E − 1)^d
  for (int k = 0; k < d; ++k) {
    for (int j = k + 1; j > 0; --j) c[j] = c[j - 1] - c[j];
    c[0] = -c[0];
  }
  const std::int64_t nw = n - d;
  auto w = [&](std::int64_t k) {
    double s = 0;
    for (int j = 0; j <= d; ++j) s += c[j] * z(k + j);
    return s;
  };
  double mean = 0;
  for (std::int64_t k = 0; k < nw; ++k) mean += w(k);
  mean /= static_cast<double>(nw);
  double num = 0, den = 0, prev = w(0) - mean;
  den = prev * prev;
  for (std::int64_t k = 1; k < nw; ++k) {
    const double a = w(k) - mean;
    den += a * a;
    num += prev * a;
    prev = a;
  }
  return den > 0 ? num / den : 0.0;
}

// Series the noise identification works on at averaging factor m, from the phase x (given, or
// x = [0, cumsum(y − ȳ)]·τ₀ of frequency data): phase decimated by m, or the frequency averaged
// over disjoint clusters of m, which are the m-lag differences of x (scaled by 1/(mτ₀) and shifted
// by ȳ, neither of which changes an autocorrelation or a variance ratio). O(N/m), never O(N) per τ.
// Stable32 uses the same identification for every variance type (its MDEV/TDEV tables print the
// OADEV α), and so do we.
std::vector<double> prepare(std::span<const double> x, bool phase, std::int64_t m) {
  std::vector<double> z;
  const auto n = static_cast<std::int64_t>(x.size());
  if (phase) {
    z.reserve(static_cast<std::size_t>((n + m - 1) / m));
    for (std::int64_t i = 0; i < n; i += m) z.push_back(x[i]);
  } else {
    z.reserve(static_cast<std::size_t>((n - 1) / m));
    for (std::int64_t i = 0; i + m < n; i += m) z.push_back(x[i + m] - x[i]);
  }
  return z;
}

// Barnes' bias ratio B1(N, μ) = N(1 − N^μ) / (2(N − 1)(1 − 2^μ)), μ = 0 as the limit.
double b1_theory(double n, double mu) {
  if (mu == 0.0) return n * std::log(n) / (2.0 * (n - 1.0) * std::log(2.0));
  return n * (1.0 - std::pow(n, mu)) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, mu)));
}

int b1_noise(const std::vector<double>& freq_means) {
  const auto n = static_cast<double>(freq_means.size());
  double mean = 0;
  for (double v : freq_means) mean += v;
  mean /= n;
  double ss = 0, av = 0;
  for (std::size_t i = 0; i < freq_means.size(); ++i) {
    ss += (freq_means[i] - mean) * (freq_means[i] - mean);
    if (i + 1 < freq_means.size())
      av += (freq_means[i + 1] - freq_means[i]) * (freq_means[i + 1] - freq_means[i]);
  }
  const double b1 = (ss / (n - 1.0)) / (av / (2.0 * (n - 1.0)));
  // α = −2, −1, 0, ≥1 ↔ μ = 1, 0, −1, −2; decide on the log scale at the geometric means.
  const int alphas[] = {-2, -1, 0, 1};
  const double mus[] = {1.0, 0.0, -1.0, -2.0};
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    const double boundary = std::sqrt(b1_theory(n, mus[i - 1]) * b1_theory(n, mus[i]));
    if (b1 < boundary) best = i;
  }
  return alphas[best];
}

// Howe's total-variance EDF for the FM noises, b·(N/m) − c (SP 1065, TOTVAR EDF table).
double total_edf(int alpha, std::int64_t m, std::int64_t n_phase) {
  struct Bc {
    double b, c;
  };
  constexpr Bc tab[] = {{0.93, 0.36}, {1.17, 0.22}, {1.50, 0.0}};  // RWFM, FFM, WFM
  const double r = static_cast<double>(n_phase) / static_cast<double>(m);
  const auto& bc = tab[std::clamp(alpha + 2, 0, 2)];
  return std::max(bc.b * r - bc.c, 0.0);
}

}  // namespace

bool intervals_defined(AllanType t) {
  switch (t) {
    case AllanType::modified_total:
    case AllanType::hadamard_total:
    case AllanType::theo1:
    case AllanType::mtie:
    case AllanType::tie_rms:
      return false;
    default:
      return true;
  }
}

double equivalent_dof(AllanType t, int alpha, std::int64_t m, std::int64_t n) {
  switch (t) {
    case AllanType::overlapping:
      return greenhall_edf(alpha, 2, m, m, m, n);
    case AllanType::non_overlapping:
      return greenhall_edf(alpha, 2, m, m, 1, n);
    case AllanType::modified:
      return greenhall_edf(alpha, 2, m, 1, m, n);
    case AllanType::hadamard:
      return greenhall_edf(alpha, 3, m, m, m, n);
    case AllanType::hadamard_non_overlapping:
      return greenhall_edf(alpha, 3, m, m, 1, n);
    case AllanType::total: {
      // FM noises: Howe's b·N/m − c. PM noises, which its table leaves out, as Stable32's totdev
      // intervals imply (tests/variance/stable32_total_reference_test.cpp): white PM the
      // overlapping Allan EDF, flicker PM the overlapping Allan approximation of SP 1065,
      // exp(√(ln((N − 1)/2m) · ln((2m + 1)(N − 1)/4))).
      if (alpha <= 0) return total_edf(alpha, m, n);
      if (alpha == 2) return greenhall_edf(alpha, 2, m, m, m, n);
      const double nm1 = static_cast<double>(n - 1), md = static_cast<double>(m);
      const double a = std::log(nm1 / (2.0 * md)), b = std::log((2.0 * md + 1.0) * nm1 / 4.0);
      return a > 0 && b > 0 ? std::exp(std::sqrt(a * b)) : 0.0;
    }
    case AllanType::modified_total:
    case AllanType::hadamard_total:
      // Not yet: Stable32's intervals for these imply EDFs that neither Howe's tables nor the
      // Greenhall EDF of the modified Allan / overlapping Hadamard variance reproduce.
    case AllanType::theo1:
    case AllanType::mtie:
    case AllanType::tie_rms:
      return 0.0;
  }
  return 0.0;
}

int identify_noise(std::span<const double> x, bool phase, std::int64_t m, AllanType type) {
  const auto n_x = static_cast<std::int64_t>(x.size());
  // The series prepare() would store, read in place: phase decimated by m, or frequency cluster
  // means as m-lag differences of x.
  const std::int64_t n_z = phase ? (n_x + m - 1) / m : (n_x - 1) / m;
  auto z_phase = [&](std::int64_t k) { return x[k * m]; };
  auto z_freq = [&](std::int64_t k) { return x[(k + 1) * m] - x[k * m]; };
  const int dmax = (type == AllanType::hadamard || type == AllanType::hadamard_non_overlapping ||
                    type == AllanType::hadamard_total)
                       ? 3
                       : 2;
  if (n_z >= 30) {
    for (int d = 0;; ++d) {
      const double r1 =
          phase ? lag1_of_difference(z_phase, n_z, d) : lag1_of_difference(z_freq, n_z, d);
      const double delta = r1 / (1.0 + r1);
      if (delta < 0.25 || d >= dmax) {
        const double p = -2.0 * (delta + d);
        int alpha = static_cast<int>(std::lround(p)) + (phase ? 2 : 0);
        return std::clamp(alpha, -2, 2);
      }
    }
  }
  // Few points: B1 ratio on frequency cluster means (the m-lag differences of x, for phase and
  // frequency data alike).
  const std::vector<double> f = prepare(x, false, m);
  if (f.size() < 3) return 0;
  const int a = b1_noise(f);
  if (a < 1) return a;
  // B1 cannot tell white/flicker PM from each other (same μ) and is noisy with few points: decide
  // between white FM, flicker PM and white PM by R(n) = MVAR/AVAR (Stable32's second ratio), with
  // theory 1/2, 3.37/(1.038 + 3 ln(π m)) (f_h = 1/(2τ₀)) and 1/m, split at geometric means.
  const auto n = static_cast<std::int64_t>(x.size());
  if (n < 3 * m + 1) return a;
  auto d2 = [&](std::int64_t i) { return x[i + 2 * m] - 2.0 * x[i + m] + x[i]; };
  double av = 0, mv = 0;
  for (std::int64_t i = 0; i + 2 * m < n; ++i) av += d2(i) * d2(i);
  av /= static_cast<double>(n - 2 * m);
  double inner = 0;
  for (std::int64_t i = 0; i < m; ++i) inner += d2(i);
  mv = inner * inner;
  for (std::int64_t j = 1; j + 3 * m <= n; ++j) {
    inner += d2(j + m - 1) - d2(j - 1);
    mv += inner * inner;
  }
  mv /= static_cast<double>(n - 3 * m + 1) * static_cast<double>(m) * static_cast<double>(m);
  const double ratio = mv / av;
  const double md = static_cast<double>(m);
  const double r_wfm = 0.5, r_fpm = 3.37 / (1.038 + 3.0 * std::log(3.141592653589793 * md)),
               r_wpm = 1.0 / md;
  if (ratio > std::sqrt(r_wfm * r_fpm)) return 0;
  if (ratio > std::sqrt(r_fpm * r_wpm)) return 1;
  return 2;
}

void fill_allan_intervals(AllanResult& r, std::span<const double> x, bool phase_input,
                          const AllanOptions& opt) {
  const auto n_phase = static_cast<std::int64_t>(x.size());
  const double p_hi = 0.5 * (1.0 + opt.confidence);
  const double p_lo = 0.5 * (1.0 - opt.confidence);
  if (!intervals_defined(r.type)) return;
  for (std::size_t i = 0; i < r.m.size(); ++i) {
    const std::int64_t m = r.m[i];
    const int alpha =
        opt.noise_alpha ? *opt.noise_alpha : identify_noise(x, phase_input, m, r.type);
    r.alpha[i] = alpha;
    const double edf = equivalent_dof(r.type, alpha, m, n_phase);
    const double dev = r.deviation[i];
    if (edf > 0 && std::isfinite(dev)) {
      r.edf[i] = edf;
      r.dev_low[i] = dev * std::sqrt(edf / chi2_quantile(p_hi, edf));
      r.dev_high[i] = dev * std::sqrt(edf / chi2_quantile(p_lo, edf));
    } else if (std::isfinite(dev) && r.n_terms[i] > 0) {
      // Rough fallback (MATHS 3.3): relative error 1/√(2(N/m − 1)) of the deviation.
      const double k = static_cast<double>(n_phase - 1) / static_cast<double>(m);
      const double e = normal_quantile(p_hi) / std::sqrt(2.0 * std::max(k - 1.0, 1.0));
      r.dev_low[i] = dev * std::max(1.0 - e, 1e-3);
      r.dev_high[i] = dev * (1.0 + e);
    }
  }
}

}  // namespace latent::variance::detail
