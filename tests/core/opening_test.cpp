// Openings from ray crossings: a box room scanned by exact rays with one hole
// in a wall. Oracle: every ray that leaves through the hole must cross the
// wall plane at its analytic point, no other ray may cross, and the opening's
// extents are the hole's; window rectangles snap to the hole, not to the
// (larger) cold region.
#include "thermo/core/opening.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "axis_room_walls.h"  // the box room; its floor is z = −1.2, its ceiling z = 1.6
#include "thermo/core/threshold.h"
#include "thermo/core/window_rect.h"

namespace thermo::core {
namespace {

constexpr double kHoleY0 = -0.6, kHoleY1 = 0.6, kHoleZ0 = 0.0, kHoleZ1 = 1.2;

struct Scan {
  ThermalCloud cloud;
  std::vector<Eigen::Vector3d> expected_crossing;  // per point; NaN when it did not cross
};

// The ray parameter where o + t·d leaves the box room −2 ≤ x ≤ 3,
// −1.5 ≤ y ≤ 2.5, −1.2 ≤ z ≤ 1.6 (o inside).
double BoxRoomT(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = 1e9;
  const double planes[6][2] = {{0, 3.0}, {0, -2.0}, {1, 2.5}, {1, -1.5}, {2, -1.2}, {2, 1.6}};
  for (const auto& plane : planes) {
    const int axis = static_cast<int>(plane[0]);
    if (std::abs(d(axis)) < 1e-12) continue;
    const double ti = (plane[1] - o(axis)) / d(axis);
    if (ti > 0 && ti < t) t = ti;
  }
  return t;
}

// Rays from origin o over a 0.4° grid towards +x; a ray through the hole in
// the x = 3 wall returns from x = beyond_x (9: the facade; 3.05: recessed
// glass at glass_c), others from the box at 21 °C.
void AddScan(const Eigen::Vector3d& o, std::uint16_t station, Scan* scan, double beyond_x = 9.0,
             float glass_c = 2.0f) {
  const double step = 0.4 * 3.14159265358979 / 180.0;
  for (double az = -1.2; az <= 1.2; az += step) {
    for (double el = -1.0; el <= 1.0; el += step) {
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      const double t = BoxRoomT(o, d);
      Eigen::Vector3d p = o + t * d;
      Eigen::Vector3d crossing = Eigen::Vector3d::Constant(std::nan(""));
      const bool through = std::abs(p.x() - 3.0) < 1e-9 && p.y() > kHoleY0 && p.y() < kHoleY1 &&
                           p.z() > kHoleZ0 && p.z() < kHoleZ1;
      if (through) {
        crossing = p;
        p = o + ((beyond_x - o.x()) / d.x()) * d;
      }
      scan->cloud.points_data.push_back(p.cast<float>());
      scan->cloud.temperature_c.push_back(through ? glass_c : 21.0f);
      scan->cloud.reflectance.push_back(0.5f);
      scan->cloud.station.push_back(station);
      scan->expected_crossing.push_back(crossing);
    }
  }
}

TEST(OpeningTest, CrossingsMatchTheAnalyticRaysForEveryStation) {
  Scan scan;
  scan.cloud.station_origins_data = {Eigen::Vector3f::Zero(), Eigen::Vector3f(1.0f, 0.5f, 0.2f)};
  AddScan(Eigen::Vector3d::Zero(), 0, &scan);
  AddScan(Eigen::Vector3d(1.0, 0.5, 0.2), 1, &scan);
  ASSERT_TRUE(scan.cloud.IsConsistent());
  const WallResult walls = testing::AxisRoomWalls();
  const std::vector<WallCrossing> crossings =
      ComputeWallCrossings(scan.cloud, walls, OpeningOptions{});
  std::size_t expected = 0;
  for (const auto& c : scan.expected_crossing) expected += std::isfinite(c.x()) ? 1 : 0;
  ASSERT_GT(expected, 1000u);
  ASSERT_EQ(crossings.size(), expected);
  for (const WallCrossing& c : crossings) {
    const Eigen::Vector3d& truth = scan.expected_crossing[c.point];
    ASSERT_TRUE(std::isfinite(truth.x())) << c.point;
    EXPECT_EQ(c.wall, 0);
    EXPECT_NEAR(c.u, WallU(walls.walls[0], truth.cast<float>()), 1e-4);
    EXPECT_NEAR(c.z, truth.z(), 1e-4);
  }
  // Without station origins every ray is taken from the origin: the second
  // station's rays then cross elsewhere, so the check above is not vacuous.
  ThermalCloud no_stations = scan.cloud;
  no_stations.station.clear();
  const auto wrong = ComputeWallCrossings(no_stations, walls, OpeningOptions{});
  std::size_t off = 0;
  for (const WallCrossing& c : wrong)
    if (std::abs(c.z - scan.expected_crossing[c.point].z()) > 0.05) ++off;
  EXPECT_GT(off, 100u);

  const std::vector<Opening> openings = FindOpenings(crossings, OpeningOptions{});
  ASSERT_EQ(openings.size(), 1u);
  // u = −y on this wall.
  EXPECT_NEAR(openings[0].u0, -kHoleY1, 0.03);
  EXPECT_NEAR(openings[0].u1, -kHoleY0, 0.03);
  EXPECT_NEAR(openings[0].z0, kHoleZ0, 0.03);
  EXPECT_NEAR(openings[0].z1, kHoleZ1, 0.03);
  EXPECT_EQ(openings[0].crossings, crossings.size());
}

TEST(OpeningTest, TwoSeparateHolesAreTwoOpeningsAndNoiseIsDropped) {
  std::vector<WallCrossing> crossings;
  const auto fill = [&crossings](double u0, double u1, double z0, double z1, double step) {
    for (double u = u0; u <= u1 + 1e-9; u += step)
      for (double z = z0; z <= z1 + 1e-9; z += step) crossings.push_back({1, u, z, 0});
  };
  fill(0.0, 1.0, 0.0, 1.0, 0.02);
  fill(1.5, 2.0, 0.2, 0.9, 0.02);
  fill(4.0, 4.04, 0.0, 0.04, 0.02);  // 9 stray crossings
  const std::vector<Opening> openings = FindOpenings(crossings, OpeningOptions{});
  ASSERT_EQ(openings.size(), 2u);
  EXPECT_EQ(openings[0].wall, 1);
  EXPECT_NEAR(openings[0].u0, 0.0, 0.01);
  EXPECT_NEAR(openings[0].u1, 1.0, 0.01);
  EXPECT_NEAR(openings[1].u0, 1.5, 0.01);
  EXPECT_NEAR(openings[1].z1, 0.9, 0.01);
}

// The hole of the x = 3 wall with a vertical strip |y| < 0.1 that rays do not
// pass: the wall itself (two windows 0.2 m apart) or, when sash_x < 3, an
// object in front of the wall at x = sash_x hiding it (an open sash); with
// sash_x NaN no ray aimed at the strip returns at all.
ThermalCloud SplitHoleScan(double sash_x) {
  ThermalCloud cloud;
  const double step = 0.4 * 3.14159265358979 / 180.0;
  for (double az = -1.2; az <= 1.2; az += step) {
    for (double el = -1.0; el <= 1.0; el += step) {
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      const double t = BoxRoomT(Eigen::Vector3d::Zero(), d);
      Eigen::Vector3d p = t * d;
      const bool hole = std::abs(p.x() - 3.0) < 1e-9 && p.y() > kHoleY0 && p.y() < kHoleY1 &&
                        p.z() > kHoleZ0 && p.z() < kHoleZ1;
      if (hole && std::abs(p.y()) >= 0.1) p = (9.0 / d.x()) * d;  // through
      if (hole && std::abs(p.y()) < 0.1) {
        if (!std::isfinite(sash_x)) continue;  // nothing returns from the strip
        p = (sash_x / d.x()) * d;              // wall or sash
      }
      cloud.points_data.push_back(p.cast<float>());
      cloud.temperature_c.push_back(21.0f);
      cloud.reflectance.push_back(0.5f);
    }
  }
  return cloud;
}

TEST(OpeningTest, AGapHiddenByASashIsBridgedAWallStripIsNot) {
  const WallResult walls = testing::AxisRoomWalls();
  for (const double sash_x : {3.0, 2.6}) {
    const ThermalCloud cloud = SplitHoleScan(sash_x);
    const std::vector<Opening> parts =
        FindOpenings(ComputeWallCrossings(cloud, walls, OpeningOptions{}), OpeningOptions{});
    ASSERT_EQ(parts.size(), 2u) << sash_x;  // the strip splits the hole either way
    const std::vector<Opening> bridged = BridgeOccludedGaps(cloud, walls, parts, OpeningOptions{});
    if (sash_x == 3.0) {
      EXPECT_EQ(bridged.size(), 2u);  // wall between: two windows
      continue;
    }
    ASSERT_EQ(bridged.size(), 1u);  // sash in front: one window, the whole hole
    EXPECT_NEAR(bridged[0].u0, -kHoleY1, 0.03);
    EXPECT_NEAR(bridged[0].u1, -kHoleY0, 0.03);
    EXPECT_NEAR(bridged[0].z0, kHoleZ0, 0.03);
    EXPECT_NEAR(bridged[0].z1, kHoleZ1, 0.03);
    EXPECT_EQ(bridged[0].crossings, parts[0].crossings + parts[1].crossings);
    OpeningOptions off;
    off.bridge_gaps = false;
    EXPECT_EQ(BridgeOccludedGaps(cloud, walls, parts, off).size(), 2u);
  }
}

// The wall filter's points of the x = 3 wall (the band reaches 0.35 m beyond it).
WallFilterResult WallZeroPoints(const ThermalCloud& cloud) {
  WallFilterResult wall_points;
  wall_points.inside_distance_m = 0.03;
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const float x = cloud.points_data[i].x();
    if (x > 2.97f && x < 3.35f) {
      wall_points.indices.push_back(i);
      wall_points.wall.push_back(0);
    }
  }
  return wall_points;
}

TEST(OpeningTest, AGapNothingReturnedFromIsBridged) {
  const WallResult walls = testing::AxisRoomWalls();
  OpeningOptions off;
  off.bridge_void_gaps = false;
  for (const double strip_x : {std::nan(""), 3.0}) {  // nothing returns / the wall
    const ThermalCloud cloud = SplitHoleScan(strip_x);
    std::vector<Opening> parts =
        FindOpenings(ComputeWallCrossings(cloud, walls, OpeningOptions{}), OpeningOptions{});
    ASSERT_EQ(parts.size(), 2u);
    // The gap strictly inside the strip |y| < 0.1 (u = −y), so that no ray
    // through the hole's edge is counted in it: no ray aimed at it returned.
    parts[0].u1 = -0.09;
    parts[1].u0 = 0.09;
    const std::vector<Opening> bridged = BridgeOccludedGaps(cloud, walls, parts, OpeningOptions{});
    EXPECT_EQ(BridgeOccludedGaps(cloud, walls, parts, off).size(), 2u);
    if (!std::isfinite(strip_x)) {
      ASSERT_EQ(bridged.size(), 1u);
      EXPECT_NEAR(bridged[0].u0, -kHoleY1, 0.03);
      EXPECT_NEAR(bridged[0].u1, -kHoleY0, 0.03);
    } else {
      EXPECT_EQ(bridged.size(), 2u);  // the wall strip returned: two windows
    }
  }
}

// A (y, z) rectangle of the x = 3 wall.
struct WallRect {
  double y0, y1, z0, z1;
  bool Contains(const Eigen::Vector3d& p) const {
    return std::abs(p.x() - 3.0) < 1e-9 && p.y() > y0 && p.y() < y1 && p.z() > z0 && p.z() < z1;
  }
};

// The box room scanned from the origin with holes in the x = 3 wall; the rays
// aimed at `hidden` end on an object at x = occluder_x instead.
ThermalCloud HolesScan(const std::vector<WallRect>& holes, const WallRect& hidden,
                       double occluder_x) {
  ThermalCloud cloud;
  cloud.station_origins_data = {Eigen::Vector3f::Zero()};
  const double step = 0.4 * 3.14159265358979 / 180.0;
  for (double az = -1.2; az <= 1.2; az += step) {
    for (double el = -1.0; el <= 1.0; el += step) {
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      Eigen::Vector3d p = BoxRoomT(Eigen::Vector3d::Zero(), d) * d;
      const bool hole = std::any_of(holes.begin(), holes.end(),
                                    [&p](const WallRect& h) { return h.Contains(p); });
      if (hidden.Contains(p))
        p = (occluder_x / d.x()) * d;
      else if (hole)
        p = (9.0 / d.x()) * d;
      cloud.points_data.push_back(p.cast<float>());
      cloud.temperature_c.push_back(21.0f);
      cloud.reflectance.push_back(0.5f);
      cloud.station.push_back(0);
    }
  }
  return cloud;
}

TEST(OpeningTest, TwoWindowsBehindOneObjectAreNotBridged) {
  // Two windows 0.35 m apart with their own sill and head; a box at x = 2.6
  // hides the wall between them from the floor up to above both: every ray
  // aimed at the gap ends in front of the wall, as behind a sash.
  const WallResult walls = testing::AxisRoomWalls();
  const std::vector<WallRect> windows = {{0.175, 0.8, 0.0, 1.2}, {-0.8, -0.175, 0.3, 1.0}};
  const ThermalCloud cloud = HolesScan(windows, {-0.175, 0.175, -1.3, 1.3}, 2.6);
  const std::vector<Opening> parts =
      FindOpenings(ComputeWallCrossings(cloud, walls, OpeningOptions{}), OpeningOptions{});
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[1].u0 - parts[0].u1, 0.35, 0.03);
  EXPECT_EQ(BridgeOccludedGaps(cloud, walls, parts, OpeningOptions{}).size(), 2u);
  // The same heights on both sides: one window behind a sash, bridged.
  const ThermalCloud same = HolesScan({{0.175, 0.8, 0.0, 1.2}, {-0.8, -0.175, 0.0, 1.2}},
                                      {-0.175, 0.175, -1.3, 1.3}, 2.6);
  const std::vector<Opening> same_parts =
      FindOpenings(ComputeWallCrossings(same, walls, OpeningOptions{}), OpeningOptions{});
  ASSERT_EQ(same_parts.size(), 2u);
  EXPECT_EQ(BridgeOccludedGaps(same, walls, same_parts, OpeningOptions{}).size(), 1u);
}

