// The simulated light-bulb board session (sim_backend.h): board poses in front
// of the camera, a fine scan of the board by ray–plane intersection on the
// scanner's angular grid, thermal images through the true camera model, and
// the panel's contact-thermometer reading (the camera offset's reference).
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "thermo/hw/sim/sim_backend.h"
#include "thermo/sim/scanner.h"

namespace thermo::hw::simbackend {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kBoardPurpose = 4;

Eigen::Isometry3d Rz(double angle) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// Temperature of the board scene along a camera-frame ray (panel at panel_c).
double SceneTemperature(const BoardSessionOptions& options, double panel_c,
                        const Eigen::Isometry3d& T_board_camera,
                        const std::vector<Eigen::Vector3d>& bulbs, const Eigen::Vector3d& ray) {
  const Eigen::Vector3d origin_board = T_board_camera.translation();
  const Eigen::Vector3d dir_board = T_board_camera.linear() * ray;
  if (std::abs(dir_board.z()) < 1e-12) return options.background_c;
  const double t = -origin_board.z() / dir_board.z();
  if (t <= 0) return options.background_c;
  const Eigen::Vector3d p = origin_board + t * dir_board;
  if (std::abs(p.x()) > 0.5 * options.board.width_m ||
      std::abs(p.y()) > 0.5 * options.board.height_m)
    return options.background_c;
  for (const Eigen::Vector3d& bulb : bulbs)
    if ((p - bulb).head<2>().norm() < options.board.bulb_radius_m) return options.bulb_c;
  return panel_c;
}

// The session's random streams: rng for poses, pixel and range noise;
// reference_rng for the panel drift and the thermometer (a separate stream
// keeps the poses). One normal distribution serves both streams, as its
// cached second value links consecutive draws.
struct SessionRandom {
  std::mt19937_64 rng;
  std::mt19937_64 reference_rng;
  std::uniform_real_distribution<double> unit{-1.0, 1.0};
  std::normal_distribution<double> normal{0.0, 1.0};
};

// Board pose of view v in the camera frame (the procedure an operator follows
// with the board on a stand): three distances in turn, from as near as the
// scanner allows to 2.2× that; the pattern centre stratified over the four
// quadrants of the image out to 95 % of what keeps the whole grid in view,
// so the bulbs cover the whole field (separates principal point from the
// mount rotation and tangential distortion); the board turned 26–46° away
// from the camera about a random in-plane axis (20–37° at the far distance,
// where foreshortened bulbs would merge), rolled up to 10°. Depth spread
// separates focal length from the translation along the optical axis.
// Draws six values from random->rng.
Eigen::Isometry3d BoardPoseInCamera(const sim::CameraModel& camera, const sim::ScannerSpec& scanner,
                                    const BoardSessionOptions& options, int v,
                                    SessionRandom* random) {
  auto unit = [&] { return random->unit(random->rng); };
  const double half_pattern = 0.5 * (options.board.cols - 1) * options.board.spacing_m;
  const double half_fov_x = std::atan(0.5 * camera.width / camera.fx);
  const double half_fov_y = std::atan(0.5 * camera.height / camera.fy);
  const double half_pattern_y = 0.5 * (options.board.rows - 1) * options.board.spacing_m;
  const double fit = std::max(1.3 * half_pattern / std::tan(0.8 * half_fov_x),
                              1.3 * half_pattern_y / std::tan(0.8 * half_fov_y));
  const double near = std::max({1.8, fit, scanner.min_range_m + 0.3});
  const int level = v % 3;
  const double kLevels[3] = {1.0, 1.5, 2.2};
  const double distance = near * kLevels[level] * (1.0 + 0.05 * unit());
  const double margin_x = std::max(0.0, half_fov_x - std::atan(1.3 * half_pattern / distance));
  const double margin_y = std::max(0.0, half_fov_y - std::atan(1.3 * half_pattern / distance));
  const int quadrant = (v / 3) % 4;
  const double sx = quadrant & 1 ? 1.0 : -1.0, sy = quadrant & 2 ? 1.0 : -1.0;
  const double ax = 0.95 * margin_x * sx * (0.3 + 0.35 * (1.0 + unit()));
  const double ay = 0.95 * margin_y * sy * (0.3 + 0.35 * (1.0 + unit()));
  Eigen::Matrix3d R_facing;
  R_facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // board x = camera x, board z = −camera z
  const double tilt_axis = kPi * unit();
  const double tilt = level < 2 ? 0.45 + 0.17 * (1.0 + unit()) : 0.35 + 0.15 * (1.0 + unit());
  const Eigen::Matrix3d R_tilt =
      (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(tilt_axis), std::sin(tilt_axis), 0.0)) *
       Eigen::AngleAxisd(0.17 * unit(), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
  T_camera_board.linear() = R_tilt * R_facing;
  T_camera_board.translation() = distance * Eigen::Vector3d(std::tan(ax), std::tan(ay), 1.0);
  return T_camera_board;
}

// Renders *image (sizes, pixels; head angle and timestamp are the caller's)
// of the board at T_camera_board through the true camera: supersampled
// scene, camera offset, NETD noise from random->rng, Optris encoding.
void RenderBoardImage(const sim::CameraModel& camera, const BoardSessionOptions& options,
                      double panel_c, const Eigen::Isometry3d& T_camera_board,
                      const std::vector<Eigen::Vector3d>& bulbs, SessionRandom* random,
                      ThermalImage* image) {
  image->width = camera.width;
  image->height = camera.height;
  const Eigen::Isometry3d T_board_camera = T_camera_board.inverse(Eigen::Isometry);
  const int s = options.supersample;
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  image->raw.resize(pixels);
  image->celsius.resize(pixels);
  for (int pv = 0; pv < camera.height; ++pv)
    for (int pu = 0; pu < camera.width; ++pu) {
      double sum = 0;
      for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j) {
          const double u = pu - 0.5 + (j + 0.5) / s, w = pv - 0.5 + (i + 0.5) / s;
          sum += SceneTemperature(options, panel_c, T_board_camera, bulbs,
                                  sim::PixelRay(camera, u, w));
        }
      double celsius = sum / (s * s) + camera.offset_k;
      if (camera.noise) celsius += camera.netd_k * random->normal(random->rng);
      const std::size_t index = static_cast<std::size_t>(pv) * camera.width + pu;
      image->raw[index] = sim::EncodeOptris(celsius);
      image->celsius[index] = DecodeOptrisRaw(image->raw[index]);
    }
}

