// Thermal camera calibration with the light-bulb board (calibration.h): blob
// centroids, board pose from the scan, matching through the initial guess,
// cv::calibrateCamera initialisation and a joint Ceres refinement of
// intrinsics, distortion and T_head_camera (Borrmann et al., the paper's [5]).
#include "thermo/hw/calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "thermo/hw/camera_projection.h"

namespace thermo::hw {

namespace {

// OpenCV's own thread pool off for the whole process, set once before main():
// thermo parallelizes rooms and rows itself over fixed chunks, and a second
// pool inside cv::connectedComponentsWithStats / cv::calibrateCamera would make
// results depend on scheduling (a bit-identity test of two calibrations of the
// same views once differed in the last bits under load).
[[maybe_unused]] const bool kOpenCvSerial = [] {
  cv::setNumThreads(0);
  return true;
}();

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d Rz(double angle) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// Reprojection of a head-frame point through intrinsics, distortion and the mount.
struct BulbReprojection {
  BulbReprojection(const Eigen::Vector3d& p_head, const Eigen::Vector2d& uv)
      : p_head_(p_head), uv_(uv) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* distortion, const T* rotation, const T* translation,
                  T* residual) const {
    // p_camera = R_head_cameraᵀ · (p_head − t_head_camera).
    const T d[3] = {T(p_head_.x()) - translation[0], T(p_head_.y()) - translation[1],
                    T(p_head_.z()) - translation[2]};
    const T inverse_rotation[3] = {-rotation[0], -rotation[1], -rotation[2]};
    T p[3];
    ceres::AngleAxisRotatePoint(inverse_rotation, d, p);
    const T x = p[0] / p[2], y = p[1] / p[2];
    const T r2 = x * x + y * y;
    const T radial = T(1.0) + r2 * (distortion[0] + r2 * (distortion[1] + r2 * distortion[4]));
    const T xd =
        x * radial + T(2.0) * distortion[2] * x * y + distortion[3] * (r2 + T(2.0) * x * x);
    const T yd =
        y * radial + distortion[2] * (r2 + T(2.0) * y * y) + T(2.0) * distortion[3] * x * y;
    residual[0] = intrinsics[0] * xd + intrinsics[2] - T(uv_.x());
    residual[1] = intrinsics[1] * yd + intrinsics[3] - T(uv_.y());
    return true;
  }

