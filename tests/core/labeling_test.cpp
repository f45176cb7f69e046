// MAP labeling (core/src/labeling.cpp) on synthetic windows shaped like the
// camera's output (8×8 octree samples, 0.1 °C steps, ~0.08 K noise): closed
// glazing, open sashes and damaged glazing with cold streaks; plus input
// validation, the Z cache and its file, and thread-count independence.
#include "thermo/core/labeling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "label_test_util.h"

namespace thermo::core {
namespace {

using SyntheticWindow = LabelTrainingWindow;
using fixtures::MakeWindow;
using fixtures::Quantize;

// Robust options with the Table II energies (the tests below are about Eq.
// 5a–5c on the box; the default normalised-statistics model is tested in
// label_model_test.cpp).
LabelingOptions FreshOptions(Variant variant) {
  static ZCache cache;  // shared by the tests; keys make hits exact
  LabelingOptions options;
  options.variant = variant;
  options.robust_energy = RobustEnergy::kTableTwo;
  options.z_cache = &cache;
  return options;
}

TEST(LabelWindow, RobustSeparatesClosedFromOpen) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    for (WindowLabel state : {WindowLabel::kClosed, WindowLabel::kOpen}) {
      const SyntheticWindow window = MakeWindow(state, 100 + seed);
      const LabelingResult result =
          LabelWindow(window.points, window.temperature_c, FreshOptions(Variant::kRobust));
      ASSERT_TRUE(result.ok) << result.failure;
      EXPECT_EQ(result.label, state)
          << "seed " << seed << " true " << ToString(state) << " posterior " << result.posterior[0]
          << " " << result.posterior[1] << " " << result.posterior[2];
      EXPECT_LT(result.p_error, 0.5);
      double total = 0.0;
      for (double p : result.posterior) total += p;
      EXPECT_NEAR(total, 1.0, 1e-12);
      EXPECT_NEAR(result.p_error,
                  1.0 - *std::max_element(result.posterior.begin(), result.posterior.end()), 1e-15);
    }
  }
}

TEST(LabelWindow, TableTwoCannotPickDamagedForStreaks) {
  // Finding (core/README.md): with Table II energies and Z on a box, a label's
  // log score is ≈ (⟨E_L⟩_U(B) − E_L(t))/T_L. The damaged one is ≤ 0.3/Δ, while
  // the open one of a window with variance v and mean neighbour difference d̄
  // is positive whenever 2/v + d̄ < 24/Δ² + Δ/3 — true for every Δ for
  // streaky windows. They come out open (or closed), never damaged, although
  // E_D does see their roughness.
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const LabelingOptions options = FreshOptions(Variant::kRobust);
    const SyntheticWindow closed = MakeWindow(WindowLabel::kClosed, 300 + seed);
    const SyntheticWindow damaged = MakeWindow(WindowLabel::kDamaged, 300 + seed);
    const LabelingResult closed_result = LabelWindow(closed.points, closed.temperature_c, options);
    const LabelingResult damaged_result =
        LabelWindow(damaged.points, damaged.temperature_c, options);
    ASSERT_TRUE(closed_result.ok && damaged_result.ok);
    const int d = static_cast<int>(WindowLabel::kDamaged);
    const int o = static_cast<int>(WindowLabel::kOpen);
    EXPECT_LT(damaged_result.energy[d], 0.5 * closed_result.energy[d]) << seed;
    EXPECT_NE(damaged_result.label, WindowLabel::kDamaged) << seed;
    // The posterior ratio is exactly the score difference of Eq. 2–4.
    const double log_ratio = std::log(damaged_result.posterior[o] / damaged_result.posterior[d]);
    const double expected = -damaged_result.energy[o] - damaged_result.log_z[o] +
                            damaged_result.energy[d] + damaged_result.log_z[d];
    EXPECT_NEAR(log_ratio, expected, 1e-9) << seed;
  }
}

TEST(LabelWindow, AlternatingRoughnessIsDamaged) {
  // What E_D = a_rough·n/Σd rewards is roughness beyond white noise: a
  // checkerboard of ±1 K (every grid neighbour differs by 2 K) is damaged;
  // the same pattern at ±0.3 K is closed.
  for (double amplitude : {1.0, 0.3}) {
    SyntheticWindow window;
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 8; ++j) {
        window.points.emplace_back(0.17f * i, 0.0f, 0.16f * j);
        window.temperature_c.push_back(
            Quantize(15.0 + ((i + j) % 2 == 0 ? amplitude : -amplitude)));
      }
    }
    const LabelingResult result =
        LabelWindow(window.points, window.temperature_c, FreshOptions(Variant::kRobust));
    ASSERT_TRUE(result.ok) << result.failure;
    EXPECT_EQ(result.label, amplitude > 0.5 ? WindowLabel::kDamaged : WindowLabel::kClosed)
        << amplitude;
  }
}

TEST(LabelWindow, PaperVariantRunsAsPublished) {
  const SyntheticWindow open = MakeWindow(WindowLabel::kOpen, 7);
  const LabelingResult result =
      LabelWindow(open.points, open.temperature_c, FreshOptions(Variant::kPaper));
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_EQ(result.label, WindowLabel::kOpen);
  for (double log_z : result.log_z) EXPECT_TRUE(std::isfinite(log_z));
}

