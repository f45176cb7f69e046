// Tests of the scanner's internal random numbers (sim/src/scan_rng.h): the
// ziggurat normal against the exact normal CDF (Kolmogorov–Smirnov), its
// moments and tails, uniform draws in [0, 1), and reproducibility from a seed.
#include "../../sim/src/scan_rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace thermo::sim::internal {
namespace {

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
  std::sort(x.begin(), x.end());
  double d_max = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double phi = 0.5 * std::erfc(-x[i] / std::sqrt(2.0));
    d_max = std::max({d_max, std::abs(phi - static_cast<double>(i) / kN),
                      std::abs(phi - static_cast<double>(i + 1) / kN)});
  }
  EXPECT_LT(d_max, 1.63 / std::sqrt(kN));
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

}  // namespace
}  // namespace thermo::sim::internal
