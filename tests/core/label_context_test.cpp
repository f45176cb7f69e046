// The window context of the robust labeling (core/label_context.h): on a
// synthetic wall with a window whose regions have known temperatures, every
// median and feature equals its analytic value; points in front of the wall
// (clutter) and beyond the glass band (the outdoors) are not counted; bad
// rectangles give an invalid context instead of a crash.
#include "thermo/core/label_context.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace thermo::core {
namespace {

// A wall at y = 2 seen from the origin (inward normal (0, −1), offset −2;
// u = −n_y·x + n_x·y = x). Window u ∈ [−0.5, 0.5], z ∈ [0, 1] with its glass
// 0.15 m behind the wall plane; grid spacing 1 cm.
struct SyntheticWall {
  ThermalCloud cloud;
  WallLine wall;
  std::array<Eigen::Vector3d, 4> corners{};
};

void Add(ThermalCloud* cloud, double x, double y, double z, double t) {
  cloud->points_data.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                  static_cast<float>(z));
  cloud->temperature_c.push_back(static_cast<float>(t));
  cloud->reflectance.push_back(0.5f);
}

// The wall and the window rectangle of MakeWall and MakePane, no points yet.
SyntheticWall UnitWindow() {
  SyntheticWall s;
  s.wall.normal = Eigen::Vector2d(0.0, -1.0);
  s.wall.offset = -2.0;
  s.corners = {Eigen::Vector3d(-0.5, 2.0, 0.0), Eigen::Vector3d(0.5, 2.0, 0.0),
               Eigen::Vector3d(0.5, 2.0, 1.0), Eigen::Vector3d(-0.5, 2.0, 1.0)};
  return s;
}

// Calls f(x, z, inside) at the 1 cm grid's points, x in [−1.5, 1.5], z in
// [−0.8, 1.8]; inside: within the window rectangle.
template <typename F>
void ForEachGridPoint(const F& f) {
  for (int i = -150; i <= 150; ++i) {
    for (int j = -80; j <= 180; ++j) {
      const double x = 0.01 * i + 0.005, z = 0.01 * j + 0.005;
      f(x, z, std::abs(x) <= 0.5 && z >= 0.0 && z <= 1.0);
    }
  }
}

// Wall 20 °C, except the strip below the sill at 14 °C; the window's glass
// 10 + 4·z °C in its inner part and 9 °C in the 8 cm edge band; a cold
// clutter object in front and the outdoors (0 °C) behind, inside the rectangle.
// With edge_band false the glass is the ramp everywhere; with streaks, every
// fourth 2 cm column of the glass is 3 K colder (sharp-sided cold fingers).
// bottom_edge_c: the temperature of the bottom edge band (a leak along the sill).
SyntheticWall MakeWall(bool edge_band = true, bool streaks = false, double bottom_edge_c = 9.0) {
  SyntheticWall s = UnitWindow();
  ForEachGridPoint([&](double x, double z, bool inside) {
    if (inside) {
      const double edge = std::min({x + 0.5, 0.5 - x, z, 1.0 - z});
      const bool streak = streaks && static_cast<int>(std::floor((x + 0.5) / 0.02)) % 4 == 1;
      const double band_c = z <= 0.08 && edge == z ? bottom_edge_c : 9.0;
      Add(&s.cloud, x, 2.15, z,
          (edge_band && edge <= 0.08) ? band_c : 10.0 + 4.0 * z - (streak ? 3.0 : 0.0));
      Add(&s.cloud, x, 2.6, z, 0.0);  // outdoors, beyond the glass band
      return;
    }
    const bool below = z < 0.0 && std::abs(x) <= 0.5;
    Add(&s.cloud, x, 2.0, z, below ? 14.0 : 20.0);
  });
  for (int k = 0; k < 200; ++k) Add(&s.cloud, 0.001 * k, 1.5, 0.5, -5.0);  // clutter in front
  return s;
}