TEST(LabelWindow, RejectsBadInputWithReasons) {
  const SyntheticWindow window = MakeWindow(WindowLabel::kClosed, 1);
  LabelingOptions options = FreshOptions(Variant::kRobust);
  std::vector<float> short_t(window.temperature_c.begin(), window.temperature_c.end() - 1);
  LabelingResult result = LabelWindow(window.points, short_t, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("temperatures"), std::string::npos) << result.failure;

  std::vector<float> mostly_nan(window.temperature_c.size(), std::nanf(""));
  mostly_nan[0] = 18.0f;
  mostly_nan[1] = 18.1f;
  result = LabelWindow(window.points, mostly_nan, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("k_neighbours + 1"), std::string::npos) << result.failure;
  EXPECT_EQ(result.points_used, 2);

  options.box_width = -1.0;
  result = LabelWindow(window.points, window.temperature_c, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("box_width"), std::string::npos) << result.failure;

  options = FreshOptions(Variant::kRobust);
  options.k_neighbours = 0;
  EXPECT_FALSE(LabelWindow(window.points, window.temperature_c, options).ok);

  // A constant window: E_O = E_D = +inf, closed with certainty, no crash.
  std::vector<float> flat(window.temperature_c.size(), 18.3f);
  result = LabelWindow(window.points, flat, FreshOptions(Variant::kRobust));
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_EQ(result.label, WindowLabel::kClosed);
  EXPECT_EQ(result.posterior[1], 0.0);
  EXPECT_EQ(result.posterior[2], 0.0);
}

TEST(LabelWindow, NanPointsAreDroppedNotFatal) {
  SyntheticWindow window = MakeWindow(WindowLabel::kOpen, 2);
  window.temperature_c[3] = std::nanf("");
  window.points[5].x() = std::nanf("");
  const LabelingResult result =
      LabelWindow(window.points, window.temperature_c, FreshOptions(Variant::kRobust));
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_EQ(result.points_used, 62);
  EXPECT_EQ(result.label, WindowLabel::kOpen);
}

TEST(LabelWindow, CacheHitsAreExactAndTheFileRoundTrips) {
  ZCache cache;
  LabelingOptions options;
  options.robust_energy = RobustEnergy::kTableTwo;
  options.z_cache = &cache;
  options.seed = 42;
  const SyntheticWindow window = MakeWindow(WindowLabel::kClosed, 3);
  const LabelingResult first = LabelWindow(window.points, window.temperature_c, options);
  ASSERT_TRUE(first.ok);
  EXPECT_FALSE(first.z_from_cache);
  EXPECT_EQ(cache.size(), 3u);
  const LabelingResult second = LabelWindow(window.points, window.temperature_c, options);
  EXPECT_TRUE(second.z_from_cache);
  EXPECT_EQ(first.posterior, second.posterior);

  const std::string path = std::string(THERMO_BINARY_DIR) + "/labeling_test_zcache.txt";
  std::string error;
  ASSERT_TRUE(cache.Save(path, &error)) << error;
  ZCache loaded;
  ASSERT_TRUE(loaded.Load(path, &error)) << error;
  EXPECT_EQ(loaded.size(), 3u);
  options.z_cache = &loaded;
  const LabelingResult third = LabelWindow(window.points, window.temperature_c, options);
  EXPECT_TRUE(third.z_from_cache);
  for (int l = 0; l < kNumLabels; ++l) EXPECT_EQ(third.log_z[l], first.log_z[l]);

  // Another seed or box width is another key.
  options.box_width = 3.0;
  EXPECT_FALSE(LabelWindow(window.points, window.temperature_c, options).z_from_cache);

  // Offline mode: one canonical Z per n serves windows of any shape.
  options = LabelingOptions();
  options.robust_energy = RobustEnergy::kTableTwo;
  options.z_cache = &cache;
  options.z_mode = ZMode::kOffline;
  const SyntheticWindow other = MakeWindow(WindowLabel::kOpen, 4);
  EXPECT_FALSE(LabelWindow(window.points, window.temperature_c, options).z_from_cache);
  EXPECT_TRUE(LabelWindow(other.points, other.temperature_c, options).z_from_cache);

  std::FILE* bad = std::fopen(path.c_str(), "w");
  ASSERT_NE(bad, nullptr);
  std::fputs("thermo-zcache 0\n", bad);
  std::fclose(bad);
  EXPECT_FALSE(loaded.Load(path, &error));
  EXPECT_NE(error.find("line 1"), std::string::npos) << error;
  EXPECT_FALSE(loaded.Load(path + ".missing", &error));
  std::remove(path.c_str());
}

TEST(LabelWindow, ThreadCountDoesNotChangeTheResult) {
  const SyntheticWindow window = MakeWindow(WindowLabel::kDamaged, 9);
  for (Variant variant : {Variant::kRobust, Variant::kPaper}) {
    ZCache cache_one;
    ZCache cache_two;
    LabelingOptions options;
    options.variant = variant;
    options.z_cache = &cache_one;
    const LabelingResult one = LabelWindow(window.points, window.temperature_c, options);
    options.threads = 2;
    options.z_cache = &cache_two;
    const LabelingResult two = LabelWindow(window.points, window.temperature_c, options);
    EXPECT_EQ(one.posterior, two.posterior);
    EXPECT_EQ(one.log_z, two.log_z);
  }
}

}  // namespace
}  // namespace thermo::core
