// Slow tier (ctest label `slow`) of the scanner tests: a full 0.04° panorama
// (22.5 M rays, the VZ-400's fine step) of a closed, cluttered room, where no
// return may lie outside the walls, with every ray accounted for.
#include <gtest/gtest.h>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/scanner.h"
#include "thermo/sim/world.h"

namespace thermo::sim {
namespace {

TEST(ScannerSlowTest, FineClosedRoomScanStaysInsideTheWalls) {
  RoomSpec room;
  room.name = "closed_fine";
  room.seed = 99;
  room.size = Eigen::Vector3d(6.0, 4.5, 3.0);
  room.yaw_deg = 17.0;
  ObjectSpec box;
  box.center = Eigen::Vector3d(4.5, 3.2, 0.45);
  box.size = Eigen::Vector3d(1.2, 0.6, 0.9);
  box.yaw_deg = 20.0;
  room.objects.push_back(box);
  ObjectSpec heater;
  heater.kind = ObjectKind::kHeater;
  heater.wall = WallSide::kNorth;
  heater.offset = 2.0;
  room.objects.push_back(heater);
  room.stations.push_back({Eigen::Vector3d(2.5, 2.0, 1.1), -40.0});
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.04;
  const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
  const Scan scan = SimulateScan(world, T_world_scanner, spec, 5);
  ASSERT_EQ(scan.cols, 9000u);
  ASSERT_EQ(scan.rows, 2501u);
  // A closed room returns nearly every ray (dropouts only at grazing incidence).
  EXPECT_GT(scan.points.size(), 0.99 * 9000.0 * 2501.0);
  const Eigen::Isometry3d T_room_scanner = world.T_world_room().inverse() * T_world_scanner;
  const double tol = 0.03;
  std::size_t outside = 0;
  for (const ScanPoint& point : scan.points) {
    const Eigen::Vector3d p_room = T_room_scanner * point.p_scanner.cast<double>();
    outside += (p_room.array() < -tol).any() || (p_room.array() > room.size.array() + tol).any();
  }
  EXPECT_EQ(outside, 0u);
}

}  // namespace
}  // namespace thermo::sim