TEST(WindowContext, RegionsAndFeaturesMatchTheirAnalyticValues) {
  const SyntheticWall s = MakeWall();
  const WindowContext c = ComputeWindowContext(s.cloud, s.wall, s.corners);
  ASSERT_TRUE(c.valid);
  EXPECT_EQ(c.window_points, 100 * 100);  // only the glass layer, no clutter or outdoors
  EXPECT_FLOAT_EQ(c.wall_c, 20.0);
  // The strip under the sill (8 cm gap, 50 cm deep) lies entirely in the 14 °C part.
  EXPECT_FLOAT_EQ(c.below_c, 14.0);
  EXPECT_FLOAT_EQ(c.edge_c, 9.0);
  // Centre: z in [0.2, 0.8] → median 10 + 4·0.5 = 12.
  EXPECT_NEAR(c.centre_c, 12.0, 0.03);
  // Top quarter z in [0.75, 1]: the edge band (9 °C) holds 8 of its 25 rows at
  // every column and both side bands; the inner part is 10 + 4z ∈ [13, 13.68].
  EXPECT_GT(c.top_c, 9.0);
  EXPECT_LT(c.bottom_c, c.top_c);
  const auto f = ContextFeatures(c);
  const double contrast = c.wall_c - c.median_c;
  EXPECT_NEAR(f[kColdness], std::log(contrast + 0.05), 1e-12);
  EXPECT_NEAR(f[kBelowCooling], (20.0 - 14.0) / (std::abs(contrast) + 0.1), 1e-6);
  EXPECT_NEAR(f[kVerticalTilt], (c.top_c - c.bottom_c) / (c.q95_c - c.q05_c + 0.06), 1e-12);
  EXPECT_NEAR(f[kEdgeContrast], (c.centre_c - 9.0) / (std::abs(contrast) + 0.1), 1e-6);
  EXPECT_GT(f[kVerticalTilt], 0.0);  // warmer at the top
  EXPECT_NEAR(f[kColdTail], (c.median_c - c.q05_c) / (std::abs(contrast) + 0.1), 1e-12);
  // Fill: the same 1 cm grid inside and on the wall. The ring (0.2–1.0 m out,
  // at or above the sill) is clipped by the synthetic wall's top (z < 1.805),
  // so the ratio is (10000 / 1.0) / (ring points / ring area).
  const double ring_area = (1.0 + 2.0) * (1.0 + 1.0) - (1.0 + 0.4) * (1.0 + 0.2);
  EXPECT_NEAR(c.ring_area_m2, ring_area, 1e-12);
  EXPECT_NEAR(f[kFill], std::log(10000.0 / (c.wall_points / ring_area) + 0.05), 1e-9);
  EXPECT_GT(f[kFill], std::log(1.05));  // the clipped ring looks sparser than the window
  // The window's median over the 100 × 100 glass points, by brute force.
  std::vector<double> t;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      const double x = -0.495 + 0.01 * i, z = 0.005 + 0.01 * j;
      const double edge = std::min({x + 0.5, 0.5 - x, z, 1.0 - z});
      t.push_back(static_cast<float>(edge <= 0.08 ? 9.0 : 10.0 + 4.0 * z));
    }
  }
  std::sort(t.begin(), t.end());
  EXPECT_NEAR(c.median_c, 0.5 * (t[4999] + t[5000]), 1e-5);
}

// A 1 m pane at depth 0.15 on the y = 2 wall (20 °C), the glass 10 °C;
// with `reveal`, the left reveal seen obliquely (points at depth 0.02–0.12 on
// u = −0.5, 5 °C); with `fingers`, every fourth 2 cm column of the glass within
// 0.2 m of the sill 3 K colder (cold fingers from a leaking bottom edge).
SyntheticWall MakePane(bool reveal, bool fingers) {
  SyntheticWall s = UnitWindow();
  ForEachGridPoint([&](double x, double z, bool inside) {
    if (inside) {
      const bool finger =
          fingers && z <= 0.2 && static_cast<int>(std::floor((x + 0.5) / 0.02)) % 4 == 1;
      Add(&s.cloud, x, 2.15, z, finger ? 7.0 : 10.0);
      return;
    }
    Add(&s.cloud, x, 2.0, z, 20.0);
  });
  if (reveal) {
    for (int j = 0; j < 100; ++j) {
      for (int k = 0; k <= 10; ++k) Add(&s.cloud, -0.5, 2.02 + 0.01 * k, 0.005 + 0.01 * j, 5.0);
    }
  }
  return s;
}

