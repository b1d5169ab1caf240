// Counter-based randomness: every random number is a hash of (seed, frame, pixel, block), so a
// frame's noise does not depend on the order in which pixels or frames are processed.
#pragma once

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
  static constexpr std::uint64_t kBlocksPerPixel = 2;
  std::uint64_t key = 0;

  CounterRng(std::uint64_t seed, std::uint64_t frame)
      : key(Mix64(Mix64(seed) ^ (frame * 0xd1b54a32d192ed03ULL))) {}

  // 64 random bits for a pixel and a block (0 or 1): output number pixel * 2 + block of the
  // SplitMix64 generator seeded with the frame's key, i.e. Mix64(key + counter * gamma). Each
  // block holds two independent 32-bit streams, High32 and Low32.
  std::uint64_t Bits(std::uint64_t pixel, std::uint64_t block) const {
    return Mix64(key + (pixel * kBlocksPerPixel + block) * 0x9e3779b97f4a7c15ULL);
  }
};

// The two 32-bit streams of a block.
inline std::uint32_t High32(std::uint64_t bits) { return static_cast<std::uint32_t>(bits >> 32); }
inline std::uint32_t Low32(std::uint64_t bits) { return static_cast<std::uint32_t>(bits); }

// Uniform in (0, 1) from a 32-bit stream: its top 23 bits, centred (exact in a float).
inline float UnitUniform(std::uint32_t bits) {
  return (static_cast<float>(static_cast<std::int32_t>(bits >> 9)) + 0.5f) * 0x1p-23f;
}

}  // namespace vwc::renderer
