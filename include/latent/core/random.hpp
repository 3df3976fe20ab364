#pragma once
// Seeded random streams (ARCHITECTURE.md "Determinism"): every stream is derived from
// (seed, stream index), never from a shared generator, so results do not depend on thread count.
// Engine: xoshiro256++ (Blackman & Vigna), seeded through SplitMix64. Normal sampler:
// Boost.Random's ziggurat normal_distribution, which is specified by its source and so identical on
// every platform (std::normal_distribution is not).
#include <cstdint>
#include <limits>
#include <span>

namespace latent {

class Rng {
 public:
  using result_type = std::uint64_t;

  // Stream `stream` of master seed `seed`. Different (seed, stream) pairs give independent streams.
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0);

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()();

  double uniform();                                          // U[0, 1), 53 random bits
  double uniform_open();                                     // U(0, 1), never 0 or 1
  double normal();                                           // N(0, 1)
  void fill_normal(std::span<double> out, double sd = 1.0);  // N(0, sd²) into every element

  // Derive a child stream (e.g. replicate b of a bootstrap) deterministically from this one's seed.
  static Rng derive(std::uint64_t seed, std::uint64_t stream, std::uint64_t substream);

 private:
  std::uint64_t s_[4];
};

}  // namespace latent