TEST(WindowContext, PaneStatisticsLeaveTheRevealOutAndSeeColdFingers) {
  const SyntheticWall pane = MakePane(true, false);
  const WindowContext smooth = ComputeWindowContext(pane.cloud, pane.wall, pane.corners);
  ASSERT_TRUE(smooth.valid);
  EXPECT_NEAR(smooth.glass_depth_m, 0.15, 1e-6);
  EXPECT_EQ(smooth.glass_points, 100 * 100);
  EXPECT_FLOAT_EQ(smooth.frame_c, 5.0);  // the reveal, not the glass
  // The frame keeps the scale ∝ ΔT: |20 − 5| + 0.1.
  EXPECT_NEAR(smooth.glass_scale_k, 15.1, 1e-6);
  EXPECT_NEAR(smooth.glass_edge_drop_k, 0.0, 1e-6);  // a uniform pane
  EXPECT_EQ(smooth.glass_dip_fraction, 0.0);
  EXPECT_NEAR(smooth.glass_streak_k, 0.0, 1e-6);
  // The old edge strips take the cold reveal as a cold left edge (a closed
  // window's fitted edge_cold_range is 0.15 ± 0.28).
  EXPECT_GT(ContextFeatures(smooth)[kEdgeColdRange], 0.4);

  const SyntheticWall leaky = MakePane(false, true);
  const WindowContext l = ComputeWindowContext(leaky.cloud, leaky.wall, leaky.corners);
  ASSERT_TRUE(l.valid);
  EXPECT_TRUE(std::isnan(l.frame_c));  // no frame points
  // Scale: |20 − median| + 0.1 = 10.1; a dip is 0.08·10.1 + 0.05 = 0.858 colder.
  EXPECT_NEAR(l.glass_scale_k, 10.1, 1e-6);
  // The measured spacing is the grid's 1 cm, so the bins are 2 cm. The bottom
  // edge's near band (5–15 cm of the 1 m side, ends 15 cm off: u − u0 from 0.155 to
  // 0.845) fills the 2 cm bins 7…42, and the fingers' bins (index 1 mod 4: 9 of
  // the 36) are 3 K below their running median.
  EXPECT_NEAR(l.glass_dip_fraction, 9.0 / 36.0, 1e-9);
  EXPECT_NEAR(l.glass_edge_drop_k, 3.0, 1e-6);  // q10 in a finger, inner glass 10 °C
  EXPECT_GT(l.glass_streak_k, 1.0);
  const auto fl = ContextFeatures(l), fs = ContextFeatures(smooth);
  EXPECT_NEAR(fl[kGlassDipFraction], std::log(9.0 / 36.0 + 0.01), 1e-9);
  EXPECT_NEAR(fl[kGlassEdgeDrop], 3.0 / 10.1, 1e-6);
  EXPECT_NEAR(fl[kGlassStreak], std::log(l.glass_streak_k / 10.1 + 0.005), 1e-12);
  EXPECT_NEAR(fs[kGlassDipFraction], std::log(0.01), 1e-12);
  EXPECT_LT(fs[kGlassStreak], fl[kGlassStreak] - 3.0);
}

TEST(WindowContext, NeighboursOnTheWallAreLeftOutOfTheWallReference) {
  // Two neighbours of the pane on its wall, one to its right and a transom
  // above, whose surroundings are 12 °C (an open window's cold air): most of
  // the pane's wall ring. Alone, the ring reads the cold air; with them as
  // neighbours, only the 20 °C wall.
  SyntheticWall s = MakePane(false, false);
  const std::array<Eigen::Vector3d, 4> right = {
      Eigen::Vector3d(0.55, 2.0, -0.5), Eigen::Vector3d(1.5, 2.0, -0.5),
      Eigen::Vector3d(1.5, 2.0, 1.0), Eigen::Vector3d(0.55, 2.0, 1.0)};
  const std::array<Eigen::Vector3d, 4> above = {
      Eigen::Vector3d(-1.5, 2.0, 1.3), Eigen::Vector3d(1.5, 2.0, 1.3),
      Eigen::Vector3d(1.5, 2.0, 2.0), Eigen::Vector3d(-1.5, 2.0, 2.0)};
  const double m = WindowContextOptions{}.neighbour_margin_m;
  for (std::size_t i = 0; i < s.cloud.points_data.size(); ++i) {
    const Eigen::Vector3f& p = s.cloud.points_data[i];
    if (std::abs(p.y() - 2.0f) > 1e-4f) continue;  // wall points only
    const bool near_right = p.x() >= 0.55 - m && p.z() <= 1.0 + m && p.z() >= -0.5 - m;
    const bool near_above = p.z() >= 1.3 - m;
    if (near_right || near_above) s.cloud.temperature_c[i] = 12.0f;
  }
  const WindowContext alone = ComputeWindowContext(s.cloud, s.wall, s.corners);
  const WindowContext with = ComputeWindowContext(s.cloud, s.wall, s.corners, {}, {right, above});
  EXPECT_FLOAT_EQ(alone.wall_c, 12.0f);
  EXPECT_FLOAT_EQ(with.wall_c, 20.0f);
  EXPECT_LT(with.wall_points, alone.wall_points / 2);
  EXPECT_EQ(with.window_points, alone.window_points);  // the pane itself is untouched
  // Through the one-pass API, the windows of one wall are each other's neighbours.
  const std::vector<WindowContext> all = ComputeWindowContexts(
      s.cloud, {WindowRectangle{s.wall, s.corners}, WindowRectangle{s.wall, right},
                WindowRectangle{s.wall, above}});
  EXPECT_EQ(all[0].wall_points, with.wall_points);
  EXPECT_FLOAT_EQ(all[0].wall_c, 20.0f);
  WindowContextOptions none;
  none.neighbour_margin_m = 0.0;  // only the neighbours' own rectangles left out
  EXPECT_GT(ComputeWindowContext(s.cloud, s.wall, s.corners, none, {right, above}).wall_points,
            with.wall_points);
}

