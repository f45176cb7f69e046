// The parametric description of a room that the simulator builds a world
// from. scenarios/ parses scenario files (thermo-scenario/1, docs/scenario-schema.md) into
// it; sim/ never reads files itself. Lengths in metres, angles in degrees as
// in the files, temperatures in °C. Positions are in the room frame R (origin at
// the floor corner of the south and west walls, x along the south wall, z up).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace thermo::sim {

// Walls in the room frame: south y = 0, east x = size.x, north y = size.y, west x = 0.
enum class WallSide { kSouth = 0, kEast = 1, kNorth = 2, kWest = 3 };
enum class WindowState { kClosed, kOpen, kTilted, kDamaged };
enum class LeakEdge { kTop, kBottom, kLeft, kRight };
// The formulation of the thermal field's window physics (sim/README.md "Thermal
// field", docs/physics-families.md): kFingers = cold fingers on a lattice from
// leaking edges, an air-exchange model of open and tilted sashes, a linear glass
// gradient; kFlow = crack-flow infiltration bands, falling line plumes, an ISO
// 10077 spacer edge zone and a cavity-convection gradient. Walls, heaters,
// clutter and the outside are the same in both.
enum class ThermalFamily { kFingers, kFlow };

const char* ToString(WallSide side);         // "south" …
const char* ToString(WindowState state);     // "closed" …
const char* ToString(LeakEdge edge);         // "top" …
const char* ToString(ThermalFamily family);  // "fingers", "flow"

struct WindowSpec {
  std::string id;
  WallSide wall = WallSide::kSouth;
  double offset =
      1.0;            // m from the wall's start (its room-frame corner with the smaller coordinate)
  double sill = 0.9;  // m above the floor
  double width = 1.2;
  double height = 1.2;
  WindowState state = WindowState::kClosed;
  double glazing_u = 1.1;            // W/(m²K)
  double opening = 0.5;              // open/tilted: 0..1 of the full swing
  double leak_severity = 0.0;        // damaged: 0..1
  std::vector<LeakEdge> leak_edges;  // damaged
};

enum class ObjectKind { kBox, kHeater };

struct ObjectSpec {
  ObjectKind kind = ObjectKind::kBox;
  // kBox: a box standing in the room.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double yaw_deg = 0.0;
  // kHeater: a panel on a wall, like a window (offset along, sill above the floor,
  // size = width, height; depth fixed by the simulator).
  WallSide wall = WallSide::kSouth;
  double offset = 0.0;
  double sill = 0.15;
  double width = 1.0;
  double height = 0.6;
  double temp_c = 21.0;
};

struct StationSpec {
  Eigen::Vector3d position = Eigen::Vector3d(1.0, 1.0, 1.1);  // room frame R
  double yaw_deg = 0.0;                                       // heading in the world frame W
};

// Riegl VZ-400 defaults (sim/README.md). Every field is overridable per scenario.
struct ScannerSpec {
  std::string model = "riegl-vz400";
  double step_deg = 0.2;  // angular step, both axes (0.04 is a real fine scan)
  double elevation_min_deg = -40.0;
  double elevation_max_deg = 60.0;
  double range_noise_m = 0.003;     // precision, 1σ
  double range_bias_max_m = 0.005;  // accuracy: per-scan bias drawn within ±this
  double min_range_m = 1.5;
  double max_range_m = 350.0;  // at high reflectance; scaled down for dark targets
  double beam_divergence_mrad = 0.3;
  bool noise = true;  // false: exact ranges (oracle tests)
};

// Optris PI160 defaults (sim/README.md).
struct CameraSpec {
  std::string model = "optris-pi160";
  // Horizontal x vertical field of view, degrees. The default is the 48°×37°
  // lens, not the common 23°×17° one: the paper takes 9 images per 360° turn
  // (40° apart), and only a lens wider than 40° leaves no gaps between them
  // (23° images would leave 17° of every 40° unseen).
  std::string lens = "48x37";
  int images_per_turn = 9;
  double netd_k = 0.08;  // temporal noise, 1σ
  bool noise = true;
};

// One thermal frame of the recording: image `image` of station `station`.
struct FrameRef {
  int station = 0;
  int image = 0;
};

// Sensor faults of the recording (scenario key `faults`). The simulated
// back-end injects them into what the devices deliver; the world and the
// ground truth are the same as without them.
struct FaultSpec {
  std::vector<FrameRef> dead_frames;       // every pixel raw 0 (shutter / NUC dropout)
  std::vector<FrameRef> constant_frames;   // every pixel the frame's median (frozen frame)
  std::vector<FrameRef> saturated_frames;  // a glare disc over a third of the frame at full scale
  double outlier_fraction = 0.0;           // share of scan points pushed outward …
  double outlier_scale = 1.0;              // … to this many times their range
  double head_angle_time_shift_s = 0.0;    // head angles recorded this late (+) or early (−)
  double length_unit_m = 1.0;  // scan coordinates in this unit: 1, 0.01 (cm), 0.001 (mm)
  bool Any() const {
    return !dead_frames.empty() || !constant_frames.empty() || !saturated_frames.empty() ||
           outlier_fraction > 0 || head_angle_time_shift_s != 0 || length_unit_m != 1.0;
  }
};

struct RoomSpec {
  std::string name;
  std::uint64_t seed = 0;
  Eigen::Vector3d size = Eigen::Vector3d(5.0, 4.0, 2.8);  // interior x, y, z
  double yaw_deg = 0.0;
  double wall_thickness = 0.3;
  double indoor_c = 21.0;
  double outdoor_c = 2.0;
  double wall_u = 0.6;
  ThermalFamily thermal_family = ThermalFamily::kFingers;
  std::vector<WindowSpec> windows;
  std::vector<ObjectSpec> objects;
  double facade_distance = 12.0;  // 0 = none
  bool ground = true;
  std::vector<StationSpec> stations;
  ScannerSpec scanner;
  CameraSpec camera;
  double pose_noise_translation_m = 0.0;
  double pose_noise_rotation_deg = 0.0;
  FaultSpec faults;
};

}  // namespace thermo::sim
