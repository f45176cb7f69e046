// Window rectangles on a known wall: the paper's extreme extents, the robust
// quantile extents snapped to the wall, merging pieces, dropping implausible
// clusters, corner order and the finite-temperature subsample.
#include "thermo/core/window_rect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "axis_room_walls.h"

namespace thermo::core {
namespace {

struct Fixture {
  ThermalCloud cloud;
  WallFilterResult wall_points;
  std::vector<std::uint32_t> Add(double y0, double y1, double z0, double z1, float t,
                                 double step = 0.01) {
    std::vector<std::uint32_t> added;
    for (double y = y0; y <= y1 + 1e-9; y += step)
      for (double z = z0; z <= z1 + 1e-9; z += step) {
        cloud.points_data.emplace_back(3.0f, static_cast<float>(y), static_cast<float>(z));
        cloud.temperature_c.push_back(t);
        cloud.reflectance.push_back(0.5f);
        const auto index = static_cast<std::uint32_t>(cloud.size() - 1);
        wall_points.indices.push_back(index);
        wall_points.wall.push_back(0);
        added.push_back(index);
      }
    return added;
  }
};

TEST(WindowRectTest, PaperAndRobustExtentsAndCornerOrder) {
  Fixture f;
  f.Add(-1.5, 2.0, -1.0, -0.05, 21.0f, 0.02);  // wall below the window
  const auto glass = f.Add(-0.6, 0.6, 0.0, 1.2, 15.0f);
  ClusteringResult clusters;
  clusters.ok = true;
  clusters.clusters = {glass};
  for (const Variant variant : {Variant::kPaper, Variant::kRobust}) {
    WindowRectOptions options;
    options.variant = variant;
    const WindowRectResult result =
        FitWindowRectangles(f.cloud, clusters, testing::AxisRoomWalls(), f.wall_points, options);
    ASSERT_EQ(result.windows.size(), 1u);
    const DetectedWindow& w = result.windows[0];
    EXPECT_EQ(w.wall, 0);
    EXPECT_EQ(w.cluster_points, glass.size());
    const double tol = variant == Variant::kPaper ? 1e-5 : 0.01;
    const Eigen::Vector3d expected[4] = {
        {3, 0.6, 0.0}, {3, -0.6, 0.0}, {3, -0.6, 1.2}, {3, 0.6, 1.2}};
    for (int c = 0; c < 4; ++c) EXPECT_LT((w.corners_data[c] - expected[c]).norm(), tol) << c;
    ASSERT_EQ(w.sample_points.size(), 64u);
    for (const float t : w.sample_temperature_c) EXPECT_FLOAT_EQ(t, 15.0f);
  }
}

TEST(WindowRectTest, RobustMergesPiecesAndDropsImplausibleClusters) {
  Fixture f;
  const auto left = f.Add(-0.6, -0.03, 0.0, 1.2, 15.0f);
  const auto right = f.Add(0.03, 0.6, 0.0, 1.2, 15.0f);  // 6 cm gap: a mullion
  const auto tiny = f.Add(1.5, 1.6, 0.5, 0.6, 14.0f);    // 10 cm × 10 cm
  ClusteringResult clusters;
  clusters.ok = true;
  clusters.clusters = {left, right, tiny};
  WindowRectOptions options;
  const WindowRectResult result =
      FitWindowRectangles(f.cloud, clusters, testing::AxisRoomWalls(), f.wall_points, options);
  EXPECT_EQ(result.merged, 1u);
  EXPECT_EQ(result.dropped, 1u);
  ASSERT_EQ(result.windows.size(), 1u);
  const DetectedWindow& w = result.windows[0];
  EXPECT_EQ(w.cluster_points, left.size() + right.size());
  EXPECT_NEAR(w.corners_data[0].y(), 0.6, 0.015);
  EXPECT_NEAR(w.corners_data[1].y(), -0.6, 0.015);
  // A cluster 0.6 m in front of the wall is not on it.
  Fixture g;
  std::vector<std::uint32_t> floating;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) {
      g.cloud.points_data.emplace_back(2.4f, 0.01f * i, 0.01f * j);
      g.cloud.temperature_c.push_back(15.0f);
      g.cloud.reflectance.push_back(0.5f);
      floating.push_back(static_cast<std::uint32_t>(g.cloud.size() - 1));
    }
  clusters.clusters = {floating};
  EXPECT_TRUE(
      FitWindowRectangles(g.cloud, clusters, testing::AxisRoomWalls(), g.wall_points, options)
          .windows.empty());
}

TEST(WindowRectTest, CoreContrastIgnoresColdAirBelowAnOpenWindowButKeepsDamagedGlass) {
  // Open window: the opening at 6 °C, the wall below it cooled to 19.5 °C by
  // falling air (still a candidate, 1.5 K below the 21 °C wall).
  Fixture f;
  f.Add(-1.5, 2.0, 1.4, 2.0, 21.0f, 0.02);
  auto cluster = f.Add(-0.6, 0.6, 0.0, 1.2, 6.0f);
  const auto plume = f.Add(-0.6, 0.6, -0.6, -0.01, 19.5f);
  cluster.insert(cluster.end(), plume.begin(), plume.end());
  ClusteringResult clusters;
  clusters.ok = true;
  clusters.clusters = {cluster};
  WindowRectOptions options;
  WindowRectResult result =
      FitWindowRectangles(f.cloud, clusters, testing::AxisRoomWalls(), f.wall_points, options);
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_NEAR(result.windows[0].corners_data[0].z(), 0.0, 0.03);
  EXPECT_NEAR(result.windows[0].corners_data[2].z(), 1.2, 0.03);
  options.core_fraction = 0.0;  // without the core the plume stretches it down
  result = FitWindowRectangles(f.cloud, clusters, testing::AxisRoomWalls(), f.wall_points, options);
  EXPECT_LT(result.windows[0].corners_data[0].z(), -0.5);

  // Damaged window: glass at 14 °C with colder (8 °C) leaks along the top.
  Fixture g;
  g.Add(-1.5, 2.0, 1.4, 2.0, 21.0f, 0.02);
  auto glass = g.Add(-0.6, 0.6, 0.0, 1.05, 14.0f);
  const auto leak = g.Add(-0.6, 0.6, 1.06, 1.2, 8.0f);
  glass.insert(glass.end(), leak.begin(), leak.end());
  clusters.clusters = {glass};
  result = FitWindowRectangles(g.cloud, clusters, testing::AxisRoomWalls(), g.wall_points,
                               WindowRectOptions());
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_NEAR(result.windows[0].corners_data[0].z(), 0.0, 0.03);
  EXPECT_NEAR(result.windows[0].corners_data[2].z(), 1.2, 0.03);
}

TEST(WindowRectTest, ANarrowWindowWithAHoleIsKeptASmallerColdPatchIsDropped) {
  // A 0.3 m wide window (y 0..0.3, z 0.2..1.2) in a seen wall, its hole given
  // as ray crossings; beside it a 0.15 m cold patch (below MinWindowSize) and
  // a 0.25 m one (lower than half the room's window with a hole), both
  // without a hole, and a 0.6 × 1.1 m cold region without a hole (a window the
  // hole map missed: as large as the room's window with a hole).
  Fixture f;
  const auto in = [](double y, double z, double y0, double y1, double z0, double z1) {
    return y > y0 - 1e-9 && y < y1 + 1e-9 && z > z0 - 1e-9 && z < z1 + 1e-9;
  };
  std::vector<std::uint32_t> glass, patch, patch2, missed;
  std::vector<WallCrossing> crossings;
  for (double y = -1.5; y <= 2.0 + 1e-9; y += 0.01) {
    for (double z = -1.0; z <= 1.5 + 1e-9; z += 0.01) {
      const bool window = in(y, z, 0.0, 0.3, 0.2, 1.2);
      const bool cold = in(y, z, 1.0, 1.15, 0.5, 0.65);
      const bool cold2 = in(y, z, 1.4, 1.65, 0.2, 0.45);
      const bool big = in(y, z, -1.2, -0.6, 0.1, 1.2);
      const bool any = window || cold || cold2 || big;
      const auto added = f.Add(y, y, z, z, window || big ? 15.0f : any ? 17.0f : 21.0f);
      if (window) glass.push_back(added[0]);
      if (cold) patch.push_back(added[0]);
      if (cold2) patch2.push_back(added[0]);
      if (big) missed.push_back(added[0]);
      if (window) crossings.push_back({0, -y, z, added[0]});
    }
  }
  ClusteringResult clusters;
  clusters.ok = true;
  clusters.clusters = {glass, patch, patch2, missed};
  const WindowRectOptions options;
  EXPECT_NEAR(MinWindowSize(options.opening), 0.2, 1e-12);
  const WindowRectResult result = FitWindowRectangles(f.cloud, clusters, testing::AxisRoomWalls(),
                                                      f.wall_points, options, crossings);
  EXPECT_EQ(result.openings, 1u);
  EXPECT_EQ(result.dropped, 2u);  // the patches
  ASSERT_EQ(result.windows.size(), 2u);
  EXPECT_NEAR(result.windows[0].corners_data[0].y(), 0.3, 0.02);
  EXPECT_NEAR(result.windows[0].corners_data[1].y(), 0.0, 0.02);
  EXPECT_NEAR(result.windows[1].corners_data[0].y(), -0.6, 0.03);  // the missed window
}

TEST(WindowRectTest, SamplesSkipNanTemperatures) {
  Fixture f;
  auto glass = f.Add(-0.6, 0.6, 0.0, 1.2, 15.0f);
  for (std::size_t j = 0; j < glass.size(); j += 2)
    f.cloud.temperature_c[glass[j]] = std::numeric_limits<float>::quiet_NaN();
  ClusteringResult clusters;
  clusters.ok = true;
  clusters.clusters = {glass};
  WindowRectOptions options;
  options.samples_per_window = 100;
  const WindowRectResult result =
      FitWindowRectangles(f.cloud, clusters, testing::AxisRoomWalls(), f.wall_points, options);
  ASSERT_EQ(result.windows.size(), 1u);
  ASSERT_EQ(result.windows[0].sample_temperature_c.size(), 100u);
  for (const float t : result.windows[0].sample_temperature_c) EXPECT_TRUE(std::isfinite(t));
}

}  // namespace
}  // namespace thermo::core