TEST(WindowContext, FineRoughnessIsZeroOnARampAndLargeOnSharpStreaks) {
  // A linear ramp on the 2 cm grid: every cell with neighbours on both sides in
  // z equals the median of its 8 neighbours; only the top and bottom rows (4 %
  // of the cells) deviate, so the 90 % quantile is 0.
  const WindowContext ramp =
      ComputeWindowContext(MakeWall(false).cloud, MakeWall(false).wall, MakeWall(false).corners);
  ASSERT_TRUE(ramp.valid);
  EXPECT_NEAR(ramp.fine_deviation_k, 0.0, 1e-5);
  // Streaks one cell wide every fourth column: a streak cell's neighbours are
  // 6 warm (t − δ, t, t + δ twice; δ = 4 K/m · 2 cm) and 2 cold, so their
  // median is t − δ/2 and the cell deviates 3 − δ/2 = 2.96 K; a cell next to a
  // streak has 3 cold of 8 (median t, deviation 0): 25 % of the cells deviate.
  const SyntheticWall streaky = MakeWall(false, true);
  const WindowContext rough = ComputeWindowContext(streaky.cloud, streaky.wall, streaky.corners);
  EXPECT_NEAR(rough.fine_deviation_k, 2.96, 1e-4);
  const auto f = ContextFeatures(rough);
  EXPECT_NEAR(f[kFineRoughness],
              std::log(rough.fine_deviation_k / (rough.q95_c - rough.q05_c + 0.06) + 0.005), 1e-9);
  EXPECT_GT(f[kFineRoughness], ContextFeatures(ramp)[kFineRoughness] + 2.0);
}

TEST(WindowContext, EdgeStripsSeeOneLeakyEdgeAndStreaksAlongIt) {
  // Every edge band at 9 °C: 40 % of each 0.2 m strip, so every strip's 10 %
  // quantile is 9 °C and the coldest edge is no colder than the warmest.
  const SyntheticWall even = MakeWall();
  const WindowContext c = ComputeWindowContext(even.cloud, even.wall, even.corners);
  ASSERT_TRUE(c.valid);
  for (double q : c.edge_q10_c) EXPECT_FLOAT_EQ(q, 9.0);
  const auto f = ContextFeatures(c);
  const double scale = std::abs(c.wall_c - c.median_c) + 0.1;
  EXPECT_NEAR(f[kEdgeColdMax], (c.median_c - 9.0) / scale, 1e-6);
  EXPECT_NEAR(f[kEdgeColdRange], 0.0, 1e-6);
  // A leak along the sill: the bottom band 3 K colder; the others unchanged.
  const SyntheticWall leaky = MakeWall(true, false, 6.0);
  const WindowContext l = ComputeWindowContext(leaky.cloud, leaky.wall, leaky.corners);
  EXPECT_FLOAT_EQ(l.edge_q10_c[0], 6.0);
  for (int e = 1; e < 4; ++e) EXPECT_FLOAT_EQ(l.edge_q10_c[e], 9.0);
  const auto fl = ContextFeatures(l);
  const double leaky_scale = std::abs(l.wall_c - l.median_c) + 0.1;
  EXPECT_NEAR(fl[kEdgeColdRange], 3.0 / leaky_scale, 1e-6);
  EXPECT_NEAR(fl[kEdgeColdMax], (l.median_c - 6.0) / leaky_scale, 1e-6);

  // Streaks: on the ramp every profile is smooth (only the ends of a z
  // profile, where the running window is one-sided, deviate by a few 0.08 K
  // bin steps); with a 3 K colder 2 cm column in every fourth bin, the
  // bottom strip's profile is 3 K off its running median in 1 of 4 bins:
  // RMS 3/√4 = 1.5 K, less a little at the corners.
  const SyntheticWall ramp = MakeWall(false);
  const WindowContext r = ComputeWindowContext(ramp.cloud, ramp.wall, ramp.corners);
  for (double rms : r.edge_streak_k) EXPECT_LT(rms, 0.1);
  EXPECT_EQ(r.edge_cold_fraction, 0.0);  // 10 + 4z is nowhere below median − scale/4
  const SyntheticWall streaky = MakeWall(false, true);
  const WindowContext st = ComputeWindowContext(streaky.cloud, streaky.wall, streaky.corners);
  EXPECT_NEAR(st.edge_streak_k[0], 1.5, 0.15);
  EXPECT_NEAR(st.edge_streak_k[2], 1.5, 0.15);
  // The side strips' profiles run along z, where a streak column is a
  // constant offset; only near the corners (where the strip narrows and its
  // column mix changes) does the profile move.
  EXPECT_LT(st.edge_streak_k[1], 0.25 * st.edge_streak_k[0]);
  EXPECT_LT(st.edge_streak_k[3], 0.25 * st.edge_streak_k[0]);
  EXPECT_GT(st.edge_cold_fraction, 0.1);
  EXPECT_GT(ContextFeatures(st)[kEdgeStreak], ContextFeatures(r)[kEdgeStreak] + 2.0);
  EXPECT_GT(ContextFeatures(st)[kEdgeFineRoughness], ContextFeatures(r)[kEdgeFineRoughness] + 2.0);
}

