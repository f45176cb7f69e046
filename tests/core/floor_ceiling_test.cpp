// Floor/ceiling removal by the angle to the vertical axis (not the paper's x
// axis: see floor_ceiling.h) and the floor and ceiling heights.
#include "thermo/core/floor_ceiling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace thermo::core {
namespace {

Eigen::Vector3f Tilted(double degrees_from_vertical, double azimuth_deg) {
  const double t = degrees_from_vertical * 3.14159265358979 / 180.0;
  const double a = azimuth_deg * 3.14159265358979 / 180.0;
  return Eigen::Vector3d(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t))
      .cast<float>();
}

TEST(FloorCeilingTest, TenDegreeConeAroundVerticalIsRemoved) {
  std::vector<Eigen::Vector3f> points, normals;
  const std::vector<double> angles{0.0, 5.0, 9.5, 10.5, 30.0, 90.0, 170.5, 180.0};
  for (const double angle : angles) {
    points.emplace_back(1.0f, 0.0f, 0.0f);
    normals.push_back(Tilted(angle, 40.0));
  }
  // A wall facing y: the paper's literal x-axis test would drop it; we keep it.
  points.emplace_back(0.0f, 2.0f, 0.0f);
  normals.emplace_back(0.0f, -1.0f, 0.0f);
  points.emplace_back(0.0f, 2.0f, 0.0f);
  normals.emplace_back(0.0f, 0.0f, 0.0f);  // unknown normal: kept
  const FloorCeilingResult result = RemoveFloorCeiling(points, normals, FloorCeilingOptions());
  EXPECT_EQ(result.removed, (std::vector<std::uint32_t>{0, 1, 2, 6, 7}));
  EXPECT_EQ(result.kept, (std::vector<std::uint32_t>{3, 4, 5, 8, 9}));
}

TEST(FloorCeilingTest, FloorAndCeilingHeightsIgnoreATableTop) {
  std::vector<Eigen::Vector3f> points, normals;
  for (int i = 0; i < 1000; ++i) {
    const float x = 0.01f * (i % 100), y = 0.01f * (i / 100);
    points.emplace_back(x, y, -1.1f);   // floor
    points.emplace_back(x, y, 1.7f);    // ceiling
    points.emplace_back(x, y, -0.35f);  // table top, more points than the floor
    points.emplace_back(x + 0.5f, y, -0.35f);
    for (int k = 0; k < 4; ++k) normals.emplace_back(0.0f, 0.0f, k == 1 ? -1.0f : 1.0f);
  }
  const FloorCeilingResult result = RemoveFloorCeiling(points, normals, FloorCeilingOptions());
  ASSERT_TRUE(result.has_floor);
  ASSERT_TRUE(result.has_ceiling);
  EXPECT_NEAR(result.floor_z, -1.1, 0.02);
  EXPECT_NEAR(result.ceiling_z, 1.7, 0.02);
  EXPECT_TRUE(result.kept.empty());
}

TEST(FloorCeilingTest, NoHorizontalSurfacesMeansNoSpan) {
  std::vector<Eigen::Vector3f> points(5, Eigen::Vector3f(1, 0, 0));
  std::vector<Eigen::Vector3f> normals(5, Eigen::Vector3f(1, 0, 0));
  const FloorCeilingResult result = RemoveFloorCeiling(points, normals, FloorCeilingOptions());
  EXPECT_FALSE(result.has_floor);
  EXPECT_FALSE(result.has_ceiling);
  EXPECT_EQ(result.kept.size(), 5u);
  FloorCeilingOptions bad;
  bad.max_angle_deg = 60;
  EXPECT_FALSE(bad.IsValid(nullptr));
}

}  // namespace
}  // namespace thermo::core