// Scan of the board at T_scanner_board: the grid (of the scanner spec fine)
// near the board's azimuth, board returns only, range noise from random->rng.
ScanFrame ScanBoard(const sim::ScanGrid& grid, const sim::ScannerSpec& fine,
                    const BoardSessionOptions& options, const Eigen::Isometry3d& T_scanner_board,
                    SessionRandom* random) {
  ScanFrame scan;
  const Eigen::Isometry3d T_board_scanner = T_scanner_board.inverse(Eigen::Isometry);
  const Eigen::Vector3d centre = T_scanner_board.translation();
  const double centre_azimuth = std::atan2(centre.y(), centre.x());
  const double reach = std::atan(0.8 * options.board.width_m / centre.head<2>().norm()) + 0.02;
  for (std::uint32_t r = 0; r < grid.rows; ++r)
    for (std::uint32_t c = 0; c < grid.cols; ++c) {
      const double azimuth = c * grid.azimuth_step_rad;
      const double diff = std::remainder(azimuth - centre_azimuth, 2.0 * kPi);
      if (std::abs(diff) > reach) continue;
      const Eigen::Vector3d dir = sim::ScanDirection(grid, r, c);
      const Eigen::Vector3d dir_board = T_board_scanner.linear() * dir;
      const Eigen::Vector3d origin_board = T_board_scanner.translation();
      if (std::abs(dir_board.z()) < 1e-9) continue;
      const double t = -origin_board.z() / dir_board.z();
      if (t <= fine.min_range_m) continue;
      const Eigen::Vector3d p = origin_board + t * dir_board;
      if (std::abs(p.x()) > 0.5 * options.board.width_m ||
          std::abs(p.y()) > 0.5 * options.board.height_m)
        continue;
      const double range =
          t + (fine.noise ? fine.range_noise_m * random->normal(random->rng) : 0.0);
      scan.points_scanner.push_back((range * dir).cast<float>());
      scan.reflectance.push_back(0.8f);
      scan.row.push_back(r);
      scan.col.push_back(c);
    }
  scan.rows = grid.rows;
  scan.cols = grid.cols;
  return scan;
}

}  // namespace

CameraCalibration DatasheetCalibration(const sim::CameraSpec& spec) {
  CameraCalibration calib;
  std::string error;
  if (!NominalCalibration(spec.lens, 160, 120, 0.12, &calib, &error))
    throw std::invalid_argument(error);
  return calib;
}

BoardSession SimulateBoardSession(const sim::CameraModel& camera, const sim::ScannerSpec& scanner,
                                  const BoardSessionOptions& options, std::uint64_t seed) {
  if (options.views < 1 || options.supersample < 1 || !(options.scan_step_deg > 0))
    throw std::invalid_argument(
        "BoardSessionOptions: views, supersample and scan_step_deg must be > 0");
  BoardSession session;
  // The panel's temperature drifts between views (the bulbs warm it); a contact
  // thermometer reads it with its own error.
  SessionRandom random{std::mt19937_64(DeriveSeed(seed, kBoardPurpose)),
                       std::mt19937_64(DeriveSeed(seed, kBoardPurpose, 1))};
  const std::vector<Eigen::Vector3d> bulbs = BulbPositionsBoard(options.board);
  sim::ScannerSpec fine = scanner;
  fine.step_deg = options.scan_step_deg;
  const sim::ScanGrid grid = sim::MakeScanGrid(fine);
  for (int v = 0; v < options.views; ++v) {
    const double head_angle = sim::HeadAngle(camera, v % std::max(1, camera.images_per_turn));
    const Eigen::Isometry3d T_camera_board =
        BoardPoseInCamera(camera, scanner, options, v, &random);
    const Eigen::Isometry3d T_scanner_board =
        Rz(head_angle) * camera.T_head_camera * T_camera_board;
    session.T_scanner_board_true.push_back(T_scanner_board);
    BoardView view;
    const double panel_c =
        options.board_c + options.panel_drift_k * random.unit(random.reference_rng);
    view.reference_c = panel_c + options.thermometer_sigma_k * random.normal(random.reference_rng);
    // Thermal image through the true camera.
    view.image.head_angle_rad = head_angle;
    view.image.timestamp_s = 10.0 * v;
    RenderBoardImage(camera, options, panel_c, T_camera_board, bulbs, &random, &view.image);
    // Scan of the board: the scanner's grid at the fine step, board returns only.
    view.scan = ScanBoard(grid, fine, options, T_scanner_board, &random);
    session.views.push_back(std::move(view));
  }
  return session;
}

}  // namespace thermo::hw::simbackend