TEST(WindowContext, MissingRegionsAreNaNAndBadInputIsInvalid) {
  SyntheticWall s = MakeWall();
  // A window at the floor: nothing below it, so below_cooling is unknown.
  std::array<Eigen::Vector3d, 4> low = s.corners;
  for (auto& corner : low) corner.z() -= 0.8;
  const WindowContext c = ComputeWindowContext(s.cloud, s.wall, low);
  EXPECT_TRUE(std::isnan(c.below_c));
  EXPECT_TRUE(std::isnan(ContextFeatures(c)[kBelowCooling]));
  // Degenerate and non-finite rectangles, an empty cloud: invalid, all NaN.
  std::array<Eigen::Vector3d, 4> flat = s.corners;
  for (auto& corner : flat) corner.z() = 0.5;
  EXPECT_FALSE(ComputeWindowContext(s.cloud, s.wall, flat).valid);
  std::array<Eigen::Vector3d, 4> nan = s.corners;
  nan[2].x() = std::nan("");
  EXPECT_FALSE(ComputeWindowContext(s.cloud, s.wall, nan).valid);
  EXPECT_FALSE(ComputeWindowContext(ThermalCloud{}, s.wall, s.corners).valid);
  for (double f : ContextFeatures(ComputeWindowContext(ThermalCloud{}, s.wall, s.corners))) {
    EXPECT_TRUE(std::isnan(f));
  }
  DetectedWindow window;
  window.wall = 7;  // no such wall
  window.corners_data = s.corners;
  const auto wall_missing = DetectedWindowsContextFeatures(s.cloud, WallResult{}, {window});
  ASSERT_EQ(wall_missing.size(), 1u);
  for (double f : wall_missing[0]) EXPECT_TRUE(std::isnan(f));
  WindowContextOptions options;
  options.ring_outer_m = 0.1;  // inside the inner ring radius
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("ring_outer_m"), std::string::npos);
  options = WindowContextOptions();
  options.leak_outer_share = 0.3;  // beyond the leak band
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("leak_band_share"), std::string::npos);
  EXPECT_FALSE(ComputeWindowContext(s.cloud, s.wall, s.corners, options).valid);
  options = WindowContextOptions();
  options.sash_lean_max = -0.1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("sash_lean_max"), std::string::npos);
}

// The window of MakeWall with its sash tilted into the room by `angle_deg`
// about the sill: the glass at depth 0.15 − z·tan(angle), 16 − 4z °C (colder at
// the top, where the outdoor air comes in), the outdoors behind.
SyntheticWall MakeTiltedSash(double angle_deg) {
  SyntheticWall s = MakeWall();
  const double lean = std::tan(angle_deg * 3.14159265358979323846 / 180.0);
  ThermalCloud cloud;
  for (std::size_t i = 0; i < s.cloud.points_data.size(); ++i) {
    const Eigen::Vector3f& p = s.cloud.points_data[i];
    const bool glass = std::abs(p.x()) <= 0.5f && p.z() >= 0.0f && p.z() <= 1.0f &&
                       std::abs(p.y() - 2.15f) < 1e-4f;
    if (!glass) {
      Add(&cloud, p.x(), p.y(), p.z(), s.cloud.temperature_c[i]);
      continue;
    }
    Add(&cloud, p.x(), 2.15 - p.z() * lean, p.z(), 16.0 - 4.0 * p.z());
  }
  s.cloud = cloud;
  return s;
}

