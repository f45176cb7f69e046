// Shared internals of the Z estimators: log-space weight accumulation and seed
// derivation (the parallel loop is thermo/base/parallel.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace thermo::core::internal {

// SplitMix64 finalizer: decorrelates (seed, stream) into a generator seed.
inline std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Running Σ exp(l), Σ exp(2l) of log weights l, stored relative to their max
// so no weight overflows or underflows to a wrong answer.
struct LogAccumulator {
  double max_log = -std::numeric_limits<double>::infinity();
  double sum = 0.0;     // Σ exp(l − max_log)
  double sum_sq = 0.0;  // Σ exp(2(l − max_log))
  std::int64_t count = 0;

  void Add(double log_value) {
    ++count;
    if (!(log_value > -std::numeric_limits<double>::infinity())) return;
    if (log_value > max_log) {
      const double scale = std::exp(max_log - log_value);
      sum *= scale;
      sum_sq *= scale * scale;
      max_log = log_value;
    }
    const double value = std::exp(log_value - max_log);
    sum += value;
    sum_sq += value * value;
  }
  void Merge(const LogAccumulator& other) {
    count += other.count;
    if (!(other.max_log > -std::numeric_limits<double>::infinity())) return;
    if (other.max_log > max_log) {
      const double scale = std::exp(max_log - other.max_log);
      sum = sum * scale + other.sum;
      sum_sq = sum_sq * scale * scale + other.sum_sq;
      max_log = other.max_log;
    } else {
      const double scale = std::exp(other.max_log - max_log);
      sum += other.sum * scale;
      sum_sq += other.sum_sq * scale * scale;
    }
  }
  // log of the sample mean; −inf when every weight was 0.
  double LogMean() const {
    if (count == 0 || sum <= 0.0) return -std::numeric_limits<double>::infinity();
    return max_log + std::log(sum / static_cast<double>(count));
  }
  // Delta-method standard error of LogMean(): sd/(√N·mean), unbiased variance.
  double LogStdError() const {
    if (count < 2 || sum <= 0.0) return std::numeric_limits<double>::infinity();
    const double n = static_cast<double>(count);
    const double mean = sum / n;
    const double variance = std::max(0.0, (sum_sq - sum * mean) / (n - 1.0));
    return std::sqrt(variance / n) / mean;
  }
  double Ess() const { return sum_sq > 0.0 ? sum * sum / sum_sq : 0.0; }
};

}  // namespace thermo::core::internal
