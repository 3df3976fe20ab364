#include "latent/core/random.hpp"

#include <boost/random/normal_distribution.hpp>

namespace latent {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Rng::Rng(std::uint64_t seed, std::uint64_t stream) {
  // Mix seed and stream through two SplitMix64 rounds so that neighbouring streams are unrelated.
  std::uint64_t x = seed;
  std::uint64_t a = splitmix64(x);
  std::uint64_t y = stream ^ (a * 0xd1b54a32d192ed03ULL);
  std::uint64_t b = splitmix64(y);
  std::uint64_t z = a ^ rotl(b, 17);
  for (auto& s : s_) s = splitmix64(z);
}

Rng Rng::derive(std::uint64_t seed, std::uint64_t stream, std::uint64_t substream) {
  std::uint64_t x = stream;
  std::uint64_t mixed = splitmix64(x) ^ (substream * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL);
  return Rng(seed, mixed);
}

Rng::result_type Rng::operator()() {
  const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

double Rng::uniform_open() { return (static_cast<double>((*this)() >> 12) + 0.5) * 0x1.0p-52; }

double Rng::normal() {
  boost::random::normal_distribution<double> nd;
  return nd(*this);
}

void Rng::fill_normal(std::span<double> out, double sd) {
  boost::random::normal_distribution<double> nd(0.0, sd);
  for (double& v : out) v = nd(*this);
}

}  // namespace latent