TEST(WindowContext, SashLeanFollowsATiltedSashAndIsZeroOnAFlatPane) {
  // A flat pane: every glass point at the same depth, no lean.
  const WindowContext flat =
      ComputeWindowContext(MakeWall().cloud, MakeWall().wall, MakeWall().corners);
  ASSERT_TRUE(flat.valid);
  EXPECT_NEAR(flat.top_depth_m, 0.15, 1e-6);
  EXPECT_NEAR(ContextFeatures(flat)[kSashLean], 0.0, 1e-6);
  for (double angle : {5.0, 15.0, 20.0}) {
    const SyntheticWall s = MakeTiltedSash(angle);
    const WindowContext c = ComputeWindowContext(s.cloud, s.wall, s.corners);
    ASSERT_TRUE(c.valid) << angle;
    const auto f = ContextFeatures(c);
    // The quarters' median depths lie on the plane: the lean is tan(angle)
    // (the medians of z in the top and bottom quarters are 0.75 apart on the
    // 1 cm grid: 0.875 − 0.125).
    EXPECT_NEAR(f[kSashLean], std::tan(angle * 3.14159265358979323846 / 180.0), 0.01) << angle;
    // Colder at the top: the tilted sash's gradient.
    ASSERT_TRUE(std::isfinite(f[kVerticalTilt])) << angle;
    EXPECT_LT(f[kVerticalTilt], 0.0) << angle;
  }
  // At 20° the whole top quarter is more than 5 cm in front of the wall plane:
  // with a band that does not lean the top is unknown.
  WindowContextOptions upright;
  upright.sash_lean_max = 0.0;
  const SyntheticWall steep = MakeTiltedSash(20.0);
  const auto f =
      ContextFeatures(ComputeWindowContext(steep.cloud, steep.wall, steep.corners, upright));
  EXPECT_TRUE(std::isnan(f[kVerticalTilt]));
  EXPECT_TRUE(std::isnan(f[kSashLean]));
}

// Bitwise equality of two feature arrays, NaN equal to NaN.
void ExpectSameFeatures(const std::array<double, kNumContextFeatures>& a,
                        const std::array<double, kNumContextFeatures>& b, const std::string& what) {
  for (int k = 0; k < kNumContextFeatures; ++k) {
    if (std::isnan(a[k]) || std::isnan(b[k])) {
      EXPECT_TRUE(std::isnan(a[k]) && std::isnan(b[k])) << what << " feature " << k;
    } else {
      EXPECT_EQ(a[k], b[k]) << what << " feature " << k;
    }
  }
}

TEST(WindowContext, OnePassOverManyWindowsEqualsOnePassEach) {
  // Three windows on the y = 2 wall (two of them overlapping boxes, one a
  // tilted sash), one on the x = 1.8 wall and one whose wall is missing, in a
  // cloud that also holds the second wall's points.
  SyntheticWall s = MakeTiltedSash(12.0);
  const SyntheticWall flat = MakeWall(true, true, 5.0);
  for (std::size_t i = 0; i < flat.cloud.points_data.size(); i += 3) {
    const Eigen::Vector3f& p = flat.cloud.points_data[i];
    // The second wall: the synthetic wall turned to x = 1.8 (normal (−1, 0)).
    Add(&s.cloud, 1.8 + (p.y() - 2.0), p.x(), p.z(), flat.cloud.temperature_c[i]);
  }
  WallResult walls;
  walls.walls[0] = s.wall;
  walls.walls[1].normal = Eigen::Vector2d(-1.0, 0.0);
  walls.walls[1].offset = -1.8;
  std::vector<DetectedWindow> windows(5);
  windows[0].wall = 0;
  windows[0].corners_data = s.corners;
  windows[1].wall = 0;
  windows[1].corners_data = {Eigen::Vector3d(-1.2, 2.0, 0.3), Eigen::Vector3d(-0.3, 2.0, 0.3),
                             Eigen::Vector3d(-0.3, 2.0, 1.2), Eigen::Vector3d(-1.2, 2.0, 1.2)};
  windows[2].wall = 0;
  windows[2].corners_data = {Eigen::Vector3d(0.6, 2.0, 0.1), Eigen::Vector3d(1.4, 2.0, 0.1),
                             Eigen::Vector3d(1.4, 2.0, 0.9), Eigen::Vector3d(0.6, 2.0, 0.9)};
  windows[3].wall = 1;
  // On the x = 1.8 wall, u = −n_y·x + n_x·y = −y: the window at y ∈ [−0.5, 0.5].
  windows[3].corners_data = {Eigen::Vector3d(1.8, 0.5, 0.0), Eigen::Vector3d(1.8, -0.5, 0.0),
                             Eigen::Vector3d(1.8, -0.5, 1.0), Eigen::Vector3d(1.8, 0.5, 1.0)};
  windows[4].wall = 7;  // no such wall
  windows[4].corners_data = s.corners;
  ContextFrame frame;
  const auto together =
      DetectedWindowsContextFeatures(s.cloud, walls, windows, Season::kHeating, &frame);
  EXPECT_GT(frame.scale_k, 0.0);
  EXPECT_EQ(frame.sign, 1.0);
  ASSERT_EQ(together.size(), windows.size());
  int finite_windows = 0;
  // Each window alone, with the other windows of its wall (of the first
  // four; the fifth has no wall) as its neighbours.
  auto neighbours_of = [&](std::size_t w) {
    std::vector<std::array<Eigen::Vector3d, 4>> neighbours;
    for (std::size_t q = 0; q < 4; ++q) {
      if (q != w && windows[q].wall == windows[w].wall) {
        neighbours.push_back(windows[q].corners_data);
      }
    }
    return neighbours;
  };
  auto alone = [&](std::size_t w) {
    return ContextFeatures(ComputeWindowContext(s.cloud, walls.walls[windows[w].wall],
                                                windows[w].corners_data, {}, neighbours_of(w),
                                                frame));
  };
  for (std::size_t w = 0; w < 4; ++w) {
    ExpectSameFeatures(together[w], alone(w), "window " + std::to_string(w));
    finite_windows += std::isfinite(together[w][kColdness]) ? 1 : 0;
  }
  for (double f : together[4]) EXPECT_TRUE(std::isnan(f));
  EXPECT_EQ(finite_windows, 4);  // every window but the one without a wall (checked above)
  EXPECT_GT(together[0][kSashLean], 0.15);
  EXPECT_NEAR(together[3][kSashLean], 0.0, 1e-6);
  // The contexts themselves, through ComputeWindowContexts.
  std::vector<WindowRectangle> rectangles;
  for (int w = 0; w < 4; ++w) {
    rectangles.push_back(WindowRectangle{walls.walls[windows[w].wall], windows[w].corners_data});
  }
  const std::vector<WindowContext> contexts = ComputeWindowContexts(s.cloud, rectangles);
  for (std::size_t w = 0; w < 4; ++w) {
    const WindowContext one = ComputeWindowContext(
        s.cloud, rectangles[w].wall, rectangles[w].corners_data, {}, neighbours_of(w));
    EXPECT_EQ(contexts[w].window_points, one.window_points) << w;
    EXPECT_EQ(contexts[w].wall_points, one.wall_points) << w;
    EXPECT_EQ(contexts[w].below_points, one.below_points) << w;
  }
  EXPECT_TRUE(ComputeWindowContexts(s.cloud, {}).empty());
}