  Eigen::Vector3d p_head_;
  Eigen::Vector2d uv_;
};

// Gaussian prior on the principal point (cx, cy) around a guess, σ in pixels.
struct PrincipalPrior {
  PrincipalPrior(const Eigen::Vector2d& guess, double sigma_px) : guess_(guess), sigma_(sigma_px) {}
  template <typename T>
  bool operator()(const T* intrinsics, T* residual) const {
    residual[0] = (intrinsics[2] - T(guess_.x())) / T(sigma_);
    residual[1] = (intrinsics[3] - T(guess_.y())) / T(sigma_);
    return true;
  }
  Eigen::Vector2d guess_;
  double sigma_;
};

// The 2D offset o maximising the number of predicted points with a blob within
// gate_px of p + o, over the candidates o = blob − predicted (ties: the
// smallest |o|). Brute force: 30 bulbs × a few dozen blobs.
Eigen::Vector2d GridOffset(const std::vector<Eigen::Vector2d>& predicted,
                           const std::vector<Eigen::Vector2d>& blobs, double gate_px) {
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  int best_count = -1;
  const double gate2 = gate_px * gate_px;
  for (const Eigen::Vector2d& p : predicted)
    for (const Eigen::Vector2d& b : blobs) {
      const Eigen::Vector2d offset = b - p;
      int count = 0;
      for (const Eigen::Vector2d& q : predicted) {
        const Eigen::Vector2d shifted = q + offset;
        for (const Eigen::Vector2d& c : blobs)
          if ((c - shifted).squaredNorm() < gate2) {
            ++count;
            break;
          }
      }
      if (count > best_count ||
          (count == best_count && offset.squaredNorm() < best.squaredNorm())) {
        best_count = count;
        best = offset;
      }
    }
  return best;
}

// Mean of rigid transforms: translation mean, rotation by the normalized
// quaternion mean (signs aligned with the first).
Eigen::Isometry3d MeanTransform(const std::vector<Eigen::Isometry3d>& transforms) {
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  Eigen::Vector3d t_sum = Eigen::Vector3d::Zero();
  const Eigen::Quaterniond q0(transforms.front().linear());
  for (const Eigen::Isometry3d& T : transforms) {
    Eigen::Quaterniond q(T.linear());
    if (q.coeffs().dot(q0.coeffs()) < 0) q.coeffs() *= -1.0;
    q_sum += q.coeffs();
    t_sum += T.translation();
  }
  Eigen::Quaterniond q_mean;
  q_mean.coeffs() = q_sum.normalized();
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  mean.linear() = q_mean.toRotationMatrix();
  mean.translation() = t_sum / static_cast<double>(transforms.size());
  return mean;
}

// The temperature offset of the camera against the board panel's contact-
// thermometer reference: the panel is sampled at the centres of the bulb grid's
// cells (as far from the bulbs as the grid allows), located through the new
// calibration and the scan's board pose; one sample per cell, the nearest
// pixel, when it lies clear of the bulbs.
void EstimateOffset(const std::vector<BoardView>& views, const std::vector<int>& used,
                    const CalibrationOptions& options, CalibrationResult* result) {
  CameraCalibration& calib = result->calibration;
  const BoardGeometry& board = options.board;
  std::vector<Eigen::Vector3d> cells_board;
  for (int r = 0; r + 1 < board.rows; ++r)
    for (int c = 0; c + 1 < board.cols; ++c)
      cells_board.emplace_back((c + 0.5 - 0.5 * (board.cols - 1)) * board.spacing_m,
                               (r + 0.5 - 0.5 * (board.rows - 1)) * board.spacing_m, 0.0);
  const double clearance_m = std::sqrt(0.5) * board.spacing_m - board.bulb_radius_m;
  std::vector<double> differences;
  for (int v : used) {
    const BoardView& view = views[static_cast<std::size_t>(v)];
    if (!std::isfinite(view.reference_c)) continue;
    const BoardDetection& d = result->detections[static_cast<std::size_t>(v)];
    const Eigen::Isometry3d T_camera_board =
        (Rz(view.image.head_angle_rad) * calib.T_head_camera).inverse(Eigen::Isometry) *
        d.T_scanner_board;
    const std::size_t before = differences.size();
    for (const Eigen::Vector3d& cell : cells_board) {
      const Eigen::Vector3d p_camera = T_camera_board * cell;
      Eigen::Vector2d uv;
      if (!ProjectPoint(calib, p_camera, &uv)) continue;
      // Pixels per metre on the board at this depth (focal length over depth).
      const double px_per_m = std::min(calib.K(0, 0), calib.K(1, 1)) / p_camera.z();
      // The nearest pixel (up to 0.71 px off, reaching 0.71 px further) stays
      // 0.5 px clear of the bulbs.
      if (clearance_m * px_per_m < 2.0) continue;
      const int u = static_cast<int>(std::lround(uv.x()));
      const int w = static_cast<int>(std::lround(uv.y()));
      if (u < 0 || w < 0 || u >= view.image.width || w >= view.image.height) continue;
      differences.push_back(view.image.celsius[static_cast<std::size_t>(w) * view.image.width + u] -
                            view.reference_c);
    }
    if (differences.size() > before) ++result->offset_views;
  }
  result->offset_samples = static_cast<int>(differences.size());
  if (differences.empty()) return;
  auto median = [](std::vector<double> values) {
    const std::size_t m = values.size();
    std::sort(values.begin(), values.end());
    return m % 2 ? values[m / 2] : 0.5 * (values[m / 2 - 1] + values[m / 2]);
  };
  // A median of 0.1 K-quantized values is itself quantized; the mean of the
  // inliers around it is not (the camera noise dithers the steps).
  const double centre = median(differences);
  std::vector<double> deviations;
  for (double e : differences) deviations.push_back(std::abs(e - centre));
  result->offset_spread_k = median(deviations);
  const double gate = std::max(0.3, 4.0 * 1.4826 * result->offset_spread_k);
  double sum = 0.0;
  int inliers = 0;
  for (double e : differences)
    if (std::abs(e - centre) <= gate) {
      sum += e;
      ++inliers;
    }
  calib.temperature_offset_k = sum / inliers;
}

// The outline samples of the board's scan (see RefineOutline) in the plane
// coordinates; empty without the scan's row/col indices.
std::vector<Eigen::Vector2d> OutlineSamples(const ScanFrame& scan, const Eigen::Vector3d& normal,
                                            double plane_offset, const Eigen::Vector3d& mean,
                                            const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  const std::size_t n = scan.points_scanner.size();
  if (scan.row.size() != n || scan.col.size() != n || scan.cols == 0) return {};
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cells(n);
  for (std::size_t i = 0; i < n; ++i)
    cells[i] = {(std::uint64_t{scan.row[i]} << 32) | scan.col[i], static_cast<std::uint32_t>(i)};
  std::sort(cells.begin(), cells.end());
  const long long cols = scan.cols;
  auto find = [&](long long r, long long c) -> long long {
    c = (c % cols + cols) % cols;  // azimuth wraps around
    if (r < 0) return -1;
    const std::uint64_t key = (static_cast<std::uint64_t>(r) << 32) | static_cast<std::uint64_t>(c);
    const auto it = std::lower_bound(cells.begin(), cells.end(),
                                     std::pair<std::uint64_t, std::uint32_t>{key, 0});
    return it != cells.end() && it->first == key ? static_cast<long long>(it->second) : -1;
  };
  auto on_plane = [&](const Eigen::Vector3d& direction, Eigen::Vector2d* uv) {
    const double along_normal = normal.dot(direction);
    if (std::abs(along_normal) < 1e-9) return false;
    const Eigen::Vector3d d = direction * (plane_offset / along_normal) - mean;
    *uv = Eigen::Vector2d(d.dot(e1), d.dot(e2));
    return true;
  };
  std::vector<Eigen::Vector2d> samples;
  for (std::size_t i = 0; i < n; ++i) {
    const long long r = scan.row[i], c = scan.col[i];
    const Eigen::Vector3d here = scan.points_scanner[i].cast<double>().normalized();
    const long long steps[4][2] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}};
    for (const auto& step : steps) {
      if (find(r + step[0], c + step[1]) >= 0) continue;
      const long long opposite = find(r - step[0], c - step[1]);
      if (opposite < 0) continue;
      const Eigen::Vector3d back =
          scan.points_scanner[static_cast<std::size_t>(opposite)].cast<double>().normalized();
      Eigen::Vector2d inside, outside;
      if (!on_plane(here, &inside) || !on_plane(2.0 * here - back, &outside)) continue;
      samples.push_back(0.5 * (inside + outside));
    }
  }
  return samples;
}

