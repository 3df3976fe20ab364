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
// The circulant of size M (a power of two ≥ 2·out.size()) built from γ(0..M/2) is non-negative
// definite for the processes here at that size; if an eigenvalue is negative beyond rounding, M is
// doubled up to 8·2·out.size(), and if that does not help InvalidArgument (naming `code`) says so.
// Eigenvalues within rounding of zero are clamped to zero. Draws 2M normals from rng.
void simulate_circulant_add(Rng& rng, std::span<double> out, const AutocovarianceSequence& gamma,
                            std::string_view code);

}  // namespace latent::process::detail
