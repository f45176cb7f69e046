// The analytic box-room test double of the devices (synthetic_devices.h).
#include "thermo/hw/synthetic_devices.h"

#include <cmath>
#include <limits>

#include "thermo/hw/camera_projection.h"

namespace thermo::hw::synthetic {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool HasObstacle(const BoxRoom& room) {
  return (room.obstacle_max - room.obstacle_min).minCoeff() > 0.0;
}

}  // namespace

double Temperature(const BoxRoom& room, const Eigen::Vector3d& p) {
  const double base =
      15.0 + 2.0 * std::sin(0.7 * p.x()) + 1.5 * std::cos(0.9 * p.y()) + 0.8 * p.z();
  if (HasObstacle(room) && (p.array() >= room.obstacle_min.array() - 1e-4).all() &&
      (p.array() <= room.obstacle_max.array() + 1e-4).all())
    return base + 12.0;
  return base;
}

double CastRay(const BoxRoom& room, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t = std::min(t, (room.max_corner[a] - o[a]) / d[a]);
    if (d[a] < 0) t = std::min(t, (room.min_corner[a] - o[a]) / d[a]);
  }
  if (HasObstacle(room)) {  // slab test
    double t_enter = -std::numeric_limits<double>::infinity();
    double t_exit = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        if (o[a] < room.obstacle_min[a] || o[a] > room.obstacle_max[a]) t_exit = -1.0;
        continue;
      }
      double t0 = (room.obstacle_min[a] - o[a]) / d[a], t1 = (room.obstacle_max[a] - o[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      t_enter = std::max(t_enter, t0);
      t_exit = std::min(t_exit, t1);
    }
    if (t_enter <= t_exit && t_enter > 0.0) t = std::min(t, t_enter);
  }
  return t;
}

namespace {

class Scanner final : public LaserScanner {
 public:
  explicit Scanner(const SyntheticStation* station) : station_(station) {
    settings_.step_deg = station->scan_step_deg;
  }
  bool Configure(const ScannerSettings& settings, std::string* error) override {
    if (!(settings.step_deg > 0.0) || !(settings.elevation_min_deg < settings.elevation_max_deg) ||
        settings.elevation_min_deg < -90.0 || settings.elevation_max_deg > 90.0) {
      *error =
          "scanner settings need step_deg > 0 and -90 <= elevation_min_deg < "
          "elevation_max_deg <= 90";
      return false;
    }
    settings_ = settings;
    return true;
  }
  bool Scan(ScanFrame* frame, std::string*) override {
    *frame = ScanFrame();
    const double step = settings_.step_deg;
    frame->rows = static_cast<std::uint32_t>(
        std::floor((settings_.elevation_max_deg - settings_.elevation_min_deg) / step + 1e-9) + 1);
    frame->cols = static_cast<std::uint32_t>(std::lround(360.0 / step));
    const Eigen::Isometry3d& T = station_->T_data_scanner;
    for (std::uint32_t r = 0; r < frame->rows; ++r) {
      const double el = (settings_.elevation_max_deg - r * step) * kPi / 180.0;
      for (std::uint32_t c = 0; c < frame->cols; ++c) {
        const double az = c * step * kPi / 180.0;
        const Eigen::Vector3d dir_scanner(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                          std::sin(el));
        const double t = CastRay(station_->room, T.translation(), T.linear() * dir_scanner);
        if (!std::isfinite(t)) continue;
        frame->points_scanner.push_back((dir_scanner * t).cast<float>());
        frame->reflectance.push_back(static_cast<float>(0.4 + 0.1 * std::sin(3.0 * az)));
        frame->row.push_back(r);
        frame->col.push_back(c);
      }
    }
    frame->timestamp_start_s = 0.0;
    frame->timestamp_end_s = static_cast<double>(frame->rows) * frame->cols / 122000.0;
    return true;
  }

 private:
  const SyntheticStation* station_;
  ScannerSettings settings_;
};

class Camera final : public ThermalCamera {
 public:
  Camera(const SyntheticStation* station, const ScannerHead* head)
      : station_(station), head_(head) {}
  bool Grab(ThermalImage* image, std::string*) override {
    const CameraCalibration& calib = station_->calibration;
    const Eigen::Isometry3d T_data_camera =
        station_->T_data_scanner * Eigen::AngleAxisd(head_->Angle(), Eigen::Vector3d::UnitZ()) *
        calib.T_head_camera;
    image->width = calib.width;
    image->height = calib.height;
    image->head_angle_rad = head_->Angle();
    image->timestamp_s = 100.0 + frames_++ * 0.5;
    const std::size_t n = static_cast<std::size_t>(calib.width) * calib.height;
    image->raw.resize(n);
    image->celsius.resize(n);
    for (int v = 0; v < calib.height; ++v)
      for (int u = 0; u < calib.width; ++u) {
        const Eigen::Vector3d ray_data =
            T_data_camera.linear() * PixelRay(calib, Eigen::Vector2d(u, v));
        const double t = CastRay(station_->room, T_data_camera.translation(), ray_data);
        const double celsius =
            Temperature(station_->room, T_data_camera.translation() + t * ray_data);
        const std::size_t i = static_cast<std::size_t>(v) * calib.width + u;
        image->raw[i] = static_cast<std::uint16_t>(std::lround(10.0 * celsius + 1000.0));
        image->celsius[i] = DecodeOptrisRaw(image->raw[i]);
      }
    return true;
  }

 private:
  const SyntheticStation* station_;
  const ScannerHead* head_;
  int frames_ = 0;
};

class Poses final : public PoseSource {
 public:
  explicit Poses(const SyntheticStation* station) : station_(station) {}
  bool Odometry(int, Eigen::Isometry3d* T_data_scanner, std::string*) override {
    *T_data_scanner = station_->T_data_scanner;
    return true;
  }

 private:
  const SyntheticStation* station_;
};

}  // namespace

SyntheticDevices::SyntheticDevices(const SyntheticStation& station) : station_(station) {
  auto head = std::make_unique<ExactHead>();
  scanner_ = std::make_unique<Scanner>(&station_);
  camera_ = std::make_unique<Camera>(&station_, head.get());
  poses_ = std::make_unique<Poses>(&station_);
  head_ = std::move(head);
}

CameraCalibration TestCalibration() {
  CameraCalibration calib;
  calib.width = 160;
  calib.height = 120;
  // 23°×17° lens: fx = 80 / tan(11.5°).
  const double fx = 80.0 / std::tan(11.5 * kPi / 180.0);
  const double fy = 60.0 / std::tan(8.5 * kPi / 180.0);
  calib.K << fx, 0.0, 80.3, 0.0, fy, 59.6, 0.0, 0.0, 1.0;
  calib.distortion = {-0.12, 0.08, 0.001, -0.0008, 0.0};
  // Camera looking along the head's x axis: camera z = head x, camera x = −head y,
  // camera y = −head z; mounted 10 cm above and 5 cm beside the optical centre.
  Eigen::Matrix3d R_head_camera;
  R_head_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  calib.T_head_camera.linear() = R_head_camera;
  calib.T_head_camera.translation() = Eigen::Vector3d(0.02, 0.05, 0.10);
  return calib;
}

}  // namespace thermo::hw::synthetic
