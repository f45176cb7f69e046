// A test double of the devices that needs no simulator: an analytic box room
// (axis-aligned, in frame D = station 0) scanned by exact ray–plane
// intersection, and a thermal camera that renders a known smooth temperature
// field T(p) of the room's surfaces by casting each pixel's ray (with the
// calibration's distortion). Mapping against it can be checked against T(p).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "thermo/hw/dataset.h"
#include "thermo/hw/devices.h"

namespace thermo::hw::synthetic {

struct BoxRoom {
  Eigen::Vector3d min_corner = Eigen::Vector3d(-2.0, -1.5, -1.1);  // frame D, metres
  Eigen::Vector3d max_corner = Eigen::Vector3d(3.0, 2.5, 1.7);
  // An optional box obstacle inside the room (empty when min >= max).
  Eigen::Vector3d obstacle_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d obstacle_max = Eigen::Vector3d::Zero();
};

// The analytic temperature field (°C) at a point on a room surface: smooth,
// varying along every axis, colder near the obstacle's far side. Deterministic.
double Temperature(const BoxRoom& room, const Eigen::Vector3d& p_data);

// Distance along a unit ray to the first room or obstacle surface (+inf when
// none, which cannot happen from inside the room).
double CastRay(const BoxRoom& room, const Eigen::Vector3d& origin_data,
               const Eigen::Vector3d& dir_data);

// Devices of one station at true pose T_data_scanner inside the room.
struct SyntheticStation {
  BoxRoom room;
  Eigen::Isometry3d T_data_scanner = Eigen::Isometry3d::Identity();
  CameraCalibration calibration;
  double scan_step_deg = 1.0;
};

// Owns a copy of the station; the devices refer to it.
class SyntheticDevices {
 public:
  explicit SyntheticDevices(const SyntheticStation& station);
  SyntheticDevices(const SyntheticDevices&) = delete;
  SyntheticDevices& operator=(const SyntheticDevices&) = delete;
  LaserScanner& scanner() { return *scanner_; }
  ScannerHead& head() { return *head_; }
  ThermalCamera& camera() { return *camera_; }
  PoseSource& poses() { return *poses_; }

 private:
  SyntheticStation station_;
  std::unique_ptr<ScannerHead> head_;
  std::unique_ptr<LaserScanner> scanner_;
  std::unique_ptr<ThermalCamera> camera_;
  std::unique_ptr<PoseSource> poses_;
};

// A plausible PI160-like calibration with mild distortion and a small mount offset.
CameraCalibration TestCalibration();

}  // namespace thermo::hw::synthetic