TEST(OpeningTest, AGapWiderThanBothPartsIsNotBridged) {
  // Two 0.3 m windows with equal heights 0.5 m apart behind one object.
  const WallResult walls = testing::AxisRoomWalls();
  const ThermalCloud cloud =
      HolesScan({{0.25, 0.55, 0.0, 1.2}, {-0.55, -0.25, 0.0, 1.2}}, {-0.25, 0.25, -1.3, 1.3}, 2.6);
  const std::vector<Opening> parts =
      FindOpenings(ComputeWallCrossings(cloud, walls, OpeningOptions{}), OpeningOptions{});
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(BridgeOccludedGaps(cloud, walls, parts, OpeningOptions{}).size(), 2u);
}

TEST(OpeningTest, ATallWindowIsFilledToItsTrueHeight) {
  // A 2.4 m wide, 2.2 m tall window (y −1.2..1.2, z −0.8..1.4) whose lower
  // 1.6 m an object at x = 2 hides; the wall below the window is seen again.
  const WallResult walls = testing::AxisRoomWalls();
  const ThermalCloud cloud = HolesScan({{-1.2, 1.2, -0.8, 1.4}}, {-1.3, 1.3, -0.8, 0.8}, 2.0);
  const WallFilterResult wall_points = WallZeroPoints(cloud);
  const std::vector<WallCrossing> crossings = ComputeWallCrossings(cloud, walls, OpeningOptions{});
  const std::vector<Opening> seen = FindOpenings(crossings, OpeningOptions{});
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_NEAR(seen[0].z0, 0.8, 0.03);
  const std::vector<Opening> filled = FillShadowedOpenings(
      cloud, walls, wall_points.indices, wall_points.wall, crossings, seen, OpeningOptions{});
  ASSERT_EQ(filled.size(), 1u);
  EXPECT_NEAR(filled[0].z0, -0.8, 0.06);  // the true sill, not 1.2 m below the head
  EXPECT_NEAR(filled[0].z1, seen[0].z1, 1e-9);
  EXPECT_NEAR(filled[0].u0, seen[0].u0, 1e-9);
  EXPECT_NEAR(filled[0].u1, seen[0].u1, 1e-9);
}

