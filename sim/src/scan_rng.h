// Internal: the fast random numbers of the scanner's inner loop — the
// xoshiro256** generator (Blackman & Vigna 2018), seeded through SplitMix64, and
// standard normal variates by the ziggurat method (Marsaglia & Tsang 2000, 128
// layers, with the layer index and the candidate taken from independent bits).
// A scan draws one or two numbers per ray, so std::normal_distribution's polar
// method (a log and a sqrt per pair) would cost as much as the ray itself.
// The scanner's inner loop uses the counter-based draws at the end: the bits
// of draw (ray, purpose) are SplitMix64 at that position of the column's
// stream, so every ray's draws are independent of the order they are made
// in, and a normal comes from one table lookup (inverse CDF, interpolated).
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

// Counter-based random bits: the 64 bits at position `counter` of the
// SplitMix64 sequence that starts at `key` (Steele, Lea, Flood 2014), so a
// draw needs no state and any subset of draws may be made in any order.
inline std::uint64_t CounterBits(std::uint64_t key, std::uint64_t counter) {
  return SplitMix64(key + counter * 0x9E3779B97F4A7C15ull);
}

// Uniform in [0, 1) from the top 53 of 64 random bits.
inline double UniformFromBits(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// Standard normal variates by the inverse CDF, piecewise linear over kSize
// segments of equal probability: 32 random bits pick the segment (top kBits)
// and the place in it (the other bits). Node i is Φ⁻¹(i/kSize) except the two
// outer nodes, set so each tail segment keeps the tail's exact conditional
// mean; the table is odd-symmetric, so the mean is exactly zero. The variance
// is 1.0002 (computed exactly in scan_rng_test), well inside the scanner's
// 5 % need, but nothing lies beyond |node[0]| = 3.65 (a 2.6e-4 tail, which
// a real device's range noise does not follow that far out either). A
// segment is one 8-byte (node, slope) pair, so the 8 KiB table stays in L1
// next to the scanner's other data.
struct InverseNormalTable {
  static constexpr int kBits = 10;
  static constexpr int kSize = 1 << kBits;
  struct Segment {
    float node;   // value at the segment's start
    float slope;  // next node − node
  };
  std::array<Segment, kSize> segment;
  InverseNormalTable() {
    // Φ⁻¹ by bisection on Φ(x) = erfc(−x/√2)/2: slow and obvious, run once.
    auto inverse_cdf = [](double p) {
      double lo = -10.0, hi = 10.0;
      for (int it = 0; it < 64; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    };
    std::array<double, kSize + 1> node{};
    for (int i = 1; i < kSize / 2; ++i) node[i] = inverse_cdf(1.0 * i / kSize);
    // E[Z | Z < z1] = −φ(z1)/Φ(z1); the linear segment's mean is (node0 + z1)/2.
    const double z1 = node[1];
    const double phi = std::exp(-0.5 * z1 * z1) / std::sqrt(2.0 * 3.14159265358979323846);
    node[0] = 2.0 * (-phi * kSize) - z1;
    node[kSize / 2] = 0.0;
    for (int i = 0; i < kSize / 2; ++i) node[kSize - i] = -node[i];
    for (int i = 0; i < kSize; ++i) {
      segment[i] = {static_cast<float>(node[i]), static_cast<float>(node[i + 1] - node[i])};
    }
  }
  static const InverseNormalTable& Get() {
    static const InverseNormalTable table;
    return table;
  }
  // N(0, 1) from 32 random bits.
  float Normal(std::uint32_t bits) const {
    const Segment& s = segment[bits >> (32 - kBits)];
    const float place = static_cast<float>(bits & ((1u << (32 - kBits)) - 1u)) *
                        (1.0f / static_cast<float>(1u << (32 - kBits)));
    return s.node + place * s.slope;
  }
};

}  // namespace thermo::sim::internal
