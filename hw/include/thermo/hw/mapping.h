// Thermal mapping: every scan point of every station takes a temperature from
// the thermal images that see it, through the (estimated) calibration, with an
// occlusion test and fusion where images overlap; NaN and seen = 0 where none
// does. The result is the registered thermal cloud core/ consumes, in frame D,
// points in station order (station 0's points first, each in scan order).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"
#include "thermo/hw/dataset.h"

namespace thermo::hw {

// How overlapping images combine.
enum class FusionMode {
  kCentralWeighted,  // weighted mean, weight 1 − (distance from principal point / half diagonal)²
  kMostCentral,      // the one image where the point is nearest the principal point
};

struct MappingOptions {
  bool occlusion_test = true;
  double occlusion_tolerance_m =
      0.05;  // a point farther than the nearest seen depth by this is hidden
  // Half-width in pixels of the disc each point covers in the depth buffer; the
  // scan must be dense enough that discs overlap, else hidden points leak through.
  int splat_radius_px = 2;
  // Colour every point from every station's images (true) or only from its own
  // station's images, as 3DTK does per scan (false).
  bool cross_station = true;
  FusionMode fusion = FusionMode::kCentralWeighted;
  // With cross_station: an image of station A colours a point of another
  // station only when A's own scan confirms the line of sight, i.e. A's scanner
  // measured no return nearer than the point's distance − occlusion_tolerance_m
  // in the point's direction (nearest angular bins, the scan's step). The depth
  // buffer alone cannot reject a point behind a surface that no scan sampled
  // (e.g. a box top at the scanner's height, seen by the camera mounted above
  // it); the imaging station's scanner, a few cm from its camera, sees that
  // the line of sight is blocked.
  bool cross_station_scan_check = true;
  double min_depth_m = 0.05;  // points closer to the camera than this are ignored
  // Drop faulty frames before fusion (MapThermal): dead, constant and
  // saturated frames, and frames whose temperatures disagree with the frames
  // they overlap.
  bool screen_frames = true;
  int threads = 0;  // 0: std::thread::hardware_concurrency(); results never depend on it
};

// A frame that mapping dropped, and why: "dead" (more than 1 % of its pixels
// raw 0), "constant" (all pixels within 2 raw counts), "saturated" (2 % or
// more of its pixels at one value, its maximum) or "disagrees" (its
// temperatures differ from those of the frames it overlaps by more than 3 K
// in the median, for most of those frames).
struct DroppedFrame {
  int station = 0;
  int image = 0;
  std::string reason;
  std::string detail;  // the measured statistic, in words
};

struct MappingResult {
  bool ok = false;
  std::string failure;
  // Frame screening (MappingOptions::screen_frames): frames examined, frames
  // dropped, and warnings (also pairs of frames that disagree where it cannot
  // tell which one is wrong; those are kept).
  std::size_t frames_checked = 0;
  std::vector<DroppedFrame> dropped_frames;
  std::vector<std::string> warnings;
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;  // 1 where at least one image coloured the point
  // Which images coloured each point (for scoring occlusion).
  // View v is image views[v].image of station views[v].station, in station
  // then image order. Bit v % 64 of sources[i * source_words + v / 64] is set
  // when view v contributed to point i's temperature (for kMostCentral: the one
  // chosen view).
  struct View {
    int station = 0;
    int image = 0;
  };
  std::vector<View> views;
  std::size_t source_words = 0;
  std::vector<std::uint64_t> sources;
  bool ColouredBy(std::size_t point, std::size_t view) const {
    return (sources[point * source_words + view / 64] >> (view % 64)) & 1u;
  }
};

// Uses dataset.calibration and each station's T_data_scanner as given; every
// sampled temperature is corrected by calibration.temperature_offset_k (the
// estimated camera offset). No emissivity correction: the result is the
// apparent (black-body equivalent) temperature, which equals the surface
// temperature for ε ≈ 1 and differs by the reflected share elsewhere.
// Preconditions are checked (ValidateDataset): result.ok false with a message
// otherwise. Deterministic and independent of options.threads.
MappingResult MapThermal(const Dataset& dataset, const MappingOptions& options);

// T_data_camera of image k of station s: T_data_scanner · Rz(head angle) · T_head_camera.
Eigen::Isometry3d CameraPose(const Dataset& dataset, int station, int image);

// Writes DIR/mapped/cloud.ply and DIR/mapped/scanNNN.3d (3DTK uos_rrgbt, r g b =
// ironbow over the 1st–99th percentile of all mapped temperatures, unseen points
// with temperature −273.15 and r g b 0). Preconditions: result from
// MapThermal(dataset, ·). Creates DIR/mapped if needed.
bool WriteMappedFolder(const Dataset& dataset, const MappingResult& result,
                       const std::filesystem::path& dir, std::string* error);

// Error statistics of mapped temperatures against reference ones (e.g. the
// simulator's truth, aligned with the cloud), over seen points only.
struct MappingErrorStats {
  std::size_t points = 0;
  std::size_t seen = 0;
  double seen_fraction = 0.0;
  double median_abs_error_k = 0.0;
  double mean_abs_error_k = 0.0;
  double p90_abs_error_k = 0.0;
  double max_abs_error_k = 0.0;
  double rmse_k = 0.0;
  double bias_k = 0.0;  // mean of mapped − reference
};
// Precondition: reference_c.size() == result.cloud.size(); non-finite references are skipped.
MappingErrorStats ComputeMappingErrorStats(const MappingResult& result,
                                           const std::vector<float>& reference_c);

}  // namespace thermo::hw