// The 1.2 × 1.2 m hole of the x = 3 wall (z 0..1.2) scanned from the origin:
//  - kOccluder: an object at x = 2 hides the wall's region |y| < 0.9,
//    −0.8 < z < 0.5, so only the hole's upper part z > 0.5 is crossed;
//  - kWall: the hole is only z 0.5..1.2 and the wall below it is seen;
//  - kMinimumRange: the hole is z 0.5..1.2 and nothing nearer than 3.4 m
//    returns (the wall below the hole lies within that range).
enum class ShadowCase { kOccluder, kWall, kMinimumRange };
ThermalCloud ShadowScan(ShadowCase which) {
  ThermalCloud cloud;
  cloud.station_origins_data = {Eigen::Vector3f::Zero()};
  const double hole_z0 = which == ShadowCase::kOccluder ? 0.0 : 0.5;
  const double step = 0.4 * 3.14159265358979 / 180.0;
  for (double az = -1.2; az <= 1.2; az += step) {
    for (double el = -1.0; el <= 1.0; el += step) {
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      Eigen::Vector3d p = BoxRoomT(Eigen::Vector3d::Zero(), d) * d;
      const bool on_wall = std::abs(p.x() - 3.0) < 1e-9;
      const bool hidden = which == ShadowCase::kOccluder && on_wall && std::abs(p.y()) < 0.9 &&
                          p.z() > -0.8 && p.z() < 0.5;
      const bool hole = on_wall && std::abs(p.y()) < 0.6 && p.z() > hole_z0 && p.z() < 1.2;
      if (hidden)
        p = (2.0 / d.x()) * d;
      else if (hole)
        p = (9.0 / d.x()) * d;
      if (which == ShadowCase::kMinimumRange && p.norm() < 3.4) continue;
      cloud.points_data.push_back(p.cast<float>());
      cloud.temperature_c.push_back(21.0f);
      cloud.reflectance.push_back(0.5f);
      cloud.station.push_back(0);
    }
  }
  return cloud;
}

