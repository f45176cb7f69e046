// The dataset folder (docs/file-formats.md) in memory, and its reading and writing:
// raw scans (3DTK .3d + .pose, binary PLY), thermal frames (Optris 16-bit PNG +
// per-frame YAML + 8-bit previews), calibration/camera.yaml and the mapped
// thermal cloud. Errors never throw across this API: functions return false
// and set *error to a message naming the file and what is wrong.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"

namespace thermo::hw {

// Camera intrinsics, OpenCV distortion (k1 k2 p1 p2 k3) and the mount on the
// scanner head. T_head_camera maps camera-frame points (OpenCV: x right, y down,
// z forward) into the head frame = scanner frame turned by the head angle about z.
struct CameraCalibration {
  int width = 160;
  int height = 120;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::array<double, 5> distortion{};
  Eigen::Isometry3d T_head_camera = Eigen::Isometry3d::Identity();
  // The camera's accuracy offset in kelvin (optional in camera.yaml, default 0):
  // image temperature − true black-body temperature, estimated against the
  // calibration board's contact-thermometer reference (calibration.h). Mapping
  // subtracts it from every sample.
  double temperature_offset_k = 0.0;
};

// One scan in the scanner frame, as the device delivers it.
struct ScanFrame {
  std::vector<Eigen::Vector3f> points_scanner;  // metres
  std::vector<float> reflectance;               // 0..1
  std::vector<std::uint32_t> row, col;          // organized-image indices
  std::uint32_t rows = 0, cols = 0;
  // Acquisition start and end time of the scan, seconds (optional, default 0).
  double timestamp_start_s = 0.0;
  double timestamp_end_s = 0.0;
};

// One thermal image as the Optris SDK delivers it.
struct ThermalImage {
  int width = 160, height = 120;
  std::vector<std::uint16_t> raw;  // Optris encoding, row-major
  std::vector<float> celsius;      // decoded: (raw − 1000)/10
  double head_angle_rad = 0.0;
  double timestamp_s = 0.0;
};

struct StationData {
  ScanFrame scan;
  Eigen::Isometry3d T_data_scanner = Eigen::Isometry3d::Identity();  // odometry, frame D
  std::vector<ThermalImage> images;
};

// One pose of the light-bulb calibration board (calibration/board/):
// a scan of the board (scanner frame, cropped to the board) and the thermal image
// taken at the same station with the head at image.head_angle_rad.
struct BoardView {
  ScanFrame scan;
  ThermalImage image;
  // NaN = not measured; else the board panel's temperature in °C read
  // by a contact thermometer when the image was taken. The panel is painted
  // with a high-emissivity coating (treated as a black body), so it is the
  // temperature reference from which calibration estimates the camera offset.
  double reference_c = std::numeric_limits<double>::quiet_NaN();
};

struct Dataset {
  std::string name;
  std::uint64_t seed = 0;
  std::string scanner_model = "riegl-vz400";
  std::string camera_model = "optris-pi160";
  CameraCalibration calibration;  // the estimated one (what the pipeline may use)
  std::vector<StationData> stations;
  // The calibration session's board views (optional, default empty).
  std::vector<BoardView> board_views;
};

// The most bytes a dataset YAML file (dataset.yaml, calibration/camera.yaml, a
// thermal frame's STEM.yaml) may have; they hold a few kB.
inline constexpr std::uintmax_t kMaxYamlBytes = std::uintmax_t{64} << 20;
// Reads a dataset YAML file whole (at most kMaxYamlBytes) and checks its
// layout (CheckYamlLayout) before any YAML parser sees it; false with *error
// naming the file (and the line) otherwise.
bool ReadYamlText(const std::filesystem::path& file, std::string* text, std::string* error);
// The layout the dataset's YAML files have (OpenCV FileStorage writes them):
// directives, a '---' alone on its line and comments, then one block mapping whose first key
// starts the first line of content, every later line indented at least as
// far as that key, and no further document ('---' or '...'). Anything else is
// refused with "FILE:LINE: ...". The reason is OpenCV 4.6's YAML parser
// (persistence_yml.cpp): when its first collection ends before the end of the
// text (a line indented less than the first key, or a '...'), it steps three
// characters on and loops without end on a '-' that does not begin '---'
// (tests/hw: " s:4" then "d) -", "..." then "-", or "---s:5" then "wid-").
bool CheckYamlLayout(const std::string& text, const std::filesystem::path& file,
                     std::string* error);
// Reads calibration/camera.yaml (K, distortion, image size, T_scanner_camera,
// optional temperature_offset_k). Returns false with *error naming the file
// and the field on a missing, malformed or out-of-range entry.
bool ReadCalibration(const std::filesystem::path& file, CameraCalibration* calib,
                     std::string* error);
// Reads the thermal frame FOLDER/STEM.yaml (metadata) and FOLDER/STEM.png
// (16-bit Optris raw) of calib's image size; with reference_c, also the
// optional `reference_c` key (NaN when absent). Returns false with *error
// naming the file and the field.
bool ReadImage(const std::filesystem::path& folder, const std::string& stem,
               const CameraCalibration& calib, ThermalImage* image, std::string* error,
               double* reference_c = nullptr);

// Writes dataset.yaml, scans/, thermal/ and calibration/camera.yaml into dir
// (created if missing). Refuses a non-empty dir unless overwrite is true.
bool WriteDataset(const Dataset& dataset, const std::filesystem::path& dir, bool overwrite,
                  std::string* error);
// Reads what WriteDataset wrote (or a real recording in the same layout).
bool ReadDataset(const std::filesystem::path& dir, Dataset* dataset, std::string* error);

// mapped/cloud.ply: registered thermal cloud in frame D with a `seen` flag per point.
bool WriteMappedCloud(const core::ThermalCloud& cloud, const std::vector<std::uint8_t>& seen,
                      const std::filesystem::path& file, std::string* error);
bool ReadMappedCloud(const std::filesystem::path& file, core::ThermalCloud* cloud,
                     std::vector<std::uint8_t>* seen, std::string* error);

// Optris PI160 raw encoding (datasheet): T[°C] = (raw − 1000) / 10. The one
// decoder every back-end uses, so replayed and simulated images decode alike.
float DecodeOptrisRaw(std::uint16_t raw);

// File stems of the dataset layout: "scan007", "scan007_img03".
std::string ScanStem(int station);
std::string ImageStem(int station, int image);
std::string BoardStem(int view);  // "board03" (calibration/board/board03.3d, .png, .yaml)

// Checks the in-memory dataset for what the writers and MapThermal rely on
// (array lengths, image sizes, rotation matrices). False with *error naming the
// station/image and field otherwise.
bool ValidateDataset(const Dataset& dataset, std::string* error);

}  // namespace thermo::hw