// A pane with a reveal (frame, 5 °C), fingers from the sill (7 °C) on a 10 °C
// glass, in a 20 °C wall, on a grid of spacing h (m): MakePane's scene at any
// scan density. `pane_c` is the glass temperature (a glazing U shift).
SyntheticWall MakeScannedPane(double h, double pane_c = 10.0) {
  SyntheticWall s = UnitWindow();
  const int nx = static_cast<int>(std::lround(1.5 / h)),
            nz = static_cast<int>(std::lround(0.8 / h));
  for (int i = -nx; i < nx; ++i) {
    for (int j = -nz; j < static_cast<int>(std::lround(1.8 / h)); ++j) {
      const double x = h * (i + 0.5), z = h * (j + 0.5);
      if (std::abs(x) <= 0.5 && z >= 0.0 && z <= 1.0) {
        const bool finger = z <= 0.2 && static_cast<int>(std::floor((x + 0.5) / 0.04)) % 4 == 1;
        Add(&s.cloud, x, 2.15, z, finger ? pane_c - 3.0 : pane_c);
        if (x < -0.5 + h) {  // the left reveal, seen obliquely
          for (double d = 0.02; d < 0.125; d += h) Add(&s.cloud, -0.5, 2.0 + d, z, 5.0);
        }
        continue;
      }
      Add(&s.cloud, x, 2.0, z, 20.0);
    }
  }
  return s;
}

// The features of the scene's one window through the pipeline's entry point.
std::array<double, kNumContextFeatures> RoomFeatures(const SyntheticWall& s, Season season,
                                                     ContextFrame* frame) {
  WallResult walls;
  walls.walls[0] = s.wall;
  DetectedWindow window;
  window.wall = 0;
  window.corners_data = s.corners;
  return DetectedWindowsContextFeatures(s.cloud, walls, {window}, season, frame).front();
}

void ExpectNearFeatures(const std::array<double, kNumContextFeatures>& a,
                        const std::array<double, kNumContextFeatures>& b, double tolerance,
                        const std::string& what) {
  int finite = 0;
  for (int k = 0; k < kNumContextFeatures; ++k) {
    const char* name = ToString(static_cast<ContextFeature>(k));
    ASSERT_EQ(std::isnan(a[k]), std::isnan(b[k])) << what << " " << name;
    if (std::isnan(a[k])) continue;
    ++finite;
    EXPECT_NEAR(a[k], b[k], tolerance) << what << " " << name;
  }
  EXPECT_GE(finite, kNumContextFeatures - 2) << what;  // below_cooling needs no strip here
}