TEST(OpeningTest, AnOpeningIsExtendedIntoAnObjectsShadowOnly) {
  const WallResult walls = testing::AxisRoomWalls();
  const OpeningOptions options;
  for (const ShadowCase which :
       {ShadowCase::kOccluder, ShadowCase::kWall, ShadowCase::kMinimumRange}) {
    const ThermalCloud cloud = ShadowScan(which);
    ASSERT_TRUE(cloud.IsConsistent());
    const WallFilterResult wall_points = WallZeroPoints(cloud);
    const std::vector<WallCrossing> crossings = ComputeWallCrossings(cloud, walls, options);
    const std::vector<Opening> seen = FindOpenings(crossings, options);
    ASSERT_EQ(seen.size(), 1u);
    EXPECT_NEAR(seen[0].z0, 0.5, 0.03);  // every case sees only z 0.5..1.2
    const std::vector<Opening> filled = FillShadowedOpenings(
        cloud, walls, wall_points.indices, wall_points.wall, crossings, seen, options);
    ASSERT_EQ(filled.size(), 1u);
    EXPECT_NEAR(filled[0].u0, seen[0].u0, 1e-9);  // the shadow is wider than the hole
    EXPECT_NEAR(filled[0].u1, seen[0].u1, 1e-9);
    EXPECT_NEAR(filled[0].z1, seen[0].z1, 1e-9);
    if (which == ShadowCase::kOccluder) {
      // Down into the shadow until as tall as the seen part is wide (1.2 m):
      // the hole's true sill z = 0, though the shadow goes on to z = −0.8.
      EXPECT_NEAR(filled[0].z0, 0.0, 0.06);
      OpeningOptions off = options;
      off.fill_shadows = false;
      EXPECT_NEAR(FillShadowedOpenings(cloud, walls, wall_points.indices, wall_points.wall,
                                       crossings, seen, off)[0]
                      .z0,
                  seen[0].z0, 1e-9);
    } else {
      // Seen wall, or void explained by the minimum range: the hole ends there.
      EXPECT_NEAR(filled[0].z0, seen[0].z0, 1e-9) << static_cast<int>(which);
    }
  }
}

