// Internal: SplitMix64, the seed mixer every derived random stream of sim/
// (per scan column, per object) goes through, so streams are independent and
// reproducible from one scenario seed.
#pragma once

#include <cstdint>

namespace thermo::sim::internal {

// One SplitMix64 step (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Seed of the sub-stream `index` of stream `tag` derived from `seed`.
inline std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t tag, std::uint64_t index) {
  return SplitMix64(SplitMix64(seed ^ SplitMix64(tag)) + index);
}

}  // namespace thermo::sim::internal
