// Energies of Eq. 5a–5c and the kNN graph (core/src/energy.cpp) against a slow
// direct transcription of docs/z-math.md, plus the guards and invariances.
#include "thermo/core/energy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace thermo::core {
namespace {

std::vector<Eigen::Vector3f> RandomPoints(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 1.5f);
  std::vector<Eigen::Vector3f> points;
  for (int j = 0; j < n; ++j) points.emplace_back(uniform(rng), 0.05f * uniform(rng), uniform(rng));
  return points;
}

// Direct Eq. 5: d(x_j, K) from a fresh distance sort, μ, then the formulas.
double SlowEnergy(WindowLabel label, const EnergyParams& p, const std::vector<Eigen::Vector3f>& x,
                  const std::vector<double>& t, int k) {
  const int n = static_cast<int>(t.size());
  double mu = 0.0;
  for (double v : t) mu += v;
  mu /= n;
  double var_sum = 0.0;
  double d_sum = 0.0;
  for (int j = 0; j < n; ++j) {
    var_sum += (t[j] - mu) * (t[j] - mu);
    std::vector<std::pair<double, int>> by_distance;
    for (int i = 0; i < n; ++i) {
      if (i != j) by_distance.emplace_back((x[i] - x[j]).norm(), i);
    }
    std::sort(by_distance.begin(), by_distance.end());
    double d = 0.0;
    for (int c = 0; c < k; ++c) d += std::abs(t[j] - t[by_distance[c].second]);
    d_sum += d / k;
  }
  switch (label) {
    case WindowLabel::kClosed:
      return p.a_var * var_sum / n + p.a_smooth * d_sum / n;
    case WindowLabel::kOpen:
      return p.a_var * n / var_sum + p.a_smooth * d_sum / n;
    case WindowLabel::kDamaged:
      return p.a_rough * n / d_sum;
  }
  return 0.0;
}

TEST(NeighbourGraph, KdTreeMatchesBruteForce) {
  for (int n : {49, 200, 1000}) {
    const auto points = RandomPoints(n, 7 + n);
    for (int k : {1, 4, 8}) {
      const NeighbourGraph fast = BuildNeighbourGraph(points, k);
      const NeighbourGraph slow = BuildNeighbourGraphBruteForce(points, k);
      EXPECT_EQ(fast.neighbours, slow.neighbours) << "n=" << n << " k=" << k;
      EXPECT_EQ(fast.Hash(), slow.Hash());
      std::string error;
      EXPECT_TRUE(fast.IsValid(&error)) << error;
    }
  }
}

TEST(NeighbourGraph, HashAndValidationSeeChanges) {
  const auto points = RandomPoints(30, 3);
  NeighbourGraph graph = BuildNeighbourGraph(points, 4);
  const std::uint64_t hash = graph.Hash();
  std::swap(graph.neighbours[0], graph.neighbours[4]);
  EXPECT_NE(graph.Hash(), hash);
  graph.neighbours[0] = 0;  // row 0 pointing at itself
  std::string error;
  EXPECT_FALSE(graph.IsValid(&error));
  EXPECT_NE(error.find("row 0"), std::string::npos) << error;
  NeighbourGraph bad;
  bad.n = 3;
  bad.k = 3;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("K must be"), std::string::npos) << error;
}

TEST(Energy, MatchesDirectFormulaOnRandomWindows) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(15.0, 2.0);
  for (int n : {5, 64, 300}) {
    const auto points = RandomPoints(n, 100 + n);
    const int k = 4;
    const NeighbourGraph graph = BuildNeighbourGraph(points, k);
    std::vector<double> t(n);
    for (double& v : t) v = normal(rng);
    for (WindowLabel label : {WindowLabel::kClosed, WindowLabel::kOpen, WindowLabel::kDamaged}) {
      const EnergyParams params = PaperEnergyParams(label);
      const double fast = Energy(label, params, graph, t.data());
      const double slow = SlowEnergy(label, params, points, t, k);
      EXPECT_NEAR(fast, slow, 1e-12 * std::abs(slow)) << ToString(label) << " n=" << n;
    }
  }
}

TEST(Energy, ShiftInvariantAndGuardedAtZero) {
  const auto points = RandomPoints(20, 5);
  const NeighbourGraph graph = BuildNeighbourGraph(points, 4);
  std::vector<double> t(20);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uniform(10.0, 12.0);
  for (double& v : t) v = uniform(rng);
  std::vector<double> shifted = t;
  for (double& v : shifted) v += 37.5;
  for (WindowLabel label : {WindowLabel::kClosed, WindowLabel::kOpen, WindowLabel::kDamaged}) {
    const EnergyParams params = PaperEnergyParams(label);
    EXPECT_NEAR(Energy(label, params, graph, t.data()),
                Energy(label, params, graph, shifted.data()), 1e-9);
  }
  const std::vector<double> flat(20, 18.3);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(
      Energy(WindowLabel::kClosed, PaperEnergyParams(WindowLabel::kClosed), graph, flat.data()),
      0.0);
  EXPECT_EQ(Energy(WindowLabel::kOpen, PaperEnergyParams(WindowLabel::kOpen), graph, flat.data()),
            inf);
  EXPECT_EQ(
      Energy(WindowLabel::kDamaged, PaperEnergyParams(WindowLabel::kDamaged), graph, flat.data()),
      inf);
  // A zero weight removes its term instead of giving 0·inf.
  EnergyParams smooth_only = PaperEnergyParams(WindowLabel::kOpen);
  smooth_only.a_var = 0.0;
  EXPECT_EQ(Energy(WindowLabel::kOpen, smooth_only, graph, flat.data()), 0.0);
}

TEST(Energy, TableTwoParameters) {
  const EnergyParams closed = PaperEnergyParams(WindowLabel::kClosed);
  const EnergyParams open = PaperEnergyParams(WindowLabel::kOpen);
  const EnergyParams damaged = PaperEnergyParams(WindowLabel::kDamaged);
  EXPECT_EQ(closed.a_var, 0.05);
  EXPECT_EQ(closed.a_smooth, 1.0);
  EXPECT_EQ(open.a_var, 2.0);
  EXPECT_EQ(open.a_smooth, 1.0);
  EXPECT_EQ(damaged.a_rough, 0.1);
  EXPECT_EQ(closed.temperature, 1.0);
  std::string error;
  EnergyParams bad = closed;
  bad.temperature = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("temperature"), std::string::npos);
}

}  // namespace
}  // namespace thermo::core
