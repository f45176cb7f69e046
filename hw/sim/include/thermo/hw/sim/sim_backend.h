// The simulated back-end of the hardware layer: devices over thermo_sim, the
// acquisition of a whole recording, and the per-point truth the simulator knows
// (written to truth/labels.bin, read only by scoring).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "thermo/hw/dataset.h"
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
  Dataset dataset;                                 // what a real robot would record
  std::vector<std::vector<PointTruth>> truth;      // per station, aligned with its scan
  std::vector<Eigen::Isometry3d> T_data_station_true;  // true station poses in frame D
  Eigen::Isometry3d T_data_world = Eigen::Isometry3d::Identity();
  sim::CameraModel camera_true;
};

// Acquires every station of the world's room (scan while the head turns, then
// images_per_turn thermal images) through the simulated devices, with odometry
// noise from the spec. Deterministic from seed, whatever the thread count.
SimulatedRecording SimulateRecording(const sim::World& world, std::uint64_t seed);

// truth/labels.bin (format documented in hw/README.md).
bool WritePointTruth(const std::vector<std::vector<PointTruth>>& truth,
                     const std::filesystem::path& file, std::string* error);
bool ReadPointTruth(const std::filesystem::path& file,
                    std::vector<std::vector<PointTruth>>* truth, std::string* error);

}  // namespace thermo::hw::simbackend
