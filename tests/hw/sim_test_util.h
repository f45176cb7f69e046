// A small simulated room for the hw tests that use the simulator back-end.
#pragma once

#include "thermo/sim/room_spec.h"

namespace thermo::hw::testing {

// 5 × 4 × 2.8 m room turned by 17°, one closed and one open window, a heater,
// two stations with odometry noise, a coarse 1° scan so tests stay fast.
inline sim::RoomSpec SmallRoomSpec() {
  sim::RoomSpec spec;
  spec.name = "hw_test_room";
  spec.seed = 5;
  spec.size = Eigen::Vector3d(5.0, 4.0, 2.8);
  spec.yaw_deg = 17.0;
  sim::WindowSpec closed;
  closed.id = "w1";
  closed.wall = sim::WallSide::kSouth;
  closed.offset = 1.0;
  closed.width = 1.4;
  closed.height = 1.2;
  spec.windows.push_back(closed);
  sim::WindowSpec open = closed;
  open.id = "w2";
  open.wall = sim::WallSide::kEast;
  open.state = sim::WindowState::kOpen;
  spec.windows.push_back(open);
  sim::ObjectSpec heater;
  heater.kind = sim::ObjectKind::kHeater;
  heater.wall = sim::WallSide::kNorth;
  heater.offset = 1.5;
  heater.width = 1.0;
  heater.temp_c = 50.0;
  spec.objects.push_back(heater);
  sim::StationSpec s0, s1;
  s0.position = Eigen::Vector3d(2.5, 2.0, 1.1);
  s0.yaw_deg = 10.0;
  s1.position = Eigen::Vector3d(1.8, 1.5, 1.2);
  s1.yaw_deg = 40.0;
  spec.stations = {s0, s1};
  spec.scanner.step_deg = 1.0;
  spec.pose_noise_translation_m = 0.02;
  spec.pose_noise_rotation_deg = 0.5;
  return spec;
}

}  // namespace thermo::hw::testing