// Gauss–Newton of the long × short rectangle (centre, direction) on the
// samples' distances to its nearest side, from *centre and *along; kept only
// when it stays within 2 cm of the start.
void FitOutlineRectangle(const std::vector<Eigen::Vector2d>& samples, double long_side,
                         double short_side, Eigen::Vector2d* centre, Eigen::Vector2d* along) {
  const double half_long = 0.5 * long_side, half_short = 0.5 * short_side;
  double phi = std::atan2(along->y(), along->x());
  Eigen::Vector2d c = *centre;
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    const Eigen::Vector2d a(std::cos(phi), std::sin(phi)), b(-std::sin(phi), std::cos(phi));
    int used = 0;
    for (const Eigen::Vector2d& m : samples) {
      const Eigen::Vector2d d = m - c;
      const double x = d.dot(a), y = d.dot(b);
      const double ex = std::abs(x) - half_long, ey = std::abs(y) - half_short;
      // The side the sample belongs to; corners (near both sides) are ambiguous.
      if (std::abs(ex) < 0.02 && std::abs(ey) < 0.02) continue;
      if (std::min(std::abs(ex), std::abs(ey)) > 0.03) continue;  // not an outline sample
      Eigen::Vector3d J;
      double residual;
      if (std::abs(ex) < std::abs(ey)) {  // a short side: residual |x| − L/2
        const double sign = x >= 0 ? 1.0 : -1.0;
        residual = ex;
        J << -sign * a.x(), -sign * a.y(), sign * y;  // d|x|/d(c, φ): dx/dφ = y
      } else {
        const double sign = y >= 0 ? 1.0 : -1.0;
        residual = ey;
        J << -sign * b.x(), -sign * b.y(), -sign * x;  // dy/dφ = −x
      }
      JtJ += J * J.transpose();
      Jtr += J * residual;
      ++used;
    }
    if (used < 40) return;
    const Eigen::Vector3d delta = JtJ.ldlt().solve(-Jtr);
    if (!delta.allFinite()) return;
    c += delta.head<2>();
    phi += delta.z();
    if (delta.head<2>().norm() < 1e-7 && std::abs(delta.z()) < 1e-8) break;
  }
  // Keep the refinement only when it stayed near the enclosing rectangle.
  if ((c - *centre).norm() > 0.02) return;
  *centre = c;
  *along = Eigen::Vector2d(std::cos(phi), std::sin(phi));
}

// Refines the board outline (centre and long-side direction, in the plane
// coordinates e1 e2 around mean) with the panel's known size: every scan cell on
// the board with a grid neighbour off it (row ± 1 or column ± 1 missing) gives an
// edge sample midway between its ray's and the neighbour's ray's (extrapolated
// from the opposite neighbour) intersections with the plane — unbiased, within
// ± half a scan step of the true edge, where the enclosing rectangle of the
// points lies a step inside and its orientation follows the staircase. Gauss–
// Newton on the samples' distances to the nearest side of a long × short
// rectangle, samples near the corners left out (columns wrap around in
// azimuth). Needs the scan's row/col
// indices; without them (or with fewer than 40 samples) the input is kept.
void RefineOutline(const ScanFrame& scan, const Eigen::Vector3d& normal, double plane_offset,
                   const Eigen::Vector3d& mean, const Eigen::Vector3d& e1,
                   const Eigen::Vector3d& e2, double long_side, double short_side,
                   Eigen::Vector2d* centre, Eigen::Vector2d* along) {
  const std::vector<Eigen::Vector2d> samples =
      OutlineSamples(scan, normal, plane_offset, mean, e1, e2);
  if (samples.size() < 40) return;
  FitOutlineRectangle(samples, long_side, short_side, centre, along);
}

}  // namespace

std::vector<Eigen::Vector3d> BulbPositionsBoard(const BoardGeometry& board) {
  std::vector<Eigen::Vector3d> bulbs;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      bulbs.emplace_back((c - 0.5 * (board.cols - 1)) * board.spacing_m,
                         (r - 0.5 * (board.rows - 1)) * board.spacing_m, 0.0);
  return bulbs;
}

