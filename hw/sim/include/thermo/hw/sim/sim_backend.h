// The simulated back-end of the hardware layer: devices over thermo_sim, the
// acquisition of a whole recording, and the per-point truth the simulator knows
// (written to truth/labels.bin, read only by scoring).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "thermo/hw/calibration.h"
#include "thermo/hw/dataset.h"
#include "thermo/hw/devices.h"
#include "thermo/sim/thermal_camera.h"
#include "thermo/sim/world.h"

namespace thermo::hw::simbackend {

// The nominal (factory) calibration of a simulated camera, in the hw form.
CameraCalibration ToCalibration(const sim::CameraModel& camera);

// What the simulator knows about one raw scan point (aligned with the scan).
struct PointTruth {
  std::uint8_t label = 0;      // sim::SurfaceLabel
  std::int16_t window = -1;    // RoomSpec window index or -1
  std::uint32_t surface = 0;   // sim::World surface index
  float temperature_c = 0.0f;  // true surface temperature at the hit point
};

struct SimulatedRecording {
  Dataset dataset;                                     // what a real robot would record
  std::vector<std::vector<PointTruth>> truth;          // per station, aligned with its scan
  std::vector<Eigen::Isometry3d> T_data_station_true;  // true station poses in frame D
  Eigen::Isometry3d T_data_world = Eigen::Isometry3d::Identity();
  sim::CameraModel camera_true;
  // Added by hw: the calibration run on the simulated board session
  // (dataset.board_views). dataset.calibration is its estimate when ok; when it
  // failed, dataset.calibration is the factory one (ToCalibration(camera_true))
  // and calibration_result.failure says why.
  CalibrationResult calibration_result;
};

// Acquires every station of the world's room (scan while the head turns, then
// images_per_turn thermal images) through the simulated devices, with odometry
// noise from the spec. Deterministic from seed, whatever the thread count.
SimulatedRecording SimulateRecording(const sim::World& world, std::uint64_t seed);

// ---- Added by hw: the simulated devices, used by SimulateRecording. ----

// Devices of one station over a world at the station's true pose. The scanner
// keeps the surface index of every point of its last scan (truth, for
// SimulateRecording); the pose source adds the spec's odometry noise.
// Thread safety: as devices.h; the world is shared read-only.
class SimDevices {
 public:
  // camera: the true camera model; seed drives scan noise, image noise and odometry.
  SimDevices(const sim::World& world, int station, const sim::CameraModel& camera,
             std::uint64_t seed);
  ~SimDevices();
  SimDevices(const SimDevices&) = delete;
  SimDevices& operator=(const SimDevices&) = delete;
  LaserScanner& scanner();
  ScannerHead& head();
  ThermalCamera& camera();
  PoseSource& poses();
  // The head angles of the camera model's turn (sim::HeadAngle).
  std::vector<double> HeadAngles() const;
  // Surface index (World::surfaces()) of every point of the last scan.
  const std::vector<std::uint32_t>& LastScanSurfaces() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The odometry of station i of a world: T_data_station_true(i) perturbed by the
// spec's pose noise (station 0: the identity, exactly). Translation noise:
// N(0, translation_m) per axis; rotation: an axis-angle vector with N(0,
// rotation_deg) per component. Deterministic from seed.
Eigen::Isometry3d NoisyOdometry(const Eigen::Isometry3d& T_data_station_true, int station,
                                double translation_m, double rotation_deg, std::uint64_t seed);

// A seed for one purpose derived from a base seed (SplitMix64 mixing), so
// streams of different stations, images and purposes never coincide.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index = 0);

// The simulated calibration session: the light-bulb board (hot bulbs on a
// panel, DESIGN.md §5 calibration/board/) placed at `views` poses in front of
// the camera, each scanned (scanner frame, only the board's returns, fine step)
// and imaged through the true camera model (supersampled, camera offset and
// NETD noise, Optris quantization). Deterministic from seed.
struct BoardSessionOptions {
  BoardGeometry board;
  int views = 12;
  double scan_step_deg = 0.1;
  double board_c = 20.0;       // panel temperature
  double bulb_c = 70.0;        // lit bulbs
  double background_c = 12.0;  // what the camera sees around the board
  int supersample = 4;         // n×n rays per pixel
};
struct BoardSession {
  std::vector<BoardView> views;
  std::vector<Eigen::Isometry3d> T_scanner_board_true;
};
BoardSession SimulateBoardSession(const sim::CameraModel& camera, const sim::ScannerSpec& scanner,
                                  const BoardSessionOptions& options, std::uint64_t seed);

// The datasheet guess a calibration of this camera spec starts from
// (NominalCalibration of the lens, 0.12 m mount height).
CameraCalibration DatasheetCalibration(const sim::CameraSpec& spec);

// truth/labels.bin (format documented in hw/README.md).
bool WritePointTruth(const std::vector<std::vector<PointTruth>>& truth,
                     const std::filesystem::path& file, std::string* error);
bool ReadPointTruth(const std::filesystem::path& file, std::vector<std::vector<PointTruth>>* truth,
                    std::string* error);

}  // namespace thermo::hw::simbackend
