// Ground truth of a room in the data frame D (the first station's frame):
// walls as 2D lines and 3D planes, windows with corners, state, opening and
// leak edges. Written to truth/ground_truth.json; read only by scoring.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

struct TruthWall {
  sim::WallSide side = sim::WallSide::kSouth;
  Eigen::Vector2d normal_data = Eigen::Vector2d::UnitX();  // unit, pointing into the room
  double offset = 0.0;                                     // n·p = offset in D's floor plane
  // The wall's start corner (room-frame corner with the smaller
  // coordinate) and unit direction along it in D's floor plane, and its length;
  // u = (p − start)·direction is the along-wall coordinate used by scoring.
  Eigen::Vector2d start_data = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction_data = Eigen::Vector2d::UnitY();
  double length = 0.0;
};

struct TruthWindow {
  std::string id;
  int wall = 0;  // index into GroundTruth::walls
  std::array<Eigen::Vector3d, 4>
      corners_data{};  // bottom-left, bottom-right, top-right, top-left from inside
  sim::WindowState state = sim::WindowState::kClosed;
  double opening = 0.0;
  double leak_severity = 0.0;
  std::vector<sim::LeakEdge> leak_edges;
  double glazing_u = 0.0;  // W/(m²K); 0 = not known (a truth file without it)
};

struct GroundTruth {
  std::string room;
  std::array<TruthWall, 4> walls{};
  std::vector<TruthWindow> windows;
  double floor_z_data = 0.0, ceiling_z_data = 0.0;
  std::vector<Eigen::Isometry3d> T_data_station;  // true poses
  Eigen::Isometry3d T_data_world = Eigen::Isometry3d::Identity();
  // Room features for the summary's breakdowns (RoomFeatures()).
  std::vector<std::string> features;
  // The room's conditions for the per-condition breakdown (NaN = not known, a
  // truth file without them): air temperatures and the wall thickness.
  double indoor_c = std::numeric_limits<double>::quiet_NaN();
  double outdoor_c = std::numeric_limits<double>::quiet_NaN();
  double wall_thickness_m = std::numeric_limits<double>::quiet_NaN();
};

// T_data_world: the inverse of station 0's true pose in W.
GroundTruth ComputeGroundTruth(const sim::RoomSpec& spec, const Eigen::Isometry3d& T_data_world,
                               const std::vector<Eigen::Isometry3d>& T_data_station);

// True T_world_station of every station (docs/frames.md: position in R, heading in
// W), without odometry noise. Precondition: the spec passed ValidateRoom.
std::vector<Eigen::Isometry3d> TrueWorldStationPoses(const sim::RoomSpec& spec);
// Ground truth in the spec's own true frames: D = station 0, T_data_world =
// T_world_station0⁻¹. Same result as the three-argument form with those frames.
GroundTruth ComputeGroundTruth(const sim::RoomSpec& spec);

// Tags of what a room tests, for per-feature breakdowns in the summary:
// rotated, low_dt (|ΔT| < 10 K), high_dt (≥ 20 K), cooling, multi_station,
// pose_noise, heater, hot_objects (box ≥ indoor + 10 K), cold_objects
// (box ≤ indoor − 10 K), clutter (≥ 4 boxes), multi_window_wall,
// near_wall_station (< 0.8 m from a wall), large_room (floor ≥ 50 m²), and one
// state_<s> per window state present.
std::vector<std::string> RoomFeatures(const sim::RoomSpec& spec);

// truth/ground_truth.json (schema thermo-truth/1): every field above; poses as
// row-major 4×4 matrices. Readers reject a missing field naming it.
bool WriteGroundTruth(const GroundTruth& truth, const std::filesystem::path& file,
                      std::string* error);
bool ReadGroundTruth(const std::filesystem::path& file, GroundTruth* truth, std::string* error);

}  // namespace thermo::scenarios