namespace {

// The blobs of pixels hotter than threshold (8-connected), without single
// hot pixels (noise) and blobs touching the border (cut bulbs): each one's
// centroid weighted by the excess over threshold and the half-size of its
// bounding box (pixels), in label order.
void CoarseBlobs(const ThermalImage& image, double threshold, std::vector<Eigen::Vector2d>* coarse,
                 std::vector<int>* extent) {
  cv::Mat mask(image.height, image.width, CV_8UC1);
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u)
      mask.at<std::uint8_t>(v, u) =
          image.celsius[static_cast<std::size_t>(v) * image.width + u] > threshold ? 255 : 0;
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Eigen::Vector3d> sums(static_cast<std::size_t>(count), Eigen::Vector3d::Zero());
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const int label = labels.at<int>(v, u);
      if (label == 0) continue;
      const double w = image.celsius[static_cast<std::size_t>(v) * image.width + u] - threshold;
      sums[static_cast<std::size_t>(label)] += Eigen::Vector3d(w * u, w * v, w);
    }
  for (int label = 1; label < count; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    // Reject single hot pixels (noise) and blobs touching the border (cut bulbs).
    const int left = stats.at<int>(label, cv::CC_STAT_LEFT),
              top = stats.at<int>(label, cv::CC_STAT_TOP);
    const int right = left + stats.at<int>(label, cv::CC_STAT_WIDTH);
    const int bottom = top + stats.at<int>(label, cv::CC_STAT_HEIGHT);
    if (area < 2 || left == 0 || top == 0 || right >= image.width || bottom >= image.height)
      continue;
    const Eigen::Vector3d& s = sums[static_cast<std::size_t>(label)];
    coarse->emplace_back(s.x() / s.z(), s.y() / s.z());
    extent->push_back((std::max(right - left, bottom - top) + 1) / 2);
  }
}

// Refinement of coarse blob b: first moment of the excess over the local panel
// level in a window around the coarse centroid. Thresholded weights pull a small blob's
// centroid towards pixel centres ("pixel locking"); the excess over the
// background is linear in the bulb's coverage of each pixel, so its moment is
// the covered area's centroid as long as the window holds the whole blob.
// The coarse centroid where the window leaves the image or holds no excess.
Eigen::Vector2d RefinedBlob(const ThermalImage& image, const std::vector<Eigen::Vector2d>& coarse,
                            const std::vector<int>& extent, std::size_t b) {
  auto at = [&](int u, int v) {
    return static_cast<double>(image.celsius[static_cast<std::size_t>(v) * image.width + u]);
  };
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t o = 0; o < coarse.size(); ++o)
    if (o != b) nearest = std::min(nearest, (coarse[o] - coarse[b]).norm());
  // The ring (at radius + 1) must stay clear of the neighbours' blobs.
  const int radius =
      std::clamp(std::min(extent[b] + 1, static_cast<int>(std::floor(0.5 * nearest - 1.0))), 1, 6);
  const int cu = static_cast<int>(std::lround(coarse[b].x()));
  const int cv = static_cast<int>(std::lround(coarse[b].y()));
  if (cu - radius - 1 < 0 || cv - radius - 1 < 0 || cu + radius + 1 >= image.width ||
      cv + radius + 1 >= image.height)
    return coarse[b];
  std::vector<double> ring;
  for (int d = -radius - 1; d <= radius + 1; ++d) {
    ring.push_back(at(cu + d, cv - radius - 1));
    ring.push_back(at(cu + d, cv + radius + 1));
    if (std::abs(d) <= radius) {
      ring.push_back(at(cu - radius - 1, cv + d));
      ring.push_back(at(cu + radius + 1, cv + d));
    }
  }
  std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
  const double background = ring[ring.size() / 2];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = cv - radius; v <= cv + radius; ++v)
    for (int u = cu - radius; u <= cu + radius; ++u) {
      const double w = at(u, v) - background;
      sum += Eigen::Vector3d(w * u, w * v, w);
    }
  if (sum.z() > 0) return Eigen::Vector2d(sum.x() / sum.z(), sum.y() / sum.z());
  return coarse[b];
}

}  // namespace

bool DetectBulbBlobs(const ThermalImage& image, const CalibrationOptions& options,
                     std::vector<Eigen::Vector2d>* blobs_uv, std::string* error) {
  blobs_uv->clear();
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  if (image.width <= 0 || image.height <= 0 || image.celsius.size() != pixels) {
    *error = "thermal image has inconsistent size";
    return false;
  }
  std::vector<float> sorted = image.celsius;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double threshold = sorted[sorted.size() / 2] + options.blob_contrast_k;
  std::vector<Eigen::Vector2d> coarse;
  std::vector<int> extent;  // half-size of the blob's bounding box, pixels
  CoarseBlobs(image, threshold, &coarse, &extent);
  for (std::size_t b = 0; b < coarse.size(); ++b)
    blobs_uv->push_back(RefinedBlob(image, coarse, extent, b));
  if (blobs_uv->empty()) {
    *error = "no hot blobs (bulbs) found " + std::to_string(options.blob_contrast_k) +
             " K above the image median";
    return false;
  }
  return true;
}

