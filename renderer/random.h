// Counter-based randomness: every random number is a hash of (seed, frame, pixel, stream), so a
// frame's noise does not depend on the order in which pixels or frames are processed.
#pragma once

#include <cmath>
#include <cstdint>

namespace vwc::renderer {

// SplitMix64 finaliser (Steele, Lea, Flood 2014).
inline std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

struct CounterRng {
  std::uint64_t key = 0;

  CounterRng(std::uint64_t seed, std::uint64_t frame)
      : key(Mix64(Mix64(seed) ^ (frame * 0xd1b54a32d192ed03ULL))) {}

  // Uniform in (0, 1) for a pixel and a stream (one stream per noise effect).
  double Uniform(std::uint64_t pixel, std::uint64_t stream) const {
    const std::uint64_t bits = Mix64(key ^ Mix64(pixel * 8 + stream));
    return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  // Standard normal by Box-Muller over two streams.
  double Normal(std::uint64_t pixel, std::uint64_t stream) const {
    const double u1 = Uniform(pixel, stream), u2 = Uniform(pixel, stream + 1);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
};

}  // namespace vwc::renderer
