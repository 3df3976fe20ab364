#include "variance/haar_pyramid.hpp"

#include <algorithm>
#include <cstddef>

#include "latent/core/error.hpp"

namespace latent::variance::detail {
namespace {

constexpr std::int64_t kBlock = 2048;  // samples per block: the small levels stay in L1/L2

// One level over one block: prev[i] = V_{j−1, t−m}, cur[i] = V_{j−1, t}; writes V_j into out and
// returns Σ W² over i ≥ from. Four partial sums let the compiler pipeline and vectorise.
double level_block(const double* __restrict cur, const double* __restrict prev,
                   double* __restrict out, std::int64_t from, std::int64_t len) {
  std::int64_t i = 0;
  for (; i < from && i < len; ++i) out[i] = 0.5 * (cur[i] + prev[i]);
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
  for (; i + 4 <= len; i += 4) {
    const double w0 = cur[i] - prev[i], w1 = cur[i + 1] - prev[i + 1];
    const double w2 = cur[i + 2] - prev[i + 2], w3 = cur[i + 3] - prev[i + 3];
    out[i] = 0.5 * (cur[i] + prev[i]);
    out[i + 1] = 0.5 * (cur[i + 1] + prev[i + 1]);
    out[i + 2] = 0.5 * (cur[i + 2] + prev[i + 2]);
    out[i + 3] = 0.5 * (cur[i + 3] + prev[i + 3]);
    a0 += w0 * w0;
    a1 += w1 * w1;
    a2 += w2 * w2;
    a3 += w3 * w3;
  }
  for (; i < len; ++i) {
    const double w = cur[i] - prev[i];
    out[i] = 0.5 * (cur[i] + prev[i]);
    a0 += w * w;
  }
  return 0.25 * ((a0 + a1) + (a2 + a3));  // W = ½(cur − prev)
}

}  // namespace

double accurate_mean(std::span<const double> x) {
  long double total = 0;
  for (std::size_t c = 0; c < x.size(); c += kBlock) {
    const std::size_t e = std::min(x.size(), c + kBlock);
    double a0 = 0, a1 = 0;
    std::size_t i = c;
    for (; i + 2 <= e; i += 2) {
      a0 += x[i];
      a1 += x[i + 1];
    }
    if (i < e) a0 += x[i];
    total += static_cast<long double>(a0) + a1;
  }
  return x.empty() ? 0.0 : static_cast<double>(total / static_cast<long double>(x.size()));
}

HaarSums haar_modwt_sums(std::span<const double> x, int levels) {
  const auto n = static_cast<std::int64_t>(x.size());
  LATENT_ASSERT(levels >= 1 && levels < 62 && (std::int64_t{1} << levels) <= n,
                "haar_modwt_sums: levels out of range");
  const double mean = accurate_mean(x);

  std::vector<std::int64_t> ring_offset(levels + 1, 0);
  for (int j = 1; j <= levels; ++j)
    ring_offset[j] = ring_offset[j - 1] + (std::int64_t{1} << (j - 1));
  std::vector<double> rings(static_cast<std::size_t>(ring_offset[levels]), 0.0);
  std::vector<double> cur(kBlock), nxt(kBlock), tmp(2 * kBlock);
  std::vector<long double> totals(levels, 0.0L);

  for (std::int64_t c = 0; c < n; c += kBlock) {
    const std::int64_t len = std::min(kBlock, n - c);
    for (std::int64_t i = 0; i < len; ++i) cur[i] = x[c + i] - mean;
    for (int j = 1; j <= levels; ++j) {
      const std::int64_t m = std::int64_t{1} << (j - 1);
      double* ring = rings.data() + ring_offset[j - 1];
      // First boundary-free coefficient at t = τ_j − 1 = 2m − 1 (MATHS 2.1).
      const std::int64_t from = std::clamp<std::int64_t>(2 * m - 1 - c, 0, len);
      double s = 0;
      if (m >= kBlock) {
        // Ring slot t mod m holds V_{j−1, t−m}; c and m are multiples of kBlock, so the slice of
        // this block is contiguous. Read it as `prev`, then overwrite it with this block.
        double* slice = ring + (c & (m - 1));
        s = level_block(cur.data(), slice, nxt.data(), from, len);
        std::copy(cur.data(), cur.data() + len, slice);
      } else {
        // Small lag: prev is the ring (last m values of V_{j−1}) for i < m, then this block.
        const std::int64_t head = std::min(m, len);
        s = level_block(cur.data(), ring, nxt.data(), from, head);
        if (len > m)
          s += level_block(cur.data() + m, cur.data(), nxt.data() + m,
                           std::max<std::int64_t>(from - m, 0), len - m);
        if (len >= m) {
          std::copy(cur.data() + len - m, cur.data() + len, ring);
        } else {  // partial last block shorter than m: shift the ring
          std::copy(ring + len, ring + m, tmp.data());
          std::copy(cur.data(), cur.data() + len, tmp.data() + (m - len));
          std::copy(tmp.data(), tmp.data() + m, ring);
        }
      }
      totals[j - 1] += s;
      std::swap(cur, nxt);
    }
  }

  HaarSums out;
  out.sum_squares.resize(levels);
  out.count.resize(levels);
  for (int j = 1; j <= levels; ++j) {
    out.sum_squares[j - 1] = static_cast<double>(totals[j - 1]);
    out.count[j - 1] = n - (std::int64_t{1} << j) + 1;
  }
  return out;
}

}  // namespace latent::variance::detail