bool FitBoardInScan(const ScanFrame& scan, const BoardGeometry& board,
                    Eigen::Isometry3d* T_scanner_board, double* plane_rms_m, std::string* error) {
  const std::size_t n = scan.points_scanner.size();
  if (n < 50) {
    *error = "board scan has " + std::to_string(n) + " points; at least 50 are needed";
    return false;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : scan.points_scanner) mean += p.cast<double>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : scan.points_scanner) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance / static_cast<double>(n));
  Eigen::Vector3d normal = solver.eigenvectors().col(0);
  if (normal.dot(mean) > 0) normal = -normal;  // towards the scanner
  const Eigen::Vector3d e1 = solver.eigenvectors().col(2);
  const Eigen::Vector3d e2 = normal.cross(e1);
  std::vector<cv::Point2f> in_plane;
  double sum_sq = 0;
  const double plane_offset = normal.dot(mean);
  for (const Eigen::Vector3f& p : scan.points_scanner) {
    const Eigen::Vector3d q = p.cast<double>();
    sum_sq += (q - mean).dot(normal) * (q - mean).dot(normal);
    // The range noise moves a point along its ray; its direction is exact, so
    // the ray's intersection with the fitted plane is where it hit the board
    // (range noise would otherwise spread the outline by σ·sin(incidence)).
    const double along = normal.dot(q);
    const Eigen::Vector3d d = (std::abs(along) > 1e-9 ? q * (plane_offset / along) : q) - mean;
    in_plane.emplace_back(static_cast<float>(d.dot(e1)), static_cast<float>(d.dot(e2)));
  }
  *plane_rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  const cv::RotatedRect rect = cv::minAreaRect(in_plane);
  cv::Point2f corners[4];
  rect.points(corners);
  const Eigen::Vector2d a(corners[1].x - corners[0].x, corners[1].y - corners[0].y);
  const Eigen::Vector2d b(corners[2].x - corners[1].x, corners[2].y - corners[1].y);
  const Eigen::Vector2d along = (a.norm() >= b.norm() ? a : b).normalized();
  const double long_side = std::max(a.norm(), b.norm()), short_side = std::min(a.norm(), b.norm());
  const double expected_long = std::max(board.width_m, board.height_m);
  const double expected_short = std::min(board.width_m, board.height_m);
  if (std::abs(long_side - expected_long) > 0.1 * expected_long ||
      std::abs(short_side - expected_short) > 0.1 * expected_short) {
    *error = "board outline in the scan is " + std::to_string(long_side) + " x " +
             std::to_string(short_side) + " m, expected " + std::to_string(expected_long) + " x " +
             std::to_string(expected_short) + " m";
    return false;
  }
  Eigen::Vector2d centre_2d(rect.center.x, rect.center.y);
  Eigen::Vector2d along_2d = along;
  RefineOutline(scan, normal, plane_offset, mean, e1, e2, expected_long, expected_short, &centre_2d,
                &along_2d);
  Eigen::Vector3d x_axis = along_2d.x() * e1 + along_2d.y() * e2;
  if (board.height_m > board.width_m) x_axis = normal.cross(x_axis);
  const Eigen::Vector3d centre = mean + centre_2d.x() * e1 + centre_2d.y() * e2;
  T_scanner_board->setIdentity();
  T_scanner_board->linear().col(0) = x_axis;
  T_scanner_board->linear().col(1) = normal.cross(x_axis);
  T_scanner_board->linear().col(2) = normal;
  T_scanner_board->translation() = centre;
  return true;
}