TEST(OpeningTest, SeasonIsVotedByTheOpeningsNotByTheLargerTail) {
  for (const float glass_c : {17.0f, 25.0f, 21.0f}) {
    Scan scan;
    scan.cloud.station_origins_data = {Eigen::Vector3f::Zero()};
    AddScan(Eigen::Vector3d::Zero(), 0, &scan, 3.05, glass_c);  // recessed glass
    const WallFilterResult wall_points = WallZeroPoints(scan.cloud);
    // A warm wall region beside the window (the air above a heater), larger
    // than the window.
    for (const std::uint32_t i : wall_points.indices) {
      const Eigen::Vector3f& p = scan.cloud.points_data[i];
      if (p.y() > 0.9f && p.y() < 2.4f && p.z() > -1.1f && p.z() < 1.5f)
        scan.cloud.temperature_c[i] = 30.0f;
    }
    const WallResult walls = testing::AxisRoomWalls();
    if (glass_c == 17.0f) {
      // The tail count takes the warm region for the windows' side.
      const ThresholdResult tails = ThresholdTemperatures(
          scan.cloud.temperature_c, wall_points.indices, wall_points.wall, ThresholdOptions{});
      ASSERT_TRUE(tails.ok);
      EXPECT_EQ(tails.season, Season::kCooling);
    }
    OpeningOptions options;
    options.beyond_m = 0.03;
    const std::vector<Opening> openings =
        FindOpenings(ComputeWallCrossings(scan.cloud, walls, options), options);
    ASSERT_EQ(openings.size(), 1u);
    const SeasonVote vote =
        SeasonFromOpenings(scan.cloud, walls, wall_points.indices, wall_points.wall, openings);
    if (glass_c == 17.0f) {
      EXPECT_EQ(vote.season, Season::kHeating);
      EXPECT_EQ(vote.heating, 1);
    } else if (glass_c == 25.0f) {
      EXPECT_EQ(vote.season, Season::kCooling);
      EXPECT_EQ(vote.cooling, 1);
    } else {
      EXPECT_EQ(vote.season, Season::kAuto);  // no contrast: no vote
      EXPECT_EQ(vote.heating + vote.cooling, 0);
    }
    EXPECT_EQ(
        SeasonFromOpenings(scan.cloud, walls, wall_points.indices, wall_points.wall, {}).season,
        Season::kAuto);
  }
}

