// An Optris PI160-like thermal camera (DESIGN.md §6): 160×120 pixels, pinhole
// with OpenCV-compatible distortion, blur, NETD noise, per-camera offset,
// 0.1 °C steps, −20…100 °C, Optris 16-bit raw encoding T = (raw − 1000)/10 °C.
// Mounted on the scanner head: T_head_camera maps camera-frame points (OpenCV
// convention: x right, y down, z forward) into the head frame, which is the
// scanner frame turned by the head angle about z.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/world.h"

namespace thermo::sim {

struct CameraModel {
  int width = 160;
  int height = 120;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};  // OpenCV order k1 k2 p1 p2 k3
  Eigen::Isometry3d T_head_camera = Eigen::Isometry3d::Identity();
  double netd_k = 0.08;
  double offset_k = 0.0;  // per-camera accuracy offset (within ±2 K)
  bool noise = true;
  int images_per_turn = 9;
};

// The camera of a scenario: lens preset (fields of view), distortion, mount and
// offset drawn from seed. Throws std::invalid_argument for an unknown lens.
CameraModel MakeCameraModel(const CameraSpec& spec, std::uint64_t seed);
// Lens presets by name, e.g. "23x17" (default), "48x37", "6x5" — fields of view in degrees.
std::vector<std::string> LensPresets();

// Head angle (radians, about the scanner z axis) of image k of a turn.
double HeadAngle(const CameraModel& camera, int k);

struct ThermalFrame {
  int width = 0, height = 0;
  std::vector<float> celsius;     // row-major, quantized to 0.1 °C, clipped to −20…100
  std::vector<std::uint16_t> raw; // Optris encoding of celsius
};

// Optris 16-bit encoding and back: raw = round(10·T + 1000).
std::uint16_t EncodeOptris(double celsius);
double DecodeOptris(std::uint16_t raw);

// Renders one frame from T_world_camera (camera frame → world). Deterministic
// from seed; independent of thread count.
ThermalFrame RenderThermal(const World& world, const Eigen::Isometry3d& T_world_camera,
                           const CameraModel& camera, std::uint64_t seed);

}  // namespace thermo::sim