namespace {

// Pairs each predicted bulb with its mutual-nearest blob closer than 0.4 of
// spacing_px, into detection (blobs_uv, bulbs_board, bulbs_scanner; bulb order).
void MatchBulbs(const std::vector<Eigen::Vector2d>& predicted,
                const std::vector<Eigen::Vector2d>& blobs,
                const std::vector<Eigen::Vector3d>& bulbs_board, double spacing_px,
                BoardDetection* detection) {
  for (std::size_t j = 0; j < predicted.size(); ++j) {
    std::size_t best = blobs.size();
    double best_d = 1e300;
    for (std::size_t b = 0; b < blobs.size(); ++b) {
      const double d = (blobs[b] - predicted[j]).norm();
      if (d < best_d) {
        best_d = d;
        best = b;
      }
    }
    if (best == blobs.size() || best_d > 0.4 * spacing_px) continue;
    bool mutual = true;
    for (std::size_t k = 0; k < predicted.size() && mutual; ++k)
      mutual = k == j || (blobs[best] - predicted[k]).norm() > best_d;
    if (!mutual) continue;
    detection->blobs_uv.push_back(blobs[best]);
    detection->bulbs_board.push_back(bulbs_board[j]);
    detection->bulbs_scanner.push_back(detection->T_scanner_board * bulbs_board[j]);
  }
}

// Matches the scan-measured bulbs of a board found in scan and image (blobs)
// with the blobs, through the initial guess: ok, or failure with no matches.
void MatchBoardView(const BoardView& view, const std::vector<Eigen::Vector2d>& blobs,
                    const std::vector<Eigen::Vector3d>& bulbs_board,
                    const CalibrationOptions& options, BoardDetection* detection) {
  const CameraCalibration& initial = options.initial;
  // Project the scan-measured bulbs through the initial guess and pair each
  // with its mutual-nearest blob closer than 0.4 of the projected spacing.
  const Eigen::Isometry3d T_camera_scanner =
      (Rz(view.image.head_angle_rad) * initial.T_head_camera).inverse(Eigen::Isometry);
  std::vector<Eigen::Vector2d> predicted(bulbs_board.size());
  bool in_front = true;
  for (std::size_t j = 0; j < bulbs_board.size(); ++j)
    in_front &= ProjectPoint(
        initial, T_camera_scanner * detection->T_scanner_board * bulbs_board[j], &predicted[j]);
  if (!in_front) {
    detection->failure = "board is behind the camera of the initial guess";
    return;
  }
  const double spacing_px = (predicted[1] - predicted[0]).norm();
  // The initial guess's mount and principal point may be off by more than
  // the grid spacing of a distant board: first find the image offset that
  // lines up the most predicted bulbs with blobs (ties: the smallest).
  const Eigen::Vector2d offset = GridOffset(predicted, blobs, 0.3 * spacing_px);
  for (Eigen::Vector2d& uv : predicted) uv += offset;
  MatchBulbs(predicted, blobs, bulbs_board, spacing_px, detection);
  if (static_cast<int>(detection->blobs_uv.size()) < options.min_bulbs_per_view) {
    detection->failure = "only " + std::to_string(detection->blobs_uv.size()) + " of " +
                         std::to_string(bulbs_board.size()) +
                         " bulbs matched between scan and image";
    detection->blobs_uv.clear();
    detection->bulbs_board.clear();
    detection->bulbs_scanner.clear();
  } else {
    detection->ok = true;
  }
}

// The board of one view: its pose in the scan, its blobs in the image and the
// matched bulbs (ok), or the failure.
BoardDetection DetectBoard(const BoardView& view, const std::vector<Eigen::Vector3d>& bulbs_board,
                           const CalibrationOptions& options) {
  BoardDetection detection;
  std::string error;
  std::vector<Eigen::Vector2d> blobs;
  if (view.image.width != options.initial.width || view.image.height != options.initial.height) {
    detection.failure = "image size differs from the calibration's";
  } else if (!FitBoardInScan(view.scan, options.board, &detection.T_scanner_board,
                             &detection.plane_rms_m, &error) ||
             !DetectBulbBlobs(view.image, options, &blobs, &error)) {
    detection.failure = error;
  } else {
    MatchBoardView(view, blobs, bulbs_board, options, &detection);
  }
  return detection;
}

// A matched detection as cv::calibrateCamera's object (board frame) and image points.
void AppendCvPoints(const BoardDetection& detection,
                    std::vector<std::vector<cv::Point3f>>* object_points,
                    std::vector<std::vector<cv::Point2f>>* image_points) {
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (std::size_t j = 0; j < detection.blobs_uv.size(); ++j) {
    object.emplace_back(static_cast<float>(detection.bulbs_board[j].x()),
                        static_cast<float>(detection.bulbs_board[j].y()), 0.0f);
    image.emplace_back(static_cast<float>(detection.blobs_uv[j].x()),
                       static_cast<float>(detection.blobs_uv[j].y()));
  }
  object_points->push_back(std::move(object));
  image_points->push_back(std::move(image));
}

// CalibrateCamera's failure for fewer than 3 usable views, with every failed view's reason.
std::string TooFewViewsFailure(const CalibrationResult& result, std::size_t used,
                               std::size_t views) {
  std::string reasons;
  for (std::size_t v = 0; v < result.detections.size(); ++v)
    if (!result.detections[v].ok)
      reasons += "; view " + std::to_string(v) + ": " + result.detections[v].failure;
  return "calibration needs at least 3 usable board views, got " + std::to_string(used) + " of " +
         std::to_string(views) + reasons;
}

// The jointly refined parameters, as Ceres parameter blocks.
struct CalibrationParameters {
  double intrinsics[4];  // fx fy cx cy
  double distortion[5];  // k1 k2 p1 p2 k3
  double rotation[3];    // angle-axis of T_head_camera
  double translation[3];
};

// cv::calibrateCamera from the initial guess: intrinsics, distortion and board
// poses (rvecs, tvecs per used view) and its RMS into result->opencv_rms_px;
// false with result->failure when OpenCV throws.
bool InitialiseWithOpenCv(const std::vector<std::vector<cv::Point3f>>& object_points,
                          const std::vector<std::vector<cv::Point2f>>& image_points,
                          const CalibrationOptions& options, cv::Mat* K, cv::Mat* dist,
                          std::vector<cv::Mat>* rvecs, std::vector<cv::Mat>* tvecs,
                          CalibrationResult* result) {
  const CameraCalibration& initial = options.initial;
  *K = cv::Mat(3, 3, CV_64F);
  *dist = cv::Mat(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K->at<double>(r, c) = initial.K(r, c);
  for (int i = 0; i < 5; ++i) dist->at<double>(0, i) = initial.distortion[i];
  try {
    result->opencv_rms_px =
        cv::calibrateCamera(object_points, image_points, cv::Size(initial.width, initial.height),
                            *K, *dist, *rvecs, *tvecs,
                            cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3 |
                                (options.refine_tangential ? 0 : cv::CALIB_FIX_TANGENT_DIST));
  } catch (const cv::Exception& e) {
    result->failure = std::string("cv::calibrateCamera failed: ") + e.what();
    return false;
  }
  return true;
}

// The mount from OpenCV's board poses: the mean over the used views of
// T_head_camera = Rz(a)⁻¹ · T_scanner_board · T_camera_board⁻¹.
Eigen::Isometry3d InitialMount(const std::vector<cv::Mat>& rvecs, const std::vector<cv::Mat>& tvecs,
                               const std::vector<int>& used, const std::vector<BoardView>& views,
                               const CalibrationResult& result) {
  std::vector<Eigen::Isometry3d> mounts;
  for (std::size_t i = 0; i < used.size(); ++i) {
    cv::Mat R;
    cv::Rodrigues(rvecs[i], R);
    Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T_camera_board.linear()(r, c) = R.at<double>(r, c);
      T_camera_board.translation()[r] = tvecs[i].at<double>(r);
    }
    const BoardDetection& d = result.detections[static_cast<std::size_t>(used[i])];
    const double angle = views[static_cast<std::size_t>(used[i])].image.head_angle_rad;
    mounts.push_back(Rz(angle).inverse() * d.T_scanner_board * T_camera_board.inverse());
  }
  return MeanTransform(mounts);
}

// The parameter blocks from OpenCV's intrinsics and distortion and the initial mount.
CalibrationParameters StartParameters(const cv::Mat& K, const cv::Mat& dist,
                                      const Eigen::Isometry3d& T_head_camera) {
  CalibrationParameters p{
      {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2)}, {}, {}, {}};
  for (int i = 0; i < 5; ++i) p.distortion[i] = dist.at<double>(0, i);
  const Eigen::AngleAxisd aa(T_head_camera.linear());
  const Eigen::Vector3d aa_vector = aa.axis() * aa.angle();
  for (int i = 0; i < 3; ++i) {
    p.rotation[i] = aa_vector[i];
    p.translation[i] = T_head_camera.translation()[i];
  }
  return p;
}

