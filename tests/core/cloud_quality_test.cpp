// ScreenCloud: the unit check from the room's robust extent and the range
// outliers dropped before detection.
#include "thermo/core/cloud_quality.h"

#include <gtest/gtest.h>

#include <random>

namespace thermo::core {
namespace {

// Points on the walls, floor and ceiling of a 5 × 4 × 2.7 m box around the
// origin, in `unit` metres per coordinate unit.
ThermalCloud BoxCloud(double unit, std::size_t n = 20000) {
  ThermalCloud cloud;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p(-2.5f + 5.0f * u(rng), -2.0f + 4.0f * u(rng), -1.2f + 2.7f * u(rng));
    const int face = static_cast<int>(i % 6);
    if (face == 0) p.x() = -2.5f;
    if (face == 1) p.x() = 2.5f;
    if (face == 2) p.y() = -2.0f;
    if (face == 3) p.y() = 2.0f;
    if (face == 4) p.z() = -1.2f;
    if (face == 5) p.z() = 1.5f;
    cloud.points_data.push_back(p / static_cast<float>(unit));
    cloud.temperature_c.push_back(20.0f);
    cloud.reflectance.push_back(0.5f);
  }
  return cloud;
}

TEST(CloudQuality, CleanRoomPassesUnchanged) {
  const ThermalCloud cloud = BoxCloud(1.0);
  ThermalCloud kept;
  CloudQuality quality;
  std::string failure;
  ASSERT_TRUE(ScreenCloud(cloud, &kept, &quality, &failure)) << failure;
  EXPECT_TRUE(quality.checked);
  EXPECT_EQ(quality.units, "m");
  EXPECT_EQ(quality.range_outliers, 0u);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(quality.warnings.empty());
  EXPECT_NEAR(quality.robust_extent[0], 5.0, 0.6);
}

TEST(CloudQuality, MillimetresAndCentimetresAreRefusedNamingTheUnit) {
  for (const auto& [unit, name, word] :
       {std::tuple{0.001, "mm", "millimetres"}, std::tuple{0.01, "cm", "centimetres"}}) {
    ThermalCloud kept;
    CloudQuality quality;
    std::string failure;
    EXPECT_FALSE(ScreenCloud(BoxCloud(unit), &kept, &quality, &failure));
    EXPECT_EQ(quality.units, name);
    EXPECT_NE(failure.find(word), std::string::npos) << failure;
    EXPECT_NE(failure.find("5.0 x 4.0 x 2.7 m"), std::string::npos) << failure;
  }
}

TEST(CloudQuality, PointsPushedFarOutwardAreDropped) {
  ThermalCloud cloud = BoxCloud(1.0);
  std::size_t pushed = 0;
  for (std::size_t i = 0; i < cloud.size(); i += 50, ++pushed) cloud.points_data[i] *= 100.0f;
  // A facade 12 m outside the room stays.
  for (int i = 0; i < 200; ++i) {
    cloud.points_data.emplace_back(-14.5f, -2.0f + 0.02f * static_cast<float>(i), 0.0f);
    cloud.temperature_c.push_back(5.0f);
    cloud.reflectance.push_back(0.5f);
  }
  ThermalCloud kept;
  CloudQuality quality;
  std::string failure;
  ASSERT_TRUE(ScreenCloud(cloud, &kept, &quality, &failure)) << failure;
  EXPECT_EQ(quality.range_outliers, pushed);
  EXPECT_EQ(kept.size(), cloud.size() - pushed);
  EXPECT_EQ(quality.warnings.size(), 1u);
}

}  // namespace
}  // namespace thermo::core