TEST(WindowContextInvariance, ScalingTheRoomsTemperatureDifferenceKeepsTheFeatures) {
  const SyntheticWall base = MakeScannedPane(0.01);
  ContextFrame base_frame;
  const auto f = RoomFeatures(base, Season::kHeating, &base_frame);
  EXPECT_NEAR(base_frame.scale_k, 15.0, 1e-5);  // |wall − frame| = 20 − 5
  for (double k : {0.3, 2.5}) {
    SyntheticWall scaled = base;  // ΔT × k about the indoor 20 °C
    for (float& t : scaled.cloud.temperature_c) t = static_cast<float>(20.0 + k * (t - 20.0));
    ContextFrame frame;
    ExpectNearFeatures(f, RoomFeatures(scaled, Season::kHeating, &frame), 1e-4,
                       "ΔT × " + std::to_string(k));
    EXPECT_NEAR(frame.scale_k, k * base_frame.scale_k, 1e-4);
  }
}

TEST(WindowContextInvariance, ACoolingSeasonWindowLooksLikeAHeatingSeasonOne) {
  const SyntheticWall base = MakeScannedPane(0.01);
  const auto heating = RoomFeatures(base, Season::kHeating, nullptr);
  SyntheticWall mirrored = base;  // outdoors warmer: every contrast mirrored about 20 °C
  for (float& t : mirrored.cloud.temperature_c) t = static_cast<float>(40.0 - t);
  ContextFrame frame;
  ExpectNearFeatures(heating, RoomFeatures(mirrored, Season::kCooling, &frame), 1e-4, "cooling");
  EXPECT_EQ(frame.sign, -1.0);
  // Read as a heating-season room, the warm window is not the same window.
  const auto wrong = RoomFeatures(mirrored, Season::kHeating, nullptr);
  EXPECT_GT(std::abs(wrong[kColdness] - heating[kColdness]), 1.0);
}

TEST(WindowContextInvariance, TheRoomScaleIgnoresTheGlazing) {
  // A pane 6 K colder than the wall (low U) or 15 K colder (high U): the
  // frame, and so the room's scale, is the same; the pane-internal ratios too.
  ContextFrame low_u, high_u;
  const auto low = RoomFeatures(MakeScannedPane(0.01, 14.0), Season::kHeating, &low_u);
  const auto high = RoomFeatures(MakeScannedPane(0.01, 5.0), Season::kHeating, &high_u);
  EXPECT_NEAR(low_u.scale_k, high_u.scale_k, 1e-6);
  EXPECT_NEAR(low[kGlassDipFraction], high[kGlassDipFraction], 1e-9);
  EXPECT_GT(high[kColdness], low[kColdness]);  // the glazing itself stays visible
}

TEST(WindowContextInvariance, HalfThePointSpacingGivesTheSameFeatures) {
  const SyntheticWall coarse = MakeScannedPane(0.01), fine = MakeScannedPane(0.005);
  const WindowContext c = ComputeWindowContext(coarse.cloud, coarse.wall, coarse.corners);
  const WindowContext f = ComputeWindowContext(fine.cloud, fine.wall, fine.corners);
  EXPECT_NEAR(c.spacing_m, 0.01, 1e-6);
  EXPECT_NEAR(f.spacing_m, 0.005, 1e-6);
  EXPECT_NEAR(f.cell_m, 0.5 * c.cell_m, 1e-9);
  const auto fc = RoomFeatures(coarse, Season::kHeating, nullptr);
  const auto ff = RoomFeatures(fine, Season::kHeating, nullptr);
  for (ContextFeature k :
       {kGlassDipFraction, kGlassEdgeDrop, kGlassStreak, kEdgeStreak, kEdgeColdMax, kEdgeColdRange,
        kEdgeColdFraction, kColdTail, kFill, kSashLean, kColdness}) {
    EXPECT_NEAR(fc[k], ff[k], 0.1) << ToString(k);
  }
}

TEST(WindowContext, MeasuredLengthScales) {
  // Spacing: the median nearest-neighbour distance, whatever the extent.
  std::vector<Eigen::Vector2d> grid;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 10; ++j) grid.emplace_back(0.03 * i, 0.03 * j);
  }
  EXPECT_NEAR(MeasuredSpacing(grid), 0.03, 1e-12);
  EXPECT_TRUE(std::isnan(MeasuredSpacing({Eigen::Vector2d(0.0, 0.0)})));
  // Depth band: reveal 0…0.12 m, glass at 0.2 m, outdoors from 2 m: the band
  // ends half a gap behind the glass; without a gap, at the search limit.
  std::vector<double> depths;
  for (int k = 0; k <= 12; ++k) depths.push_back(0.01 * k);
  for (int k = 0; k < 50; ++k) depths.push_back(0.2);
  std::vector<double> with_outdoors = depths;
  with_outdoors.push_back(2.0);
  EXPECT_NEAR(MeasuredDepthBack(with_outdoors, 0.1, 3.0), 0.25, 1e-12);
  EXPECT_NEAR(MeasuredDepthBack(depths, 0.1, 3.0), 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(MeasuredDepthBack({}, 0.1, 3.0)));
}

}  // namespace
}  // namespace thermo::core
