// Pinhole projection with OpenCV's five-coefficient distortion model.
#include "thermo/hw/camera_projection.h"

#include <array>

namespace thermo::hw {

Eigen::Vector2d Distort(const std::array<double, 5>& d, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  return Eigen::Vector2d(xd, yd);
}

bool ProjectPoint(const CameraCalibration& calibration, const Eigen::Vector3d& p_camera,
                  Eigen::Vector2d* uv, double min_z) {
  if (!(p_camera.z() > min_z)) return false;
  const Eigen::Vector2d xy(p_camera.x() / p_camera.z(), p_camera.y() / p_camera.z());
  const Eigen::Vector2d d = Distort(calibration.distortion, xy);
  const Eigen::Matrix3d& K = calibration.K;
  *uv = Eigen::Vector2d(K(0, 0) * d.x() + K(0, 1) * d.y() + K(0, 2), K(1, 1) * d.y() + K(1, 2));
  return true;
}

Eigen::Vector2d Undistort(const std::array<double, 5>& d, const Eigen::Vector2d& xy_distorted,
                          int iterations) {
  Eigen::Vector2d xy = xy_distorted;
  for (int i = 0; i < iterations; ++i) {
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dx = 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
    const double dy = d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
    xy = Eigen::Vector2d((xy_distorted.x() - dx) / radial, (xy_distorted.y() - dy) / radial);
  }
  return xy;
}

Eigen::Vector3d PixelRay(const CameraCalibration& calibration, const Eigen::Vector2d& uv) {
  const Eigen::Matrix3d& K = calibration.K;
  const double yd = (uv.y() - K(1, 2)) / K(1, 1);
  const double xd = (uv.x() - K(0, 2) - K(0, 1) * yd) / K(0, 0);
  const Eigen::Vector2d xy = Undistort(calibration.distortion, Eigen::Vector2d(xd, yd));
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

}  // namespace thermo::hw
