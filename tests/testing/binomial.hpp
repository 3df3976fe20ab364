#pragma once
// Exact binomial bounds for statistical tests: a count of n Bernoulli(p) outcomes is compared with
// the band or bound that the nominal p allows, never with a normal approximation.
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace latent::testing {

inline double log_binom_pmf(int k, int n, double p) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
         (n - k) * std::log1p(-p);
}

// Two-sided acceptance band [lo, hi] of Binomial(n, p): a count below lo has P(X ≤ count) < tail,
// above hi P(X ≥ count) < tail.
inline std::pair<int, int> binomial_band(int n, double p, double tail) {
  std::vector<double> pmf(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) pmf[static_cast<std::size_t>(k)] = std::exp(log_binom_pmf(k, n, p));
  int lo = 0, hi = n;
  double lower = pmf[0];
  while (lo < n && lower < tail) lower += pmf[static_cast<std::size_t>(++lo)];
  double upper = pmf[static_cast<std::size_t>(n)];
  while (hi > 0 && upper < tail) upper += pmf[static_cast<std::size_t>(--hi)];
  return {lo, hi};
}

// One-sided upper bound of Binomial(n, p): the smallest k with P(X > k) ≤ tail.
inline int binomial_upper(int n, double p, double tail) {
  double above = 1.0;  // P(X > k)
  for (int k = 0; k <= n; ++k) {
    above -= std::exp(log_binom_pmf(k, n, p));
    if (above <= tail) return k;
  }
  return n;
}

}  // namespace latent::testing