// Joint Ceres refinement of *p on the scan-measured bulbs of the used views;
// the observations (bulb in the head frame, blob) go to *observations. False
// with result->failure when the solution is not usable.
bool RefineJointly(const std::vector<BoardView>& views, const std::vector<int>& used,
                   const CalibrationOptions& options, CalibrationParameters* p,
                   std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>>* observations,
                   CalibrationResult* result) {
  ceres::Problem problem;
  for (int v : used) {
    const BoardDetection& d = result->detections[static_cast<std::size_t>(v)];
    const Eigen::Isometry3d T_head_scanner =
        Rz(views[static_cast<std::size_t>(v)].image.head_angle_rad).inverse();
    for (std::size_t j = 0; j < d.blobs_uv.size(); ++j) {
      observations->emplace_back(T_head_scanner * d.bulbs_scanner[j], d.blobs_uv[j]);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<BulbReprojection, 2, 4, 5, 3, 3>(
              new BulbReprojection(observations->back().first, observations->back().second)),
          new ceres::HuberLoss(options.huber_px), p->intrinsics, p->distortion, p->rotation,
          p->translation);
    }
  }
  const CameraCalibration& initial = options.initial;
  if (options.principal_prior_px > 0) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PrincipalPrior, 2, 4>(new PrincipalPrior(
            Eigen::Vector2d(initial.K(0, 2), initial.K(1, 2)), options.principal_prior_px)),
        nullptr, p->intrinsics);
  }
  if (options.refine_distortion) {
    problem.SetManifold(p->distortion, options.refine_tangential
                                           ? new ceres::SubsetManifold(5, {4})
                                           : new ceres::SubsetManifold(5, {2, 3, 4}));
  } else {
    problem.SetParameterBlockConstant(p->distortion);
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    result->failure = "Ceres refinement failed: " + summary.BriefReport();
    return false;
  }
  return true;
}

// Intrinsics, distortion and T_head_camera of *calib from the parameter blocks.
void SetCalibration(const CalibrationParameters& p, CameraCalibration* calib) {
  calib->K << p.intrinsics[0], 0.0, p.intrinsics[2], 0.0, p.intrinsics[1], p.intrinsics[3], 0.0,
      0.0, 1.0;
  for (int i = 0; i < 5; ++i) calib->distortion[i] = p.distortion[i];
  const Eigen::Vector3d r(p.rotation[0], p.rotation[1], p.rotation[2]);
  calib->T_head_camera.setIdentity();
  if (r.norm() > 0)
    calib->T_head_camera.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  calib->T_head_camera.translation() =
      Eigen::Vector3d(p.translation[0], p.translation[1], p.translation[2]);
}

// RMS reprojection error (pixels) of the observations through calib.
double ReprojectionRms(
    const CameraCalibration& calib,
    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>>& observations) {
  double sum_sq = 0;
  for (const auto& [p_head, uv] : observations) {
    Eigen::Vector2d predicted;
    ProjectPoint(calib, calib.T_head_camera.inverse() * p_head, &predicted);
    sum_sq += (predicted - uv).squaredNorm();
  }
  return std::sqrt(sum_sq / static_cast<double>(observations.size()));
}

}  // namespace

