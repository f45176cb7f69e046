// Intrinsic and extrinsic calibration of the thermal camera against the laser
// scanner with a light-bulb board (Borrmann et al., "Mutual calibration for 3D
// thermal mapping", the paper's ref. [5]): the bulbs are hot blobs in the
// thermal images, and the board is a plane in the scans whose outline gives
// its pose and so the 3D bulb positions. Blob centroids (OpenCV connected
// components, intensity-weighted) are matched to the projected bulbs of the
// initial guess, cv::calibrateCamera initialises intrinsics and distortion,
// and Ceres jointly refines intrinsics, distortion and T_head_camera on the
// reprojection of the scan-measured bulbs.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "thermo/hw/dataset.h"

namespace thermo::hw {

// The board: rows × cols bulbs on a square grid, centred on a rectangular
// panel. Board frame: origin at the grid centre, x along a row (cols bulbs),
// y along a column, z the panel normal.
struct BoardGeometry {
  int rows = 5;
  int cols = 6;
  double spacing_m = 0.10;
  double width_m = 0.80;   // panel extent along x
  double height_m = 0.66;  // panel extent along y (≠ width, so the outline has an orientation)
  double bulb_radius_m = 0.015;
};

// Bulb centres in the board frame, row-major (row 0 at y < 0).
std::vector<Eigen::Vector3d> BulbPositionsBoard(const BoardGeometry& board);

struct CalibrationOptions {
  BoardGeometry board;
  CameraCalibration initial;      // datasheet guess: lens focal length, centred principal point
  double blob_contrast_k = 10.0;  // a blob pixel is this much hotter than the image median
  int min_bulbs_per_view = 20;    // views with fewer matched bulbs are dropped
  double huber_px = 1.0;          // robust loss scale of the Ceres refinement
  bool refine_distortion = true;  // k1 k2 p1 p2 (k3 stays 0: too few points to fix it)
  // Refine the tangential terms p1 p2 too (with refine_distortion). Off
  // by default: a lens' decentring is tiny (|p| ~ 1e-4, < 0.05 px here), and free
  // p1 p2 trade against the principal point and the mount rotation, which the
  // narrow lenses barely separate; they stay at the initial guess's.
  bool refine_tangential = false;
  int max_iterations = 200;
  // Prior on the principal point: σ in pixels around the initial guess (0 = none).
  // A principal point shift δ and a mount rotation δ/fx move the image alike
  // but for the perspective term (∝ x² across the field); the default board
  // session (24 poses spread over the whole image, fixed tangential terms)
  // separates them, and a prior centred on the image centre only biases the
  // split (worst of 8 cameras, 23° lens: 0.86 px without, 1.16 px with σ = 5).
  double principal_prior_px = 0.0;
  // Estimate CameraCalibration::temperature_offset_k from the views'
  // contact-thermometer references (BoardView::reference_c). Views without a
  // reference are skipped; with none at all the offset stays at initial's.
  bool estimate_offset = true;
};

// What one board view yielded.
struct BoardDetection {
  bool ok = false;
  std::string failure;
  std::vector<Eigen::Vector2d> blobs_uv;       // matched blob centroids (pixels)
  std::vector<Eigen::Vector3d> bulbs_scanner;  // the matched bulbs from the scan, scanner frame
  std::vector<Eigen::Vector3d> bulbs_board;    // the same bulbs in the board frame
  Eigen::Isometry3d T_scanner_board = Eigen::Isometry3d::Identity();
  double plane_rms_m = 0.0;  // scan points' RMS distance from the fitted board plane
};

struct CalibrationResult {
  bool ok = false;
  std::string failure;
  CameraCalibration calibration;
  double opencv_rms_px = 0.0;  // cv::calibrateCamera's RMS (initialisation)
  double rms_px = 0.0;         // final RMS reprojection error of the scan-measured bulbs
  int views_used = 0;
  std::vector<BoardDetection> detections;  // one per input view
  // The temperature reference (calibration.temperature_offset_k is the
  // mean of the samples' image − reference differences within a robust gate
  // around their median).
  int offset_views = 0;          // views with a reference that gave samples
  int offset_samples = 0;        // panel pixels used
  double offset_spread_k = 0.0;  // median absolute deviation of the differences
};

// Blob centroids (pixels) of the hot bulbs in a thermal image: connected
// components of pixels hotter than median + blob_contrast_k locate the bulbs;
// each centroid is then the first moment of the excess over the local panel
// level (median of a ring around the blob) in a window sized to stay clear of
// the neighbouring bulbs, which is unbiased for partially covered pixels.
// False with *error when fewer than one blob is found.
bool DetectBulbBlobs(const ThermalImage& image, const CalibrationOptions& options,
                     std::vector<Eigen::Vector2d>* blobs_uv, std::string* error);

// Pose of the board in a scan cropped to it: PCA plane, then the in-plane
// rotation of the minimum-area bounding rectangle, centre at the rectangle's
// centre; z points towards the scanner. Needs ≥ 50 points.
bool FitBoardInScan(const ScanFrame& scan, const BoardGeometry& board,
                    Eigen::Isometry3d* T_scanner_board, double* plane_rms_m, std::string* error);

// Calibrates from board views (≥ 3 usable ones). Deterministic. With
// options.estimate_offset, the camera's temperature offset is the robust mean over
// views with a reference of (image − reference_c) at the panel's cell centres
// (midway between four bulbs), located through the estimated calibration and
// the scan's board pose.
CalibrationResult CalibrateCamera(const std::vector<BoardView>& views,
                                  const CalibrationOptions& options);

// Errors of an estimated calibration against a reference (the calibration metrics).
struct CalibrationErrors {
  double focal_px = 0.0;            // max(|Δfx|, |Δfy|)
  double principal_px = 0.0;        // |Δ(cx, cy)|
  double translation_m = 0.0;       // |Δt| of T_head_camera
  double rotation_deg = 0.0;        // angle of R_estimated⁻¹·R_reference
  double offset_k = 0.0;            // |Δ temperature_offset_k|
  double max_pixel_shift_px = 0.0;  // largest reprojection difference over a grid of pixels at 3 m
};
CalibrationErrors CompareCalibrations(const CameraCalibration& estimated,
                                      const CameraCalibration& reference);

// A datasheet calibration: focal lengths from the lens' fields of view
// ("23x17" = 23°×17°), principal point at the image centre, no distortion, the
// camera looking along head +x mounted mount_height_m above the optical centre.
bool NominalCalibration(const std::string& lens, int width, int height, double mount_height_m,
                        CameraCalibration* calibration, std::string* error);

}  // namespace thermo::hw
