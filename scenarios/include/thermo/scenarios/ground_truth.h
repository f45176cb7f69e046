// Ground truth of a room in the data frame D (the first station's frame):
// walls as 2D lines and 3D planes, windows with corners, state, opening and
// leak edges. Written to truth/ground_truth.json; read only by scoring.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

struct TruthWall {
  sim::WallSide side = sim::WallSide::kSouth;
  Eigen::Vector2d normal_data = Eigen::Vector2d::UnitX();  // unit, pointing into the room
  double offset = 0.0;                                      // n·p = offset in D's floor plane
};

struct TruthWindow {
  std::string id;
  int wall = 0;  // index into GroundTruth::walls
  std::array<Eigen::Vector3d, 4> corners_data{};  // bottom-left, bottom-right, top-right, top-left from inside
  sim::WindowState state = sim::WindowState::kClosed;
  double opening = 0.0;
  double leak_severity = 0.0;
  std::vector<sim::LeakEdge> leak_edges;
};

struct GroundTruth {
  std::string room;
  std::array<TruthWall, 4> walls{};
  std::vector<TruthWindow> windows;
  double floor_z_data = 0.0, ceiling_z_data = 0.0;
  std::vector<Eigen::Isometry3d> T_data_station;  // true poses
  Eigen::Isometry3d T_data_world = Eigen::Isometry3d::Identity();
};

// T_data_world: the inverse of station 0's true pose in W.
GroundTruth ComputeGroundTruth(const sim::RoomSpec& spec, const Eigen::Isometry3d& T_data_world,
                               const std::vector<Eigen::Isometry3d>& T_data_station);

bool WriteGroundTruth(const GroundTruth& truth, const std::filesystem::path& file,
                      std::string* error);
bool ReadGroundTruth(const std::filesystem::path& file, GroundTruth* truth, std::string* error);

}  // namespace thermo::scenarios
