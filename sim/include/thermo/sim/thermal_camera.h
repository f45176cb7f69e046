// An Optris PI160-like thermal camera (sim/README.md): 160×120 pixels, pinhole
// with OpenCV-compatible distortion, blur, NETD noise, per-camera offset,
// 0.1 °C steps, −20…100 °C, Optris 16-bit raw encoding T = (raw − 1000)/10 °C.
// Mounted on the scanner head: T_head_camera maps camera-frame points (OpenCV
// convention: x right, y down, z forward) into the head frame, which is the
// scanner frame turned by the head angle about z.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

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
  double offset_k = 0.0;  // per-camera accuracy offset (datasheet ±2 K; MakeCameraModel draws ±1 K)
  bool noise = true;  // temporal NETD noise; offset_k is applied regardless (set it to 0 to remove)
  int images_per_turn = 9;
  // Rendering options (not camera properties; defaults give the realistic image).
  int supersample = 3;  // n×n undistorted sub-rays per pixel (1 = one ray through the centre)
  double blur_sigma_px = 0.5;  // Gaussian optical PSF after pixel integration, in pixels; 0 = none
  bool reflections = true;     // glass reflects a traced specular ray; false: indoor_c for all
  double emissivity_override = 0.0;  // > 0: use this emissivity for every surface (tests)
  int threads = 0;                   // worker threads for rendering; 0 = hardware concurrency
};

// The camera of a scenario: lens preset (fields of view), distortion, mount and
// offset drawn from seed. Throws std::invalid_argument for an unknown lens.
CameraModel MakeCameraModel(const CameraSpec& spec, std::uint64_t seed);
// Lens presets by name, e.g. "23x17", "48x37" (the scenario default), "6x5" — fields of view in
// degrees.
std::vector<std::string> LensPresets();

// Head angle (radians, about the scanner z axis) of image k of a turn: 2π·k/images_per_turn.
double HeadAngle(const CameraModel& camera, int k);

// Pixel (u, v) of a camera-frame point with the OpenCV pinhole + k1 k2 p1 p2 k3
// model (same convention as cv::projectPoints: pixel centres at integers).
// Precondition: p_camera.z() > 0; otherwise both coordinates are NaN.
Eigen::Vector2d ProjectPoint(const CameraModel& camera, const Eigen::Vector3d& p_camera);
// Unit camera-frame direction whose projection is pixel (u, v): the inverse of
// ProjectPoint's distortion by Newton iteration (converges for the lens presets).
Eigen::Vector3d PixelRay(const CameraModel& camera, double u, double v);

// Radiometry (docs/physics-families.md). In-band black-body radiance, Planck's law integrated
// over 7.5–13 µm (W/(m²·sr)), of a temperature in °C (valid −100…250 °C, clamped).
double BandRadiance(double celsius);
// Inverse of BandRadiance: the black-body temperature (°C) of an in-band radiance.
double BandTemperature(double radiance);
// Apparent (black-body equivalent, camera emissivity setting 1) temperature of a
// surface at surface_c with emissivity ε reflecting surroundings at reflected_c:
// B⁻¹(ε·B(T_s) + (1 − ε)·B(T_refl)).
double ApparentTemperature(double surface_c, double emissivity, double reflected_c);
// Apparent temperature seen along a ray (origin, unit dir, world frame) that
// produced `hit`: field temperature of the hit, mixed by emissivity with a traced
// specular reflection for glass (reflections on) or indoor_c (outdoor_c for
// outside surfaces); the sky temperature when nothing was hit.
double ApparentTemperatureOfHit(const World& world, const Eigen::Vector3f& origin_world,
                                const Eigen::Vector3f& dir_world, const RayHit& hit,
                                const CameraModel& camera);

struct ThermalFrame {
  int width = 0, height = 0;
  std::vector<float> celsius;      // row-major, quantized to 0.1 °C, clipped to −20…100
  std::vector<std::uint16_t> raw;  // Optris encoding of celsius
};

// Optris 16-bit encoding and back: raw = round(10·T + 1000), clamped to 0…65535.
// EncodeOptris throws std::invalid_argument for a non-finite temperature.
std::uint16_t EncodeOptris(double celsius);
double DecodeOptris(std::uint16_t raw);

// Renders one frame from T_world_camera (camera frame → world):
// ApplySensor(camera, RenderApparent(world, T_world_camera, camera), seed).
// Deterministic from seed; independent of thread count. Throws
// std::invalid_argument naming the CameraModel field that is out of range.
ThermalFrame RenderThermal(const World& world, const Eigen::Isometry3d& T_world_camera,
                           const CameraModel& camera, std::uint64_t seed);

// The noise-free optical image (°C, row-major width×height): supersampled rays,
// radiance averaged per pixel, Gaussian PSF, apparent temperature. No noise,
// offset, quantization or clipping. Independent of thread count.
std::vector<double> RenderApparent(const World& world, const Eigen::Isometry3d& T_world_camera,
                                   const CameraModel& camera);
// The sensor stage of RenderThermal: adds NETD noise (if camera.noise; per-row
// seeds from seed), offset_k, quantizes to 0.1 °C, clips to −20…100 °C and
// encodes. Precondition: apparent_c.size() == width·height (throws otherwise).
ThermalFrame ApplySensor(const CameraModel& camera, const std::vector<double>& apparent_c,
                         std::uint64_t seed);

}  // namespace thermo::sim
