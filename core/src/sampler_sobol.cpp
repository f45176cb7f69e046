// Randomized Sobol' sequence (Sobol' 1967; Bratley & Fox 1988 Gray-code
// generation; Matoušek 1998 linear matrix scrambling + digital shift) for the
// quasi-Monte Carlo estimator of Z on the box (docs/z-math.md).
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "thermo/core/estimators.h"

namespace thermo::core {
namespace {

constexpr int kBits = 32;
constexpr int kMaxDims = 4096;
// Seed of the initial direction numbers: part of the sequence's definition,
// not of a run (the run's randomness is the scramble seed).
constexpr std::uint64_t kDirectionSeed = 0x5eed50b01ull;

// a·b mod p in GF(2)[x], p of degree `degree`.
std::uint32_t MulMod(std::uint32_t a, std::uint32_t b, std::uint32_t p, int degree) {
  std::uint32_t result = 0;
  while (b != 0) {
    if (b & 1u) result ^= a;
    b >>= 1;
    a <<= 1;
    if (a & (1u << degree)) a ^= p;
  }
  return result;
}

std::uint32_t PowXMod(std::uint64_t exponent, std::uint32_t p, int degree) {
  std::uint32_t result = 1;
  std::uint32_t base = degree == 1 ? (2u ^ p) : 2u;  // x mod p
  while (exponent != 0) {
    if (exponent & 1u) result = MulMod(result, base, p, degree);
    base = MulMod(base, base, p, degree);
    exponent >>= 1;
  }
  return result;
}

// True when p (degree `degree`, constant term 1) is primitive: x has order
// exactly 2^degree − 1 modulo p.
bool IsPrimitive(std::uint32_t p, int degree) {
  const std::uint64_t order = (1ull << degree) - 1;
  if (PowXMod(order, p, degree) != 1u) return false;
  std::uint64_t rest = order;
  for (std::uint64_t q = 2; q * q <= rest; ++q) {
    if (rest % q != 0) continue;
    if (PowXMod(order / q, p, degree) == 1u) return false;
    while (rest % q == 0) rest /= q;
  }
  if (rest > 1 && rest != order && PowXMod(order / rest, p, degree) == 1u) return false;
  return true;
}

// The first `count` primitive polynomials by increasing degree (then value).
std::vector<std::pair<std::uint32_t, int>> PrimitivePolynomials(int count) {
  static std::mutex mutex;
  static std::vector<std::pair<std::uint32_t, int>> cache;
  static int next_degree = 1;
  std::lock_guard<std::mutex> lock(mutex);
  while (static_cast<int>(cache.size()) < count) {
    const int degree = next_degree++;
    for (std::uint32_t middle = 0; middle < (1u << (degree - 1)); ++middle) {
      const std::uint32_t p = (1u << degree) | (middle << 1) | 1u;
      if (IsPrimitive(p, degree)) cache.emplace_back(p, degree);
    }
  }
  return {cache.begin(), cache.begin() + count};
}

int CountTrailingZeros(std::uint64_t value) {
  int zeros = 0;
  while ((value & 1u) == 0) {
    value >>= 1;
    ++zeros;
  }
  return zeros;
}

}  // namespace

SobolSequence::SobolSequence(int dims, std::uint64_t scramble_seed) : dims_(dims) {
  if (dims < 1 || dims > kMaxDims) {
    throw std::invalid_argument("Sobol' sequence supports 1.." + std::to_string(kMaxDims) +
                                " dimensions, asked for " + std::to_string(dims));
  }
  directions_.assign(static_cast<std::size_t>(dims) * kBits, 0u);
  const auto polynomials = PrimitivePolynomials(dims - 1);
  std::mt19937_64 direction_rng(kDirectionSeed);
  for (int dim = 0; dim < dims; ++dim) {
    std::uint32_t* v = directions_.data() + static_cast<std::size_t>(dim) * kBits;
    if (dim == 0) {
      for (int k = 1; k <= kBits; ++k) v[k - 1] = 1u << (kBits - k);
      continue;
    }
    const std::uint32_t p = polynomials[dim - 1].first;
    const int s = polynomials[dim - 1].second;
    std::vector<std::uint64_t> m(kBits + 1, 0);
    for (int k = 1; k <= std::min(s, kBits); ++k) {
      m[k] = 2 * (direction_rng() % (1ull << (k - 1))) + 1;  // odd, < 2^k
    }
    for (int k = s + 1; k <= kBits; ++k) {
      std::uint64_t value = m[k - s] ^ (m[k - s] << s);
      for (int i = 1; i < s; ++i) {
        if ((p >> (s - i)) & 1u) value ^= m[k - i] << i;
      }
      m[k] = value;
    }
    for (int k = 1; k <= kBits; ++k) {
      v[k - 1] = static_cast<std::uint32_t>(m[k] << (kBits - k));
    }
  }
  // Scramble: y = L·x ⊕ e with L random lower triangular (unit diagonal, bit
  // 31 = first digit) applied to the direction numbers, since x is linear in them.
  std::mt19937_64 scramble_rng(scramble_seed);
  shift_.assign(dims, 0u);
  std::vector<std::uint32_t> rows(kBits);
  for (int dim = 0; dim < dims; ++dim) {
    for (int bit = 0; bit < kBits; ++bit) {
      const std::uint32_t above = bit == kBits - 1 ? 0u : ~((2u << bit) - 1u);
      rows[bit] = (1u << bit) | (static_cast<std::uint32_t>(scramble_rng()) & above);
    }
    std::uint32_t* v = directions_.data() + static_cast<std::size_t>(dim) * kBits;
    for (int k = 0; k < kBits; ++k) {
      std::uint32_t scrambled = 0;
      for (int bit = 0; bit < kBits; ++bit) {
        if (__builtin_parity(rows[bit] & v[k])) scrambled |= 1u << bit;
      }
      v[k] = scrambled;
    }
    shift_[dim] = static_cast<std::uint32_t>(scramble_rng());
  }
  Seek(0);
}

void SobolSequence::Point(std::uint64_t index, double* u) const {
  if (index >= (1ull << kBits)) throw std::out_of_range("Sobol' index beyond 2^32");
  const std::uint64_t gray = index ^ (index >> 1);
  for (int dim = 0; dim < dims_; ++dim) {
    const std::uint32_t* v = directions_.data() + static_cast<std::size_t>(dim) * kBits;
    std::uint32_t x = shift_[dim];
    for (int k = 0; k < kBits; ++k) {
      if ((gray >> k) & 1u) x ^= v[k];
    }
    u[dim] = (static_cast<double>(x) + 0.5) * 0x1p-32;
  }
}

void SobolSequence::Seek(std::uint64_t index) {
  if (index >= (1ull << kBits)) throw std::out_of_range("Sobol' index beyond 2^32");
  next_index_ = index;
  const std::uint64_t gray = index ^ (index >> 1);
  state_.assign(shift_.begin(), shift_.end());
  for (int dim = 0; dim < dims_; ++dim) {
    const std::uint32_t* v = directions_.data() + static_cast<std::size_t>(dim) * kBits;
    for (int k = 0; k < kBits; ++k) {
      if ((gray >> k) & 1u) state_[dim] ^= v[k];
    }
  }
}

void SobolSequence::Next(double* u) {
  if (next_index_ + 1 >= (1ull << kBits)) throw std::out_of_range("Sobol' index beyond 2^32");
  for (int dim = 0; dim < dims_; ++dim) {
    u[dim] = (static_cast<double>(state_[dim]) + 0.5) * 0x1p-32;
  }
  const int bit = CountTrailingZeros(next_index_ + 1);
  for (int dim = 0; dim < dims_; ++dim) {
    state_[dim] ^= directions_[static_cast<std::size_t>(dim) * kBits + bit];
  }
  ++next_index_;
}

}  // namespace thermo::core
