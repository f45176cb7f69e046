// Tests of ground truth (scenarios/src/ground_truth.cpp) against analytic
// values: wall lines in the data frame D of a station at a known position,
// turned rooms, corner order and planarity, floor/ceiling heights and the
// JSON round trip.
#include "thermo/scenarios/ground_truth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "thermo/scenarios/scenario.h"

namespace thermo::scenarios {
namespace {

constexpr double kPi = 3.14159265358979323846;

sim::RoomSpec BoxRoom(double room_yaw, double station_yaw) {
  sim::RoomSpec spec;
  spec.name = "gt";
  spec.size = Eigen::Vector3d(6.0, 4.0, 3.0);
  spec.yaw_deg = room_yaw;
  spec.stations.push_back({Eigen::Vector3d(2.0, 1.5, 1.2), station_yaw});
  sim::WindowSpec w;
  w.id = "s";
  w.wall = sim::WallSide::kSouth;
  w.offset = 1.0;
  w.sill = 0.9;
  w.width = 1.5;
  w.height = 1.2;
  spec.windows.push_back(w);
  w.id = "e";
  w.wall = sim::WallSide::kEast;
  w.offset = 0.5;
  spec.windows.push_back(w);
  w.id = "n";
  w.wall = sim::WallSide::kNorth;
  w.offset = 3.0;
  spec.windows.push_back(w);
  w.id = "w";
  w.wall = sim::WallSide::kWest;
  w.offset = 2.0;
  w.width = 1.0;
  spec.windows.push_back(w);
  return spec;
}

TEST(GroundTruthTest, AxisAlignedRoomWallsAreAnalytic) {
  const sim::RoomSpec spec = BoxRoom(0.0, 0.0);
  std::string error;
  ASSERT_TRUE(ValidateRoom(spec, &error)) << error;
  const GroundTruth truth = ComputeGroundTruth(spec);
  // The scanner sits at (2, 1.5, 1.2) in R; n·p = offset with n into the room,
  // so offset = −(distance from the scanner to the wall).
  const double expected_offset[4] = {-1.5, -(6.0 - 2.0), -(4.0 - 1.5), -2.0};
  const Eigen::Vector2d expected_normal[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(truth.walls[i].offset, expected_offset[i], 1e-12) << i;
    EXPECT_NEAR((truth.walls[i].normal_data - expected_normal[i]).norm(), 0.0, 1e-12) << i;
    EXPECT_GT(-truth.walls[i].offset, 0.0);  // the origin is inside the room
  }
  EXPECT_NEAR(truth.floor_z_data, -1.2, 1e-12);
  EXPECT_NEAR(truth.ceiling_z_data, 3.0 - 1.2, 1e-12);
  // South window from inside: left end at the larger x (x = 2.5), in D x − 2.
  const TruthWindow& s = truth.windows[0];
  EXPECT_NEAR((s.corners_data[0] - Eigen::Vector3d(0.5, -1.5, -0.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.corners_data[1] - Eigen::Vector3d(-1.0, -1.5, -0.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.corners_data[2] - Eigen::Vector3d(-1.0, -1.5, 0.9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.corners_data[3] - Eigen::Vector3d(0.5, -1.5, 0.9)).norm(), 0.0, 1e-12);
  ASSERT_EQ(truth.T_data_station.size(), 1u);
  EXPECT_TRUE(truth.T_data_station[0].isApprox(Eigen::Isometry3d::Identity()));
}

TEST(GroundTruthTest, TurnedRoomAndStationRotateWallsByTheDifference) {
  const double room_yaw = 30.0, station_yaw = 10.0;
  const GroundTruth truth = ComputeGroundTruth(BoxRoom(room_yaw, station_yaw));
  const GroundTruth straight = ComputeGroundTruth(BoxRoom(0.0, 0.0));
  const Eigen::Rotation2Dd turn((room_yaw - station_yaw) * kPi / 180.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR((truth.walls[i].normal_data - turn * straight.walls[i].normal_data).norm(), 0.0,
                1e-12);
    EXPECT_NEAR(truth.walls[i].offset, straight.walls[i].offset, 1e-12);  // distances do not change
  }
  for (std::size_t w = 0; w < truth.windows.size(); ++w) {
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d& p = truth.windows[w].corners_data[c];
      const Eigen::Vector3d& q = straight.windows[w].corners_data[c];
      EXPECT_NEAR((p.head<2>() - turn * q.head<2>()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(p.z(), q.z(), 1e-12);
    }
  }
}

TEST(GroundTruthTest, CornersLieOnTheirWallAndRunCounterClockwiseFromInside) {
  const sim::RoomSpec spec = BoxRoom(17.0, -40.0);
  const GroundTruth truth = ComputeGroundTruth(spec);
  for (std::size_t w = 0; w < truth.windows.size(); ++w) {
    const TruthWindow& window = truth.windows[w];
    const TruthWall& wall = truth.walls[window.wall];
    EXPECT_EQ(static_cast<int>(spec.windows[w].wall), window.wall);
    for (const Eigen::Vector3d& c : window.corners_data) {
      EXPECT_NEAR(wall.normal_data.dot(c.head<2>()), wall.offset, 1e-9);
    }
    const Eigen::Vector3d right = window.corners_data[1] - window.corners_data[0];
    const Eigen::Vector3d up = window.corners_data[3] - window.corners_data[0];
    EXPECT_NEAR(right.norm(), spec.windows[w].width, 1e-9);
    EXPECT_NEAR(up.norm(), spec.windows[w].height, 1e-9);
    EXPECT_NEAR(up.normalized().z(), 1.0, 1e-12);
    // Seen from inside, right × up points back into the room.
    const Eigen::Vector3d n = right.cross(up).normalized();
    EXPECT_NEAR((n.head<2>() - wall.normal_data).norm(), 0.0, 1e-9);
    EXPECT_NEAR(window.corners_data[0].z() - truth.floor_z_data, spec.windows[w].sill, 1e-12);
  }
}

TEST(GroundTruthTest, GivenFramesAreUsedAsIs) {
  sim::RoomSpec spec = BoxRoom(5.0, 0.0);
  spec.stations.push_back({Eigen::Vector3d(4.0, 2.5, 1.3), 90.0});
  const std::vector<Eigen::Isometry3d> T_world_station = TrueWorldStationPoses(spec);
  ASSERT_EQ(T_world_station.size(), 2u);
  EXPECT_NEAR((T_world_station[1].translation() -
               Eigen::AngleAxisd(5.0 * kPi / 180, Eigen::Vector3d::UnitZ()) *
                   Eigen::Vector3d(4.0, 2.5, 1.3))
                  .norm(),
              0.0, 1e-12);
  const Eigen::Isometry3d T_data_world = T_world_station[0].inverse();
  std::vector<Eigen::Isometry3d> T_data_station = {T_data_world * T_world_station[0],
                                                   T_data_world * T_world_station[1]};
  const GroundTruth a = ComputeGroundTruth(spec, T_data_world, T_data_station);
  const GroundTruth b = ComputeGroundTruth(spec);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.walls[i].offset, b.walls[i].offset, 1e-12);
  EXPECT_TRUE(a.T_data_station[1].isApprox(b.T_data_station[1]));
  // Station 1 seen from D: its origin lies at its room position relative to station 0.
  EXPECT_NEAR(a.T_data_station[1].translation().z(), 0.1, 1e-12);
}

TEST(GroundTruthTest, JsonRoundTrip) {
  sim::RoomSpec spec = BoxRoom(12.5, 3.0);
  spec.windows[1].state = sim::WindowState::kDamaged;
  spec.windows[1].leak_severity = 0.4;
  spec.windows[1].leak_edges = {sim::LeakEdge::kTop, sim::LeakEdge::kRight};
  spec.windows[2].state = sim::WindowState::kTilted;
  spec.windows[2].opening = 0.3;
  const GroundTruth truth = ComputeGroundTruth(spec);
  const std::filesystem::path file =
      std::filesystem::path(THERMO_BINARY_DIR) / "tests_tmp/ground_truth_test/ground_truth.json";
  std::string error;
  ASSERT_TRUE(WriteGroundTruth(truth, file, &error)) << error;
  GroundTruth back;
  ASSERT_TRUE(ReadGroundTruth(file, &back, &error)) << error;
  EXPECT_EQ(back.room, truth.room);
  EXPECT_EQ(back.features, truth.features);
  ASSERT_EQ(back.windows.size(), truth.windows.size());
  for (std::size_t w = 0; w < truth.windows.size(); ++w) {
    EXPECT_EQ(back.windows[w].id, truth.windows[w].id);
    EXPECT_EQ(back.windows[w].state, truth.windows[w].state);
    EXPECT_EQ(back.windows[w].leak_edges, truth.windows[w].leak_edges);
    EXPECT_EQ(back.windows[w].opening, truth.windows[w].opening);
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(back.windows[w].corners_data[c], truth.windows[w].corners_data[c]);
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(back.walls[i].normal_data, truth.walls[i].normal_data);
    EXPECT_EQ(back.walls[i].offset, truth.walls[i].offset);
  }
  EXPECT_EQ(back.T_data_world.matrix(), truth.T_data_world.matrix());
  EXPECT_EQ(back.floor_z_data, truth.floor_z_data);
  // Broken files are refused with a reason.
  EXPECT_FALSE(ReadGroundTruth(file.parent_path() / "missing.json", &back, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
  const std::filesystem::path bad = file.parent_path() / "bad.json";
  { std::ofstream(bad) << "{\"schema\": \"thermo-truth/1\", \"room\": \"x\"}"; }
  EXPECT_FALSE(ReadGroundTruth(bad, &back, &error));
  EXPECT_NE(error.find("walls"), std::string::npos) << error;
}

TEST(GroundTruthTest, FeaturesDescribeTheRoom) {
  sim::RoomSpec spec = BoxRoom(45.0, 0.0);
  spec.outdoor_c = 30.0;
  spec.indoor_c = 22.0;
  const std::vector<std::string> f = ComputeGroundTruth(spec).features;
  auto has = [&f](const std::string& s) { return std::find(f.begin(), f.end(), s) != f.end(); };
  EXPECT_TRUE(has("rotated"));
  EXPECT_TRUE(has("cooling"));
  EXPECT_TRUE(has("low_dt"));
  EXPECT_TRUE(has("state_closed"));
  EXPECT_FALSE(has("multi_station"));
  EXPECT_FALSE(has("state_open"));
}

}  // namespace
}  // namespace thermo::scenarios
