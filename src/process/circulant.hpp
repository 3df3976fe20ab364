#pragma once
// Exact simulation of a stationary Gaussian series by circulant embedding (Davies & Harte 1987;
// Dietrich & Newsam 1997), for the processes without a finite state (PL, MATERN, FL increments).
#include <cstddef>
#include <functional>
#include <span>
#include <string_view>

#include "latent/core/random.hpp"

namespace latent::process::detail {

// Fills c[0..c.size()−1] with γ(0), γ(1), …; must be O(c.size()).
using AutocovarianceSequence = std::function<void(std::span<double> c)>;

// Adds to `out` a zero-mean stationary Gaussian series with autocovariance γ (exact, no burn-in).
// The circulant of size M (the next power of two ≥ 2·out.size()) is built from γ(0..M/2); if an
// eigenvalue is negative beyond rounding (16·eps·log2(M)·Σ|c_k|), M is doubled, up to 8 times
// the first size, and if that does not help InvalidArgument (naming `code`) says so. Eigenvalues
// within rounding of zero are clamped to zero. Draws 2M normals from rng. `min_size` raises the
// first size (a process whose γ is still large at lag n, e.g. a smooth MATERN with a range ≫ n,
// embeds once γ(M/2) is negligible).
void simulate_circulant_add(Rng& rng, std::span<double> out, const AutocovarianceSequence& gamma,
                            std::string_view code, std::size_t min_size = 0);

}  // namespace latent::process::detail
