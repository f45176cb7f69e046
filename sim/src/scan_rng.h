// Internal: the fast random numbers of the scanner's inner loop — the
// xoshiro256** generator (Blackman & Vigna 2018), seeded through SplitMix64, and
// standard normal variates by the ziggurat method (Marsaglia & Tsang 2000, 128
// layers, with the layer index and the candidate taken from independent bits).
// A scan draws one or two numbers per ray, so std::normal_distribution's polar
// method (a log and a sqrt per pair) would cost as much as the ray itself.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "splitmix.h"

namespace thermo::sim::internal {

// xoshiro256**: a UniformRandomBitGenerator with 256 bits of state.
class Xoshiro256 {
 public:
  using result_type = std::uint64_t;
  // Seeds the four state words from SplitMix64 of `seed` (never all zero).
  explicit Xoshiro256(std::uint64_t seed) {
    for (int i = 0; i < 4; ++i) {
      seed += 0x9E3779B97F4A7C15ull;
      state_[i] = SplitMix64(seed);
    }
  }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() {
    const std::uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }
  // Standard normal N(0, 1).
  double Normal();
  // The same with the ziggurat tables at hand (spares the static's guard in
  // an inner loop); `tables` must be ZigguratTables::Get().
  double Normal(const struct ZigguratTables& tables);

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> state_;
};

// The ziggurat's tables (Marsaglia & Tsang 2000, RNOR with 128 layers).
struct ZigguratTables {
  static constexpr double kR = 3.442619855899;  // start of the tail
  std::array<std::uint32_t, 128> k;
  std::array<double, 128> w, f;
  ZigguratTables() {
    const double m1 = 2147483648.0;  // 2^31
    const double v = 9.91256303526217e-3;
    double dn = kR, tn = dn;
    const double q = v / std::exp(-0.5 * dn * dn);
    k[0] = static_cast<std::uint32_t>((dn / q) * m1);
    k[1] = 0;
    w[0] = q / m1;
    w[127] = dn / m1;
    f[0] = 1.0;
    f[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(v / dn + std::exp(-0.5 * dn * dn)));
      k[i + 1] = static_cast<std::uint32_t>((dn / tn) * m1);
      tn = dn;
      f[i] = std::exp(-0.5 * dn * dn);
      w[i] = dn / m1;
    }
  }
  static const ZigguratTables& Get() {
    static const ZigguratTables tables;
    return tables;
  }
};

inline double Xoshiro256::Normal() { return Normal(ZigguratTables::Get()); }

inline double Xoshiro256::Normal(const ZigguratTables& z) {
  for (;;) {
    const std::uint64_t bits = (*this)();
    const int layer = static_cast<int>(bits & 127u);
    const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32));
    const std::uint32_t magnitude =
        hz < 0 ? static_cast<std::uint32_t>(-(static_cast<std::int64_t>(hz)))
               : static_cast<std::uint32_t>(hz);
    const double x = hz * z.w[layer];
    if (magnitude < z.k[layer]) return x;  // inside the layer's rectangle: most draws
    if (layer == 0) {                      // the tail beyond kR
      double tail_x, tail_y;
      do {
        tail_x = -std::log(1.0 - Uniform()) / ZigguratTables::kR;
        tail_y = -std::log(1.0 - Uniform());
      } while (tail_y + tail_y < tail_x * tail_x);
      return hz > 0 ? ZigguratTables::kR + tail_x : -ZigguratTables::kR - tail_x;
    }
    if (z.f[layer] + Uniform() * (z.f[layer - 1] - z.f[layer]) < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace thermo::sim::internal
