// The 3DTK file boundary (docs/frames.md, docs/file-formats.md): 3DTK is left-handed, y up, in
// centimetres. For Riegl data 3DTK uses x_3dtk = −100·y, y_3dtk = 100·z,
// z_3dtk = 100·x, i.e. p_3dtk = 100·A·p with A = [[0,−1,0],[0,0,1],[1,0,0]]
// (det A = −1). Poses "x y z\nrx ry rz" are in cm and degrees, with 3DTK's
// EulerToMatrix4 convention R_3dtk = Rx(rx)·Ry(ry)·Rz(rz) applied to column
// vectors in the 3DTK frame; a right-handed pose (R, t) maps to
// R_3dtk = A·R·Aᵀ, t_3dtk = 100·A·t. Also the .3d readers and writers (uosr and
// uos_rrgbt). Every reader validates and names the file and line of an error.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "thermo/hw/dataset.h"

namespace thermo::hw::threedtk {

// p_3dtk (cm, 3DTK frame) of a point p (m, right-handed z-up frame).
Eigen::Vector3d ToThreeDtk(const Eigen::Vector3d& p);
// Inverse of ToThreeDtk.
Eigen::Vector3d FromThreeDtk(const Eigen::Vector3d& p_3dtk);

// A pose as 3DTK stores it: position in cm and Euler angles in degrees, both in
// the 3DTK frame, R_3dtk = Rx(rx)·Ry(ry)·Rz(rz).
struct Pose {
  Eigen::Vector3d position_cm = Eigen::Vector3d::Zero();
  Eigen::Vector3d euler_deg = Eigen::Vector3d::Zero();  // rx ry rz
};

// 3DTK pose of a right-handed rigid transform (e.g. T_data_scanner). ry is
// chosen in [−90°, 90°]; at gimbal lock rz = 0.
Pose PoseToThreeDtk(const Eigen::Isometry3d& T);
// Right-handed rigid transform of a 3DTK pose; PoseFromThreeDtk(PoseToThreeDtk(T)) == T
// up to rounding.
Eigen::Isometry3d PoseFromThreeDtk(const Pose& pose);

// scanNNN.pose: "x y z\nrx ry rz\n", full double precision.
bool WritePoseFile(const Eigen::Isometry3d& T, const std::filesystem::path& file,
                   std::string* error);
bool ReadPoseFile(const std::filesystem::path& file, Eigen::Isometry3d* T, std::string* error);

// uosr: one "x y z reflectance" line per point, scanner-local, 3DTK frame, cm.
// Written with the shortest text that reads back to the same float, so a
// read gives back bit-identical points_scanner and reflectance.
bool WriteUosr(const ScanFrame& scan, const std::filesystem::path& file, std::string* error);
// Fills points_scanner and reflectance (row/col are not in the format).
bool ReadUosr(const std::filesystem::path& file, ScanFrame* scan, std::string* error);

// uos_rrgbt: "x y z reflectance r g b temperature", scanner-local, 3DTK frame,
// cm; r g b 0..255. temperature_c NaN is written as kUnseenTemperature with
// r = g = b = 0, because 3DTK's readers do not parse "nan".
inline constexpr double kUnseenTemperature = -273.15;
struct ColoredPoint {
  Eigen::Vector3f p_scanner = Eigen::Vector3f::Zero();
  float reflectance = 0.0f;
  std::array<std::uint8_t, 3> rgb{};
  float temperature_c = 0.0f;
};
bool WriteUosRrgbt(const std::vector<ColoredPoint>& points, const std::filesystem::path& file,
                   std::string* error);
bool ReadUosRrgbt(const std::filesystem::path& file, std::vector<ColoredPoint>* points,
                  std::string* error);

}  // namespace thermo::hw::threedtk
