#pragma once
// Block-wise standard normal draws for the simulators: Rng::fill_normal into a small buffer, so
// the inner loops have no virtual calls and the buffer stays in L1.
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "latent/core/random.hpp"

namespace latent::process::detail {

inline constexpr std::size_t kSimChunk = 2048;

// Calls f(z, offset) for consecutive blocks of `n` N(0, 1) draws.
template <class F>
void for_each_normal_block(Rng& rng, std::size_t n, F&& f) {
  std::vector<double> buf(std::min(n, kSimChunk));
  for (std::size_t i0 = 0; i0 < n; i0 += kSimChunk) {
    const std::size_t len = std::min(kSimChunk, n - i0);
    std::span<double> z(buf.data(), len);
    rng.fill_normal(z);
    f(std::span<const double>(z), i0);
  }
}

}  // namespace latent::process::detail