// The clustering stage's successful result with these clusters.
ClusteringResult Clusters(std::vector<std::vector<std::uint32_t>> clusters) {
  ClusteringResult result;
  result.ok = true;
  result.clusters = std::move(clusters);
  return result;
}

TEST(OpeningTest, RectangleSnapsToTheHoleNotToTheColdAir) {
  Scan scan;
  scan.cloud.station_origins_data = {Eigen::Vector3f::Zero()};
  AddScan(Eigen::Vector3d::Zero(), 0, &scan);
  const WallResult walls = testing::AxisRoomWalls();
  // Wall points: on the x = 3 plane; the cold cluster is the wall around and
  // below the hole (falling cold air) plus the far points seen through it.
  WallFilterResult wall_points;
  wall_points.inside_distance_m = 0.03;
  std::vector<std::uint32_t> cold;
  for (std::uint32_t i = 0; i < scan.cloud.size(); ++i) {
    const Eigen::Vector3f& p = scan.cloud.points_data[i];
    if (std::abs(p.x() - 3.0f) < 1e-4f) {
      wall_points.indices.push_back(i);
      wall_points.wall.push_back(0);
      if (p.y() > -1.0f && p.y() < 1.0f && p.z() > -0.6f && p.z() < 1.3f) {
        scan.cloud.temperature_c[i] = 12.0f;
        cold.push_back(i);
      }
    }
  }
  const ClusteringResult clusters = Clusters({cold});
  WindowRectOptions options;
  options.core_fraction = 0.0;
  const WindowRectResult result =
      FitWindowRectangles(scan.cloud, clusters, walls, wall_points, options);
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_EQ(result.snapped, 1u);
  const auto& c = result.windows[0].corners_data;
  EXPECT_NEAR(c[0].y(), kHoleY1, 0.03);  // bottom-left seen from inside: largest y
  EXPECT_NEAR(c[1].y(), kHoleY0, 0.03);
  EXPECT_NEAR(c[0].z(), kHoleZ0, 0.03);
  EXPECT_NEAR(c[2].z(), kHoleZ1, 0.03);
  // Without openings the cold air stretches it.
  options.use_openings = false;
  const WindowRectResult plain =
      FitWindowRectangles(scan.cloud, clusters, walls, wall_points, options);
  ASSERT_EQ(plain.windows.size(), 1u);
  EXPECT_LT(plain.windows[0].corners_data[0].z(), -0.4);
}

