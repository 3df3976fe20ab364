#pragma once
// Internal: streaming Haar MODWT pyramid (MATHS 2.1) shared by the wavelet and Allan estimators.
#include <cstdint>
#include <span>
#include <vector>

namespace latent::variance::detail {

// Per level j = 1..levels (index j − 1): the sum of the squared boundary-free coefficients W_{j,t},
// t = τ_j − 1 .. N − 1, and their number M_j = N − τ_j + 1.
struct HaarSums {
  std::vector<double> sum_squares;
  std::vector<std::int64_t> count;
};

// One streaming pass over x in blocks: each block goes through every level, and level j keeps a
// ring of the last m_j = 2^{j−1} values of V_{j−1}. Extra memory Σ m_j < 2^levels ≤ N, no N×J
// matrix. The mean is removed first (Haar coefficients are invariant to it) so that long biased
// series keep their digits. Requires 2^levels ≤ N.
HaarSums haar_modwt_sums(std::span<const double> x, int levels);

// Mean of x with a blocked (pairwise-like) summation.
double accurate_mean(std::span<const double> x);

}  // namespace latent::variance::detail
