// Tests of the scanner's internal random numbers (sim/src/scan_rng.h): the
// ziggurat normal against the exact normal CDF (Kolmogorov–Smirnov), its
// moments and tails, uniform draws in [0, 1), and reproducibility from a seed;
// the counter-based draws (uniformity, independence of neighbouring
// counters and keys) and the interpolated inverse-CDF normal (exact moments
// of the table, sampled moments, Kolmogorov–Smirnov, odd symmetry).
#include "../../sim/src/scan_rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace thermo::sim::internal {
namespace {

// Kolmogorov–Smirnov distance of the samples x to the standard normal Φ.
double KsDistanceToNormal(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d_max = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double phi = 0.5 * std::erfc(-x[i] / std::sqrt(2.0));
    d_max = std::max({d_max, std::abs(phi - static_cast<double>(i) / n),
                      std::abs(phi - static_cast<double>(i + 1) / n)});
  }
  return d_max;
}

TEST(ScanRngTest, ZigguratNormalMatchesTheNormalDistribution) {
  Xoshiro256 rng(12345);
  constexpr int kN = 400000;
  std::vector<double> x(kN);
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int beyond3 = 0, beyond_r = 0;
  for (double& v : x) {
    v = rng.Normal();
    sum += v;
    sum2 += v * v;
    sum4 += v * v * v * v;
    beyond3 += std::abs(v) > 3.0;
    beyond_r += std::abs(v) > ZigguratTables::kR;  // drawn from the tail branch
  }
  const double mean = sum / kN, var = sum2 / kN - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(kN));
  EXPECT_NEAR(var, 1.0, 0.01);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.05);  // kurtosis of the normal
  // P(|x| > 3) = 0.0026998; binomial sd ≈ 33 at this N.
  EXPECT_NEAR(beyond3, 0.0026998 * kN, 5.0 * std::sqrt(0.0027 * kN));
  // P(|x| > 3.4426) = 5.76e-4: the tail is sampled, not cut.
  EXPECT_NEAR(beyond_r, 5.76e-4 * kN, 5.0 * std::sqrt(5.76e-4 * kN));
  // Kolmogorov–Smirnov distance to Φ: critical value 1.63/√N at 1 %.
  EXPECT_LT(KsDistanceToNormal(x), 1.63 / std::sqrt(kN));
}

TEST(ScanRngTest, UniformIsInTheUnitIntervalAndSeedsReproduce) {
  Xoshiro256 a(7), b(7), c(8);
  double sum = 0.0;
  bool differs = false;
  for (int i = 0; i < 100000; ++i) {
    const double u = a.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    ASSERT_EQ(u, b.Uniform());
    differs |= u != c.Uniform();
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
  EXPECT_TRUE(differs);
}

TEST(ScanRngTest, CounterBitsAreUniformAndIndependentOfNeighbours) {
  // Bits of consecutive counters and of neighbouring keys: every bit is set
  // half the time, and draws at adjacent counters (rows) are uncorrelated.
  constexpr int kN = 200000;
  std::vector<int> ones(64, 0);
  double sum = 0.0, sum_xy = 0.0, sum_key = 0.0;
  for (int i = 0; i < kN; ++i) {
    const std::uint64_t bits = CounterBits(42, static_cast<std::uint64_t>(i));
    for (int b = 0; b < 64; ++b) ones[b] += static_cast<int>((bits >> b) & 1u);
    const double u = UniformFromBits(bits);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_xy +=
        (u - 0.5) * (UniformFromBits(CounterBits(42, static_cast<std::uint64_t>(i) + 1)) - 0.5);
    sum_key += (u - 0.5) * (UniformFromBits(CounterBits(43, static_cast<std::uint64_t>(i))) - 0.5);
  }
  const double sd_bit = 0.5 * std::sqrt(static_cast<double>(kN));
  for (int b = 0; b < 64; ++b) EXPECT_NEAR(ones[b], kN / 2, 5.0 * sd_bit) << "bit " << b;
  EXPECT_NEAR(sum / kN, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kN));
  // Correlation of two independent uniforms: sd 1/(12·√N) of the mean product.
  EXPECT_NEAR(sum_xy / kN, 0.0, 5.0 / 12.0 / std::sqrt(static_cast<double>(kN)));
  EXPECT_NEAR(sum_key / kN, 0.0, 5.0 / 12.0 / std::sqrt(static_cast<double>(kN)));
  EXPECT_EQ(CounterBits(7, 3), CounterBits(7, 3));
  EXPECT_NE(CounterBits(7, 3), CounterBits(7, 4));
  EXPECT_NE(CounterBits(7, 3), CounterBits(8, 3));
}

TEST(ScanRngTest, InverseNormalTableHasUnitVarianceAndNormalShape) {
  const InverseNormalTable& table = InverseNormalTable::Get();
  // Exact moments of the piecewise-linear distribution: each segment is
  // uniform on [node, node + slope] with probability 1/kSize.
  double mean = 0.0, second = 0.0;
  for (const auto& s : table.segment) {
    ASSERT_GT(s.slope, 0.0f);  // monotone: a proper inverse CDF
    mean += s.node + 0.5 * s.slope;
    second += s.node * s.node + s.node * s.slope + s.slope * s.slope / 3.0;
  }
  mean /= InverseNormalTable::kSize;
  second /= InverseNormalTable::kSize;
  EXPECT_NEAR(mean, 0.0, 1e-6);
  EXPECT_NEAR(second, 1.0, 0.01);
  // Odd symmetry: segment i mirrors segment kSize − 1 − i.
  for (int i = 0; i < InverseNormalTable::kSize; ++i) {
    const auto& a = table.segment[i];
    const auto& b = table.segment[InverseNormalTable::kSize - 1 - i];
    ASSERT_NEAR(a.node, -(b.node + b.slope), 1e-6f) << i;
  }
  // Interior nodes are Φ⁻¹(i/kSize): Φ(node_i) = i/kSize.
  for (int i = 1; i < InverseNormalTable::kSize; i += 37) {
    const double phi = 0.5 * std::erfc(-table.segment[i].node / std::sqrt(2.0));
    EXPECT_NEAR(phi, static_cast<double>(i) / InverseNormalTable::kSize, 1e-6) << i;
  }
  // Sampled through the counter draws as the scanner does: moments, the
  // 3σ tail, and Kolmogorov–Smirnov against Φ.
  constexpr int kN = 400000;
  std::vector<double> x(kN);
  double sum = 0.0, sum2 = 0.0;
  int beyond2 = 0;
  for (int i = 0; i < kN; ++i) {
    x[i] = table.Normal(static_cast<std::uint32_t>(CounterBits(99, static_cast<std::uint64_t>(i))));
    sum += x[i];
    sum2 += x[i] * x[i];
    beyond2 += std::abs(x[i]) > 2.0;
  }
  EXPECT_NEAR(sum / kN, 0.0, 5.0 / std::sqrt(kN));
  EXPECT_NEAR(sum2 / kN, 1.0, 0.015);
  // P(|x| > 2) = 0.0455.
  EXPECT_NEAR(beyond2, 0.0455 * kN, 5.0 * std::sqrt(0.0455 * kN));
  EXPECT_LT(KsDistanceToNormal(x), 1.63 / std::sqrt(kN));
}

}  // namespace
}  // namespace thermo::sim::internal