TEST(OpeningTest, PiecesTouchingTheOpeningJoinItsWindow) {
  Scan scan;
  AddScan(Eigen::Vector3d::Zero(), 0, &scan);
  scan.cloud.station.clear();  // single station: rays from the origin
  const WallFilterResult wall_points = WallZeroPoints(scan.cloud);
  // A cold strip on the wall just beside the hole (within merge_gap_m) and the
  // cold wall below it: two clusters, one window.
  std::vector<std::uint32_t> below, beside;
  for (const std::uint32_t i : wall_points.indices) {
    const Eigen::Vector3f& p = scan.cloud.points_data[i];
    if (p.y() > -0.7f && p.y() < 0.7f && p.z() > -0.8f && p.z() < 0.5f) below.push_back(i);
    if (p.y() > 0.62f && p.y() < 0.9f && p.z() > 0.6f && p.z() < 1.1f) beside.push_back(i);
  }
  const ClusteringResult clusters = Clusters({below, beside});
  WindowRectOptions options;
  options.merge_gap_m = 0.05;  // the strip is 10 cm above the cluster below: no plain merge
  options.core_fraction = 0.0;
  options.use_openings = false;
  EXPECT_EQ(
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options)
          .windows.size(),
      2u);
  options.use_openings = true;
  const WindowRectResult result =
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options);
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_EQ(result.merged, 1u);
  EXPECT_EQ(result.windows[0].cluster_points, below.size() + beside.size());
  EXPECT_NEAR(result.windows[0].corners_data[2].z(), kHoleZ1, 0.03);
}

