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
#include "thermo/hw/mapping.h"
#include "thermo/sim/thermal_camera.h"
#include "thermo/sim/world.h"

namespace thermo::hw::simbackend {

// The true calibration of a simulated camera in the hw form (for scoring and
// tests; temperature_offset_k = camera.offset_k). The pipeline never uses it.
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
  // The calibration run on the simulated board session
  // (dataset.board_views). dataset.calibration is its estimate when ok; when it
  // failed, dataset.calibration is the datasheet guess (DatasheetCalibration, no
  // offset; never the truth) and calibration_result.failure says why.
  CalibrationResult calibration_result;
  // The room simulated (world.spec()), so scoring can rebuild the
  // world for truths that need it (OcclusionErrors). Never used by the pipeline.
  sim::RoomSpec spec;
};

// Acquires every station of the world's room (scan while the head turns, then
// images_per_turn thermal images) through the simulated devices, with odometry
// noise from the spec. Scans and images run on `threads` workers (0 = all
// cores); the recording depends only on the world and seed, never on them.
SimulatedRecording SimulateRecording(const sim::World& world, std::uint64_t seed, int threads = 0);

// Injects the recording faults of `faults` (sim::FaultSpec) into station
// `station` as its devices delivered it: dead, constant and saturated frames,
// scan points pushed outward (chosen by DeriveSeed(seed, 11, station)), head
// angles read head_angle_time_shift_s late along the head's motion between
// frames, and scan coordinates in another length unit. SimulateRecording calls
// it after the station's truth is taken, so the truth is that of the fault-free
// recording. Deterministic.
void InjectSensorFaults(const sim::FaultSpec& faults, int station, std::uint64_t seed,
                        StationData* data);

// ---- The simulated devices, used by SimulateRecording. ----

// Devices of one station over a world at the station's true pose. The scanner
// keeps the surface index of every point of its last scan (truth, for
// SimulateRecording); the pose source adds the spec's odometry noise.
// Thread safety: as devices.h; the world is shared read-only.
class SimDevices {
 public:
  // camera: the true camera model; seed drives scan noise, image noise and odometry;
  // threads: workers of the scanner and the camera (0 = all cores; no effect
  // on the data).
  SimDevices(const sim::World& world, int station, const sim::CameraModel& camera,
             std::uint64_t seed, int threads = 0);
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
// panel; files in calibration/board/) placed at `views` poses in front of
// the camera, each scanned (scanner frame, only the board's returns, fine step)
// and imaged through the true camera model (supersampled, camera offset and
// NETD noise, Optris quantization), with the panel's contact-thermometer
// reading in BoardView::reference_c. Deterministic from seed.
struct BoardSessionOptions {
  BoardGeometry board;
  int views = 24;  // 8 per distance, 6 per image quadrant
  double scan_step_deg = 0.1;
  double board_c = 20.0;  // panel temperature (mean over views)
  // The panel temperature of each view is board_c + U(−panel_drift_k,
  // panel_drift_k); BoardView::reference_c is it plus N(0, thermometer_sigma_k),
  // a contact thermometer's reading of the black-coated panel.
  double panel_drift_k = 0.5;
  double thermometer_sigma_k = 0.05;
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

// ---- Truths for scoring a thermal mapping (never used by it). ----

// Per mapped point (cloud order: stations in order, each in scan order), 1 when
// at least one image that coloured it (mapping.sources) cannot see the point:
// a ray from that image's true camera centre (true station pose, recorded head
// angle, true mount) towards the point's true position (T_world_station · raw
// scan point) hits another surface than the point's own (recording.truth)
// more than tolerance_m before the point. Glass is opaque to the camera, so a
// point seen by the scanner through glass and coloured counts as an error.
// Preconditions: world is recording.spec's, mapping = MapThermal of a dataset
// with the recording's stations and images (else empty). Deterministic for any
// thread count.
std::vector<std::uint8_t> OcclusionErrors(const sim::World& world,
                                          const SimulatedRecording& recording,
                                          const MappingResult& mapping, double tolerance_m = 0.03,
                                          int threads = 0);

// Per point of the stations' scans (cloud order), 1 when it lies within
// radius_deg (scan angles) of a depth discontinuity of its own scan: a cell
// whose second difference of range along the row or the column exceeds jump_m,
// or a neighbour without a return. The camera blurs across such edges and sees
// them from its own viewpoint, so the temperature error is scored away from
// them (default radius: two pixels of a 48° lens).
std::vector<std::uint8_t> NearDepthEdges(const Dataset& dataset, double radius_deg = 0.6,
                                         double jump_m = 0.05);

// truth/labels.bin (format documented in hw/README.md).
bool WritePointTruth(const std::vector<std::vector<PointTruth>>& truth,
                     const std::filesystem::path& file, std::string* error);
bool ReadPointTruth(const std::filesystem::path& file, std::vector<std::vector<PointTruth>>* truth,
                    std::string* error);

}  // namespace thermo::hw::simbackend
