// Temperature threshold: the paper's μ ± σ against hand-computed values, the
// per-wall robust thresholds, NaN handling and the automatic season choice.
#include "thermo/core/threshold.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace thermo::core {
namespace {

TEST(ThresholdTest, PaperMeanMinusSigmaOnKnownValues) {
  // 8 values: mean 20, population σ = sqrt(mean of squares) = 2.
  const std::vector<float> t = {
      18, 22, 18, 22, 18, 22, 18, 22, std::numeric_limits<float>::quiet_NaN()};
  std::vector<std::uint32_t> indices(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) indices[i] = static_cast<std::uint32_t>(i);
  const std::vector<int> wall(t.size(), 0);
  ThresholdOptions options;
  options.variant = Variant::kPaper;
  options.season = Season::kHeating;
  ThresholdResult result = ThresholdTemperatures(t, indices, wall, options);
  ASSERT_TRUE(result.ok);
  EXPECT_EQ(result.finite_points, 8u);
  EXPECT_DOUBLE_EQ(result.mean_c, 20.0);
  EXPECT_DOUBLE_EQ(result.sigma_c, 2.0);
  EXPECT_DOUBLE_EQ(result.wall_threshold_c[0], 18.0);
  EXPECT_TRUE(result.candidates.empty());  // strictly below 18
  options.sigma_factor = 0.5;
  result = ThresholdTemperatures(t, indices, wall, options);
  EXPECT_EQ(result.candidates, (std::vector<std::uint32_t>{0, 2, 4, 6}));
  options.season = Season::kCooling;
  result = ThresholdTemperatures(t, indices, wall, options);
  EXPECT_EQ(result.candidates, (std::vector<std::uint32_t>{1, 3, 5, 7}));
}

// Wall temperatures 21 ± 0.2 on four walls; wall 2 holds a window at window_c.
struct Scene {
  std::vector<float> t;
  std::vector<std::uint32_t> indices;
  std::vector<int> wall;
};
Scene MakeScene(float window_c, int window_points, std::uint64_t seed) {
  Scene scene;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.2f);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 2000; ++i) {
      scene.t.push_back(21.0f + noise(rng));
      scene.wall.push_back(k);
    }
  for (int i = 0; i < window_points; ++i) {
    scene.t.push_back(window_c + noise(rng));
    scene.wall.push_back(2);
  }
  for (std::size_t i = 0; i < scene.t.size(); ++i)
    scene.indices.push_back(static_cast<std::uint32_t>(i));
  return scene;
}

TEST(ThresholdTest, RobustPerWallSelectsOnlyTheWindow) {
  const Scene scene = MakeScene(15.0f, 400, 1);
  const ThresholdResult result =
      ThresholdTemperatures(scene.t, scene.indices, scene.wall, ThresholdOptions());
  ASSERT_TRUE(result.ok);
  EXPECT_EQ(result.season, Season::kHeating);
  EXPECT_EQ(result.candidates.size(), 400u);
  for (const int w : result.candidate_wall) EXPECT_EQ(w, 2);
  // Each wall's threshold is its median minus max(4·σ_robust, 1 K) ≈ 20.0
  // (the window's wall: its median and MAD move slightly).
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(result.wall_threshold_c[k], 20.0, k == 2 ? 0.15 : 0.05);
  // The paper's global μ − σ also catches the noise tail of the walls here.
  ThresholdOptions paper;
  paper.variant = Variant::kPaper;
  const ThresholdResult global = ThresholdTemperatures(scene.t, scene.indices, scene.wall, paper);
  EXPECT_GE(global.candidates.size(), 400u);
}

TEST(ThresholdTest, AutomaticSeasonFollowsTheLargerTail) {
  Scene warm = MakeScene(28.0f, 500, 2);
  // A small hot spot in the opposite tail does not flip it.
  for (int i = 0; i < 100; ++i) {
    warm.t.push_back(12.0f);
    warm.wall.push_back(0);
    warm.indices.push_back(static_cast<std::uint32_t>(warm.t.size() - 1));
  }
  ThresholdResult result =
      ThresholdTemperatures(warm.t, warm.indices, warm.wall, ThresholdOptions());
  EXPECT_EQ(result.season, Season::kCooling);
  EXPECT_EQ(result.candidates.size(), 500u);
  const Scene cold = MakeScene(15.0f, 500, 3);
  result = ThresholdTemperatures(cold.t, cold.indices, cold.wall, ThresholdOptions());
  EXPECT_EQ(result.season, Season::kHeating);
}