CalibrationResult CalibrateCamera(const std::vector<BoardView>& views,
                                  const CalibrationOptions& options) {
  CalibrationResult result;
  const CameraCalibration& initial = options.initial;
  const std::vector<Eigen::Vector3d> bulbs_board = BulbPositionsBoard(options.board);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<int> used;
  for (std::size_t v = 0; v < views.size(); ++v) {
    BoardDetection detection = DetectBoard(views[v], bulbs_board, options);
    if (detection.ok) {
      AppendCvPoints(detection, &object_points, &image_points);
      used.push_back(static_cast<int>(v));
    }
    result.detections.push_back(std::move(detection));
  }
  result.views_used = static_cast<int>(used.size());
  if (used.size() < 3) {
    result.failure = TooFewViewsFailure(result, used.size(), views.size());
    return result;
  }
  // OpenCV initialisation of intrinsics and distortion, board poses per view.
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  if (!InitialiseWithOpenCv(object_points, image_points, options, &K, &dist, &rvecs, &tvecs,
                            &result))
    return result;
  CalibrationParameters parameters =
      StartParameters(K, dist, InitialMount(rvecs, tvecs, used, views, result));
  // Joint refinement on the scan-measured bulbs.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> observations;
  if (!RefineJointly(views, used, options, &parameters, &observations, &result)) return result;
  CameraCalibration& calib = result.calibration;
  calib.width = initial.width;
  calib.height = initial.height;
  SetCalibration(parameters, &calib);
  result.rms_px = ReprojectionRms(calib, observations);
  if (!calib.K.allFinite() || parameters.intrinsics[0] <= 0 || parameters.intrinsics[1] <= 0) {
    result.failure = "calibration diverged (non-positive focal length)";
    return result;
  }
  calib.temperature_offset_k = initial.temperature_offset_k;
  if (options.estimate_offset) EstimateOffset(views, used, options, &result);
  result.ok = true;
  return result;
}

CalibrationErrors CompareCalibrations(const CameraCalibration& estimated,
                                      const CameraCalibration& reference) {
  CalibrationErrors errors;
  errors.focal_px = std::max(std::abs(estimated.K(0, 0) - reference.K(0, 0)),
                             std::abs(estimated.K(1, 1) - reference.K(1, 1)));
  errors.principal_px =
      std::hypot(estimated.K(0, 2) - reference.K(0, 2), estimated.K(1, 2) - reference.K(1, 2));
  errors.translation_m =
      (estimated.T_head_camera.translation() - reference.T_head_camera.translation()).norm();
  errors.rotation_deg = Eigen::AngleAxisd(estimated.T_head_camera.linear().transpose() *
                                          reference.T_head_camera.linear())
                            .angle() *
                        180.0 / kPi;
  errors.offset_k = std::abs(estimated.temperature_offset_k - reference.temperature_offset_k);
  // Pixel shift: points 3 m along the reference camera's rays, seen by the estimate.
  for (double u = 0; u < reference.width; u += reference.width / 8.0)
    for (double v = 0; v < reference.height; v += reference.height / 6.0) {
      const Eigen::Vector3d p_head =
          reference.T_head_camera * (3.0 * PixelRay(reference, Eigen::Vector2d(u, v)));
      Eigen::Vector2d uv;
      if (!ProjectPoint(estimated, estimated.T_head_camera.inverse() * p_head, &uv)) {
        errors.max_pixel_shift_px = std::numeric_limits<double>::infinity();
        continue;
      }
      errors.max_pixel_shift_px =
          std::max(errors.max_pixel_shift_px, (uv - Eigen::Vector2d(u, v)).norm());
    }
  return errors;
}

bool NominalCalibration(const std::string& lens, int width, int height, double mount_height_m,
                        CameraCalibration* calibration, std::string* error) {
  double hfov = 0, vfov = 0;
  char x = 0;
  char rest = 0;
  if (std::sscanf(lens.c_str(), "%lf%c%lf%c", &hfov, &x, &vfov, &rest) != 3 || x != 'x' ||
      !(hfov > 0 && hfov < 180 && vfov > 0 && vfov < 180) || width <= 0 || height <= 0) {
    *error = "lens '" + lens + "' must be fields of view in degrees as HxV, e.g. 23x17";
    return false;
  }
  CameraCalibration calib;
  calib.width = width;
  calib.height = height;
  const double fx = 0.5 * width / std::tan(0.5 * hfov * kPi / 180.0);
  const double fy = 0.5 * height / std::tan(0.5 * vfov * kPi / 180.0);
  calib.K << fx, 0.0, 0.5 * (width - 1), 0.0, fy, 0.5 * (height - 1), 0.0, 0.0, 1.0;
  Eigen::Matrix3d R_head_camera;
  R_head_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  calib.T_head_camera.linear() = R_head_camera;
  calib.T_head_camera.translation() = Eigen::Vector3d(0.0, 0.0, mount_height_m);
  *calibration = calib;
  return true;
}

}  // namespace thermo::hw
