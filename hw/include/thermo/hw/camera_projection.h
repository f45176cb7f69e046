// Pinhole projection with OpenCV's distortion model (k1 k2 p1 p2 k3), written
// out so hw needs no cv::Mat per point; tested against cv::projectPoints.
#pragma once

#include <Eigen/Core>

#include "thermo/hw/dataset.h"

namespace thermo::hw {

// Pixel (u, v) of a point in the camera frame (OpenCV: x right, y down, z
// forward), pixel centres at integer coordinates as in OpenCV. Returns false when
// z ≤ min_z (behind or too close). K may have a skew term K(0,1).
bool ProjectPoint(const CameraCalibration& calibration, const Eigen::Vector3d& p_camera,
                  Eigen::Vector2d* uv, double min_z = 1e-6);

// Distorted normalized coordinates of undistorted (x, y) = (X/Z, Y/Z).
Eigen::Vector2d Distort(const std::array<double, 5>& distortion, const Eigen::Vector2d& xy);

// Inverse of Distort by fixed-point iteration (as cv::undistortPoints): the
// undistorted normalized coordinates whose distortion is xy_distorted.
Eigen::Vector2d Undistort(const std::array<double, 5>& distortion,
                          const Eigen::Vector2d& xy_distorted, int iterations = 20);

// Unit ray in the camera frame through pixel (u, v).
Eigen::Vector3d PixelRay(const CameraCalibration& calibration, const Eigen::Vector2d& uv);

}  // namespace thermo::hw