TEST(OpeningTest, ColdAirBelowAnUnclaimedOpeningJoinsItsWindow) {
  Scan scan;
  AddScan(Eigen::Vector3d::Zero(), 0, &scan);
  scan.cloud.station.clear();
  const WallFilterResult wall_points = WallZeroPoints(scan.cloud);
  // The cold wall below the hole down to the floor: it touches the opening but
  // covers too little of it to own it.
  std::vector<std::uint32_t> below;
  for (const std::uint32_t i : wall_points.indices) {
    const Eigen::Vector3f& p = scan.cloud.points_data[i];
    if (p.y() > -0.5f && p.y() < 0.7f && p.z() > -1.15f && p.z() < -0.05f) {
      below.push_back(i);
      scan.cloud.temperature_c[i] = 14.0f;
    }
  }
  const ClusteringResult clusters = Clusters({below});
  WindowRectOptions options;
  options.core_fraction = 0.0;
  const WindowRectResult result =
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options);
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_EQ(result.windows[0].cluster_points, below.size());
  EXPECT_NEAR(result.windows[0].corners_data[0].z(), kHoleZ0, 0.03);
  EXPECT_NEAR(result.windows[0].corners_data[2].z(), kHoleZ1, 0.03);
  EXPECT_NEAR(result.windows[0].corners_data[0].y(), kHoleY1, 0.03);
  // Without the rule: the cold air is a second window beside the orphan opening.
  options.claim_touching_openings = false;
  EXPECT_EQ(
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options)
          .windows.size(),
      2u);
}

TEST(OpeningTest, UnclaimedOpeningIsAWindowUnlessAContrastIsRequired) {
  Scan scan;
  AddScan(Eigen::Vector3d::Zero(), 0, &scan, 3.05, 17.5f);  // recessed glass, 3.5 K colder
  scan.cloud.station.clear();
  const WallFilterResult wall_points = WallZeroPoints(scan.cloud);
  const ClusteringResult clusters = Clusters({});  // the threshold found nothing
  WindowRectOptions options;
  WindowRectResult result =
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options);
  EXPECT_EQ(result.openings, 1u);
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_NEAR(result.windows[0].corners_data[0].y(), kHoleY1, 0.03);
  EXPECT_NEAR(result.windows[0].corners_data[2].z(), kHoleZ1, 0.03);
  for (const float t : result.windows[0].sample_temperature_c) EXPECT_FLOAT_EQ(t, 17.5f);
  options.orphan_min_contrast_k = 5.0;
  result =
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options);
  EXPECT_TRUE(result.windows.empty());
  // No temperature on the glass (a window within the scanner's minimum range
  // leaves only rays through it): still a window without a contrast test, with
  // no samples to label; none with one.
  for (float& t : scan.cloud.temperature_c)
    if (t == 17.5f) t = std::numeric_limits<float>::quiet_NaN();
  options.orphan_min_contrast_k = 0.0;
  result =
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options);
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_NEAR(result.windows[0].corners_data[2].z(), kHoleZ1, 0.03);
  EXPECT_TRUE(result.windows[0].sample_temperature_c.empty());
  options.orphan_min_contrast_k = 0.5;
  result =
      FitWindowRectangles(scan.cloud, clusters, testing::AxisRoomWalls(), wall_points, options);
  EXPECT_TRUE(result.windows.empty());
}

TEST(OpeningTest, InvalidOptionsAreRejected) {
  OpeningOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.cell_m = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("cell_m"), std::string::npos);
  options = OpeningOptions{};
  options.shadow_void_fraction = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("shadow_void_fraction"), std::string::npos);
  options = OpeningOptions{};
  options.shadow_void_fraction = -1.0;
  EXPECT_FALSE(options.IsValid(&error));
  WindowRectOptions rect;
  rect.opening.link_cells = 0;
  EXPECT_FALSE(rect.IsValid(&error));
}

}  // namespace
}  // namespace thermo::core