// The paper variants choose the season with their own statistics: the tail of
// μ ± σ with more points. A large window 0.7 K below the walls hardly reaches
// beyond 3 robust σ, a warm box 3 K above does: the robust rule says cooling,
// the paper rule heating (more points below μ − σ than above μ + σ).
TEST(ThresholdTest, PaperSeasonRuleCountsBeyondMuPlusMinusSigma) {
  Scene scene = MakeScene(20.3f, 2500, 5);
  for (int i = 0; i < 600; ++i) {
    scene.t.push_back(24.0f);
    scene.wall.push_back(1);
    scene.indices.push_back(static_cast<std::uint32_t>(scene.t.size() - 1));
  }
  ThresholdOptions options;
  const ThresholdResult robust = ThresholdTemperatures(scene.t, scene.indices, scene.wall, options);
  EXPECT_EQ(robust.season, Season::kCooling);
  options.variant = Variant::kPaper;
  const ThresholdResult paper = ThresholdTemperatures(scene.t, scene.indices, scene.wall, options);
  EXPECT_EQ(paper.season, Season::kHeating);
  std::size_t below = 0, above = 0;
  for (const float t : scene.t) {
    below += t < paper.mean_c - paper.sigma_c ? 1 : 0;
    above += t > paper.mean_c + paper.sigma_c ? 1 : 0;
  }
  EXPECT_GT(below, above);
}

TEST(ThresholdTest, OneSidedReferenceOfANormalWallIsItsMeanAndSigma) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(21.0, 0.2);
  std::vector<double> t(20000);
  for (double& v : t) v = noise(rng);
  for (const double sign : {-1.0, 1.0}) {
    const WallReference reference = OneSidedWallReference(t, sign);
    EXPECT_NEAR(reference.reference_c, 21.0, 0.03);
    EXPECT_NEAR(reference.sigma_c, 0.2, 0.02);
  }
}

// A wall whose seen points are 60 % cold air below two open windows (uniform
// 10–16 °C), 30 % wall at 21 ± 0.2 °C and 10 % window at 8 °C: its median and
// MAD sit in the cold air, so median − 4·s falls below the window; the
// one-sided reference stays at the wall's 21 °C.
TEST(ThresholdTest, OneSidedReferenceIgnoresAColdMajority) {
  Scene scene;
  std::mt19937_64 rng(11);
  std::normal_distribution<float> noise(0.0f, 0.2f);
  std::uniform_real_distribution<float> air(10.0f, 16.0f);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 2000; ++i) {
      scene.t.push_back(21.0f + noise(rng));
      scene.wall.push_back(k);
    }
  for (int i = 0; i < 4000; ++i) {
    scene.t.push_back(air(rng));
    scene.wall.push_back(1);
  }
  const std::size_t window_start = scene.t.size();
  for (int i = 0; i < 667; ++i) {
    scene.t.push_back(8.0f + noise(rng));
    scene.wall.push_back(1);
  }
  for (std::size_t i = 0; i < scene.t.size(); ++i)
    scene.indices.push_back(static_cast<std::uint32_t>(i));
  ThresholdOptions options;
  options.season = Season::kHeating;
  const ThresholdResult one_sided =
      ThresholdTemperatures(scene.t, scene.indices, scene.wall, options);
  ASSERT_TRUE(one_sided.ok);
  EXPECT_NEAR(one_sided.wall_reference_c[1], 21.0, 0.1);
  EXPECT_NEAR(one_sided.wall_threshold_c[1], 20.0, 0.15);
  std::size_t window = 0;
  for (const std::uint32_t i : one_sided.candidates) window += i >= window_start ? 1 : 0;
  EXPECT_EQ(window, 667u);
  options.one_sided_reference = false;  // the two-sided median and MAD
  const ThresholdResult median = ThresholdTemperatures(scene.t, scene.indices, scene.wall, options);
  EXPECT_LT(median.wall_reference_c[1], 16.0);
  EXPECT_LT(median.wall_threshold_c[1], 8.0);
}

TEST(ThresholdTest, AllNanFails) {
  const std::vector<float> t(10, std::numeric_limits<float>::quiet_NaN());
  std::vector<std::uint32_t> indices(10);
  for (int i = 0; i < 10; ++i) indices[i] = static_cast<std::uint32_t>(i);
  const ThresholdResult result =
      ThresholdTemperatures(t, indices, std::vector<int>(10, 0), ThresholdOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("finite temperature"), std::string::npos);
}

}  // namespace
}  // namespace thermo::core
