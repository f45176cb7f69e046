// Thermal mapping (mapping.h): scan points in frame D are projected into every
// thermal image through the calibration (pinhole + OpenCV distortion), hidden
// points are rejected with a per-image depth buffer of splatted scan points,
// temperatures are sampled bilinearly and fused over overlapping images by
// centrality. This is what 3DTK's thermal mapping does for the paper's data
// (Sec. II: "the colour mapping procedure regards the inaccuracies and low
// resolution camera issues", Borrmann et al. [5]).
#include "thermo/hw/mapping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <utility>

#include "thermo/base/parallel.h"
#include "thermo/hw/camera_projection.h"
#include "thermo/hw/palette.h"
#include "thermo/hw/threedtk.h"

namespace thermo::hw {

namespace {

struct ImageView {
  int station = 0;
  const ThermalImage* image = nullptr;
  Eigen::Isometry3d T_camera_data = Eigen::Isometry3d::Identity();
  std::vector<float> depth;  // nearest splatted range per pixel (+inf: none)
};

// Projects p_data into the view: pixel and range. False when behind the camera,
// outside the undistorted field (where the distortion polynomial is not
// trusted) or outside the image.
struct Projector {
  const CameraCalibration* calib = nullptr;
  double max_r2 = 0.0;  // squared normalized radius beyond which points are rejected
  double min_depth = 0.05;

  bool Project(const Eigen::Isometry3d& T_camera_data, const Eigen::Vector3d& p_data,
               Eigen::Vector2d* uv, double* range) const {
    const Eigen::Vector3d p_camera = T_camera_data * p_data;
    if (!(p_camera.z() > min_depth)) return false;
    const double x = p_camera.x() / p_camera.z(), y = p_camera.y() / p_camera.z();
    if (x * x + y * y > max_r2) return false;
    ProjectPoint(*calib, p_camera, uv);
    if (!(uv->x() >= -0.5 && uv->x() < calib->width - 0.5 && uv->y() >= -0.5 &&
          uv->y() < calib->height - 0.5))
      return false;
    *range = p_camera.norm();
    return true;
  }
};

// 1.5 × the largest normalized radius of the image corners (pinhole, no
// distortion): a generous bound of what the lens can see.
double MaxNormalizedRadius2(const CameraCalibration& calib) {
  const Eigen::Matrix3d K_inv = calib.K.inverse();
  double r2 = 0.0;
  for (double u : {-0.5, calib.width - 0.5})
    for (double v : {-0.5, calib.height - 0.5}) {
      const Eigen::Vector3d ray = K_inv * Eigen::Vector3d(u, v, 1.0);
      r2 = std::max(r2, (ray.x() * ray.x() + ray.y() * ray.y()) / (ray.z() * ray.z()));
    }
  return 2.25 * r2;
}

float Bilinear(const ThermalImage& image, const Eigen::Vector2d& uv) {
  const double u = std::clamp(uv.x(), 0.0, static_cast<double>(image.width - 1));
  const double v = std::clamp(uv.y(), 0.0, static_cast<double>(image.height - 1));
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const int u1 = std::min(u0 + 1, image.width - 1), v1 = std::min(v0 + 1, image.height - 1);
  const double a = u - u0, b = v - v0;
  auto at = [&](int uu, int vv) {
    return static_cast<double>(image.celsius[static_cast<std::size_t>(vv) * image.width + uu]);
  };
  return static_cast<float>((1 - a) * (1 - b) * at(u0, v0) + a * (1 - b) * at(u1, v0) +
                            (1 - a) * b * at(u0, v1) + a * b * at(u1, v1));
}

// A station's scan as a spherical range image in its scanner frame: bins of
// the scan's angular step in azimuth and elevation, each holding the nearest
// return (+inf: none). The scanner's line-of-sight truth for its viewpoint.
class RangeMap {
 public:
  RangeMap(const ScanFrame& scan, const Eigen::Isometry3d& T_scanner_data)
      : T_scanner_data_(T_scanner_data) {
    const double kTwoPi = 6.283185307179586;
    step_ = kTwoPi / static_cast<double>(std::max<std::uint32_t>(scan.cols, 360));
    az_bins_ = static_cast<int>(std::ceil(kTwoPi / step_));
    el_bins_ = static_cast<int>(std::ceil(0.5 * kTwoPi / step_)) + 1;
    range_.assign(static_cast<std::size_t>(az_bins_) * el_bins_,
                  std::numeric_limits<float>::infinity());
    for (const Eigen::Vector3f& p : scan.points_scanner) {
      const Eigen::Vector3d q = p.cast<double>();
      const double r = q.norm();
      if (!(r > 0)) continue;
      float& cell = range_[Index(Bin(q))];
      cell = std::min(cell, static_cast<float>(r));
    }
  }

  // True when the scan confirms the line of sight to p_data: no return in the
  // 3×3 bins around its direction nearer than its distance − tolerance_m, and
  // at least one return there (an empty neighbourhood confirms nothing).
  bool LineOfSight(const Eigen::Vector3d& p_data, double tolerance_m) const {
    const Eigen::Vector3d q = T_scanner_data_ * p_data;
    const double r = q.norm();
    if (!(r > 0)) return false;
    const auto [a, e] = Bin(q);
    bool any = false;
    for (int de = -1; de <= 1; ++de) {
      const int ee = e + de;
      if (ee < 0 || ee >= el_bins_) continue;
      for (int da = -1; da <= 1; ++da) {
        const float cell = range_[Index({(a + da + az_bins_) % az_bins_, ee})];
        if (!std::isfinite(cell)) continue;
        any = true;
        if (cell < r - tolerance_m) return false;
      }
    }
    return any;
  }

 private:
  std::pair<int, int> Bin(const Eigen::Vector3d& q) const {
    const double azimuth = std::atan2(q.y(), q.x()) + 3.141592653589793;  // [0, 2π]
    const double elevation = std::atan2(q.z(), q.head<2>().norm()) + 1.5707963267948966;
    const int a = std::clamp(static_cast<int>(azimuth / step_), 0, az_bins_ - 1);
    const int e = std::clamp(static_cast<int>(elevation / step_), 0, el_bins_ - 1);
    return {a, e};
  }
  std::size_t Index(std::pair<int, int> bin) const {
    return static_cast<std::size_t>(bin.second) * az_bins_ + bin.first;
  }

  Eigen::Isometry3d T_scanner_data_;
  double step_ = 0.0;
  int az_bins_ = 0, el_bins_ = 0;
  std::vector<float> range_;
};

// Frame screening thresholds (mapping.h DroppedFrame), from the Optris PI160
// datasheet, not from the simulator:
// - raw 0 decodes to −100 °C, below the camera's lowest measurement range
//   (−20 °C): no healthy pixel reads it, and a frame with more than 1 % of
//   such pixels is a shutter/NUC dropout.
// - NETD 0.08 K is 0.8 raw counts (0.1 K each) of noise per pixel, so noise
//   alone spreads a frame's 19 200 pixels over ±3σ, at least 5 counts: a frame
//   within 2 counts has no scene and no noise, a frozen frame.
// - The same noise spreads even a flat region over several values, so 2 % of
//   a frame's pixels sharing its single maximum value, at or above the top of
//   the lowest measurement range (100 °C, raw 2000), are clipped.
// - Two frames of one camera viewing the same surface share its offset;
//   what remains between them is noise (averaged out by the median), viewing
//   angle and registration at edges (removed by the median). A median
//   difference above 3 K, more than the camera's stated ±2 K accuracy, is not
//   a healthy pair.
constexpr double kDeadPixelShare = 0.01;
constexpr int kConstantSpreadRaw = 2;
constexpr double kSaturatedShare = 0.02;
constexpr std::uint16_t kSaturatedMinRaw = 2000;
constexpr double kDisagreeK = 3.0;
// Overlap statistics on every kOverlapStride-th point, and a pair of frames is
// judged on at least kMinPairSamples common points.
constexpr std::size_t kOverlapStride = 7;
constexpr std::size_t kMinPairSamples = 30;

std::string Percent(double share) {
  return std::to_string(static_cast<int>(std::lround(100.0 * share))) + " %";
}

// The pixel-level fault of a frame ("" when none) and its statistic.
std::string PixelFault(const ThermalImage& image, std::string* detail) {
  const std::size_t n = image.raw.size();
  if (n == 0) return "";
  std::size_t zeros = 0;
  std::uint16_t lo = 65535, hi = 0;
  for (std::uint16_t v : image.raw) {
    zeros += v == 0;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const double zero_share = static_cast<double>(zeros) / static_cast<double>(n);
  if (zero_share > kDeadPixelShare) {
    *detail = Percent(zero_share) + " of its pixels read raw 0 (-100 C)";
    return "dead";
  }
  if (hi - lo <= kConstantSpreadRaw) {
    *detail = "all pixels within " + std::to_string(hi - lo) + " raw counts";
    return "constant";
  }
  if (hi >= kSaturatedMinRaw) {
    const std::size_t at_max =
        static_cast<std::size_t>(std::count(image.raw.begin(), image.raw.end(), hi));
    const double share = static_cast<double>(at_max) / static_cast<double>(n);
    if (share >= kSaturatedShare) {
      *detail = Percent(share) + " of its pixels at its maximum raw " + std::to_string(hi);
      return "saturated";
    }
  }
  return "";
}

double Median(std::vector<float>* values) {
  const std::size_t m = values->size();
  std::nth_element(values->begin(), values->begin() + static_cast<std::ptrdiff_t>(m / 2),
                   values->end());
  double median = (*values)[m / 2];
  if (m % 2 == 0) {
    median =
        0.5 * (median + *std::max_element(values->begin(),
                                          values->begin() + static_cast<std::ptrdiff_t>(m / 2)));
  }
  return median;
}

// Every station's scan points in frame D (double, for projection), station
// order: station s holds the indices [station_begin[s], station_begin[s + 1]).
struct DataPoints {
  std::vector<std::size_t> station_begin;
  std::vector<Eigen::Vector3d> p_data;

  std::size_t size() const { return p_data.size(); }
  // The station of point i.
  std::size_t StationOf(std::size_t i) const {
    return static_cast<std::size_t>(
        std::upper_bound(station_begin.begin(), station_begin.end(), i) - station_begin.begin() -
        1);
  }
};

// "" when the options are in range, else MapThermal's failure message.
std::string OptionsFailure(const MappingOptions& options) {
  if (options.splat_radius_px < 0 || options.splat_radius_px > 32 ||
      !(options.occlusion_tolerance_m >= 0) || !(options.min_depth_m >= 0))
    return "MapThermal: options need splat_radius_px in 0..32, occlusion_tolerance_m >= 0 and "
           "min_depth_m >= 0";
  return "";
}

// Transforms every station's scan into frame D: returns the points, and fills
// result's cloud (points, reflectance, station, station origins, NaN
// temperatures) and seen (all 0).
DataPoints TransformScans(const Dataset& dataset, int threads, MappingResult* result) {
  DataPoints points;
  points.station_begin.assign(dataset.stations.size() + 1, 0);
  for (std::size_t s = 0; s < dataset.stations.size(); ++s)
    points.station_begin[s + 1] =
        points.station_begin[s] + dataset.stations[s].scan.points_scanner.size();
  const std::size_t n = points.station_begin.back();
  points.p_data.resize(n);
  core::ThermalCloud& cloud = result->cloud;
  cloud.points_data.resize(n);
  cloud.reflectance.resize(n);
  cloud.temperature_c.assign(n, std::numeric_limits<float>::quiet_NaN());
  result->seen.assign(n, 0);
  // Where each point's ray started: the pipeline reasons about rays through openings.
  cloud.station.resize(n);
  for (std::size_t s = 0; s < dataset.stations.size(); ++s) {
    cloud.station_origins_data.push_back(
        dataset.stations[s].T_data_scanner.translation().cast<float>());
    std::fill(cloud.station.begin() + points.station_begin[s],
              cloud.station.begin() + points.station_begin[s + 1], static_cast<std::uint16_t>(s));
  }
  for (std::size_t s = 0; s < dataset.stations.size(); ++s) {
    const StationData& station = dataset.stations[s];
    base::ParallelFor(
        station.scan.points_scanner.size(), 8192, threads, [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i) {
            const std::size_t j = points.station_begin[s] + i;
            points.p_data[j] =
                station.T_data_scanner * station.scan.points_scanner[i].cast<double>();
            cloud.points_data[j] = points.p_data[j].cast<float>();
            cloud.reflectance[j] = station.scan.reflectance[i];
          }
        });
  }
  return points;
}

// One view per thermal image, station then image order (without depth
// buffers); their station and image indices go to result->views.
std::vector<ImageView> MakeViews(const Dataset& dataset, MappingResult* result) {
  std::vector<ImageView> views;
  for (std::size_t s = 0; s < dataset.stations.size(); ++s)
    for (std::size_t k = 0; k < dataset.stations[s].images.size(); ++k) {
      result->views.push_back({static_cast<int>(s), static_cast<int>(k)});
      ImageView view;
      view.station = static_cast<int>(s);
      view.image = &dataset.stations[s].images[k];
      view.T_camera_data =
          CameraPose(dataset, static_cast<int>(s), static_cast<int>(k)).inverse(Eigen::Isometry);
      views.push_back(std::move(view));
    }
  return views;
}

// The points that may colour a view: every station's with cross_station, else its own.
std::pair<std::size_t, std::size_t> ViewSources(const ImageView& view, const DataPoints& points,
                                                bool cross_station) {
  return cross_station
             ? std::pair<std::size_t, std::size_t>(0, points.size())
             : std::pair<std::size_t, std::size_t>(points.station_begin[view.station],
                                                   points.station_begin[view.station + 1]);
}

// Fills every view's depth buffer: the nearest range of the points that may
// colour it, splatted over a disc of options.splat_radius_px.
void BuildDepthBuffers(const Projector& projector, const DataPoints& points,
                       const MappingOptions& options, std::vector<ImageView>* views) {
  const CameraCalibration& calib = *projector.calib;
  const int radius = options.splat_radius_px;
  base::ParallelFor(views->size(), 1, options.threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) {
      ImageView& view = (*views)[v];
      view.depth.assign(static_cast<std::size_t>(calib.width) * calib.height,
                        std::numeric_limits<float>::infinity());
      const auto [first, last] = ViewSources(view, points, options.cross_station);
      for (std::size_t i = first; i < last; ++i) {
        Eigen::Vector2d uv;
        double range = 0;
        if (!projector.Project(view.T_camera_data, points.p_data[i], &uv, &range)) continue;
        const int pu = static_cast<int>(std::lround(uv.x()));
        const int pv = static_cast<int>(std::lround(uv.y()));
        for (int dv = -radius; dv <= radius; ++dv)
          for (int du = -radius; du <= radius; ++du) {
            if (du * du + dv * dv > radius * radius + radius) continue;
            const int qu = pu + du, qv = pv + dv;
            if (qu < 0 || qv < 0 || qu >= calib.width || qv >= calib.height) continue;
            float& depth = view.depth[static_cast<std::size_t>(qv) * calib.width + qu];
            depth = std::min(depth, static_cast<float>(range));
          }
      }
    }
  });
}

// The temperature samples a point gets from the views: the views that are not
// dropped, may colour it (own station, or cross-station with the scanner's
// line of sight confirmed) and see it (projection, depth buffer).
class Sampler {
 public:
  Sampler(const std::vector<ImageView>& views, const std::vector<std::uint8_t>& dropped,
          const std::vector<RangeMap>& range_maps, const Projector& projector,
          const DataPoints& points, const MappingOptions& options)
      : views_(views),
        dropped_(dropped),
        range_maps_(range_maps),
        projector_(projector),
        points_(points),
        options_(options),
        scan_check_(!range_maps.empty()),
        width_(projector.calib->width),
        offset_k_(projector.calib->temperature_offset_k),
        principal_(projector.calib->K(0, 2), projector.calib->K(1, 2)),
        half_diagonal2_(0.25 *
                        (static_cast<double>(projector.calib->width) * projector.calib->width +
                         static_cast<double>(projector.calib->height) * projector.calib->height)) {}

  // Calls sample(v, t, r2) for every view v that sees point i (of station s),
  // in view order: t the offset-corrected temperature, r2 the squared distance
  // of its pixel from the principal point over the squared half diagonal.
  template <typename Sample>
  void ForEach(std::size_t i, std::size_t s, const Sample& sample) const {
    int checked_station = -1;  // the last station whose line of sight was checked
    bool clear = true;
    for (std::size_t v = 0; v < views_.size(); ++v) {
      if (dropped_[v]) continue;
      const ImageView& view = views_[v];
      const bool own = static_cast<std::size_t>(view.station) == s;
      if (!options_.cross_station && !own) continue;
      if (scan_check_ && !own) {
        if (view.station != checked_station) {  // views are grouped by station
          checked_station = view.station;
          clear = range_maps_[static_cast<std::size_t>(view.station)].LineOfSight(
              points_.p_data[i], options_.occlusion_tolerance_m);
        }
        if (!clear) continue;
      }
      Eigen::Vector2d uv;
      double range = 0;
      if (!projector_.Project(view.T_camera_data, points_.p_data[i], &uv, &range)) continue;
      if (options_.occlusion_test) {
        const int pu = static_cast<int>(std::lround(uv.x()));
        const int pv = static_cast<int>(std::lround(uv.y()));
        const float depth = view.depth[static_cast<std::size_t>(pv) * width_ + pu];
        if (range > depth + options_.occlusion_tolerance_m) continue;
      }
      const float t = static_cast<float>(Bilinear(*view.image, uv) - offset_k_);
      const double r2 = (uv - principal_).squaredNorm() / half_diagonal2_;
      sample(v, t, r2);
    }
  }

 private:
  const std::vector<ImageView>& views_;
  const std::vector<std::uint8_t>& dropped_;
  const std::vector<RangeMap>& range_maps_;  // empty: no cross-station line-of-sight check
  const Projector& projector_;
  const DataPoints& points_;
  const MappingOptions& options_;
  const bool scan_check_;
  const int width_;
  const double offset_k_;
  const Eigen::Vector2d principal_;
  const double half_diagonal2_;
};

// Marks view v dropped and records it in result (dropped_frames, warnings).
void DropFrame(std::size_t v, const std::string& reason, const std::string& detail,
               std::vector<std::uint8_t>* dropped, MappingResult* result) {
  (*dropped)[v] = 1;
  const MappingResult::View& at = result->views[v];
  result->dropped_frames.push_back({at.station, at.image, reason, detail});
  result->warnings.push_back("thermal frame " + ImageStem(at.station, at.image) + " dropped (" +
                             reason + "): " + detail);
}

// Drops every view whose frame has a pixel-level fault (PixelFault).
void DropFaultyFrames(const std::vector<ImageView>& views, std::vector<std::uint8_t>* dropped,
                      MappingResult* result) {
  result->frames_checked = views.size();
  for (std::size_t v = 0; v < views.size(); ++v) {
    std::string detail;
    const std::string reason = PixelFault(*views[v].image, &detail);
    if (!reason.empty()) DropFrame(v, reason, detail, dropped, result);
  }
}

// Two views seen together on at least kMinPairSamples points, a < b, and the
// median of their temperature differences there.
struct OverlapPair {
  std::size_t a, b;
  double median;
};

// The overlapping pairs of views, on every kOverlapStride-th point, in (a, b) order.
std::vector<OverlapPair> OverlapPairs(const Sampler& sampler, const DataPoints& points,
                                      std::size_t view_count) {
  std::map<std::size_t, std::vector<float>> pair_diffs;  // key a · views + b, a < b
  std::vector<std::pair<std::size_t, float>> samples;
  for (std::size_t i = 0; i < points.size(); i += kOverlapStride) {
    samples.clear();
    sampler.ForEach(i, points.StationOf(i),
                    [&](std::size_t v, float t, double) { samples.emplace_back(v, t); });
    for (std::size_t a = 0; a < samples.size(); ++a)
      for (std::size_t b = a + 1; b < samples.size(); ++b)
        pair_diffs[samples[a].first * view_count + samples[b].first].push_back(samples[a].second -
                                                                               samples[b].second);
  }
  std::vector<OverlapPair> pairs;
  for (auto& [key, d] : pair_diffs) {
    if (d.size() >= kMinPairSamples)
      pairs.push_back({key / view_count, key % view_count, Median(&d)});
  }
  return pairs;
}

// Per view, over the pairs of views not gone: pairs that disagree (|median| >
// kDisagreeK), pairs that agree, and the largest disagreement.
struct PairVerdicts {
  std::vector<int> bad, good;
  std::vector<double> worst;
};

PairVerdicts CountPairVerdicts(const std::vector<OverlapPair>& pairs,
                               const std::vector<std::uint8_t>& gone) {
  PairVerdicts verdicts{std::vector<int>(gone.size(), 0), std::vector<int>(gone.size(), 0),
                        std::vector<double>(gone.size(), 0.0)};
  for (const OverlapPair& p : pairs) {
    if (gone[p.a] || gone[p.b]) continue;
    const bool disagree = std::abs(p.median) > kDisagreeK;
    for (const std::size_t v : {p.a, p.b}) {
      (disagree ? verdicts.bad : verdicts.good)[v]++;
      if (disagree) verdicts.worst[v] = std::max(verdicts.worst[v], std::abs(p.median));
    }
  }
  return verdicts;
}

// The view with the most disagreeing pairs (ties: the largest disagreement,
// then the first); bad.size() when no pair disagrees.
std::size_t MostDisagreeing(const PairVerdicts& verdicts) {
  const std::vector<int>& bad = verdicts.bad;
  std::size_t pick = bad.size();
  for (std::size_t v = 0; v < bad.size(); ++v) {
    if (bad[v] == 0) continue;
    if (pick == bad.size() || bad[v] > bad[pick] ||
        (bad[v] == bad[pick] && verdicts.worst[v] > verdicts.worst[pick]))
      pick = v;
  }
  return pick;
}

// A warning for every disagreeing pair of views not gone (both are kept).
void WarnDisagreeingPairs(const std::vector<OverlapPair>& pairs,
                          const std::vector<std::uint8_t>& gone, MappingResult* result) {
  for (const OverlapPair& p : pairs) {
    if (gone[p.a] || gone[p.b] || std::abs(p.median) <= kDisagreeK) continue;
    const MappingResult::View &va = result->views[p.a], &vb = result->views[p.b];
    result->warnings.push_back("thermal frames " + ImageStem(va.station, va.image) + " and " +
                               ImageStem(vb.station, vb.image) + " disagree by " +
                               std::to_string(std::abs(p.median)).substr(0, 5) +
                               " K (median) where they overlap; both kept");
  }
}

// Frames that disagree with the frames they overlap: the median temperature
// difference of every pair on common points; the frame with the most
// disagreeing pairs is dropped while most of its pairs disagree, and its
// pairs leave the count.
void DropDisagreeingFrames(const Sampler& sampler, const DataPoints& points,
                           std::vector<std::uint8_t>* dropped, MappingResult* result) {
  const std::size_t view_count = dropped->size();
  const std::vector<OverlapPair> pairs = OverlapPairs(sampler, points, view_count);
  std::vector<std::uint8_t> gone(view_count, 0);
  for (;;) {
    const PairVerdicts verdicts = CountPairVerdicts(pairs, gone);
    const std::size_t pick = MostDisagreeing(verdicts);
    if (pick == view_count) break;
    const int bad = verdicts.bad[pick], good = verdicts.good[pick];
    if (bad < 2 || bad <= good) {
      // One disagreeing pair, or a frame most of whose neighbours agree:
      // which frame is wrong is not known; warn and keep them.
      WarnDisagreeingPairs(pairs, gone, result);
      break;
    }
    gone[pick] = 1;
    DropFrame(pick, "disagrees",
              "its temperatures differ from " + std::to_string(bad) + " of the " +
                  std::to_string(bad + good) +
                  " frames it overlaps by more than 3 K in the median (up to " +
                  std::to_string(verdicts.worst[pick]).substr(0, 5) + " K)",
              dropped, result);
  }
}

// Fuses every point's samples into its temperature (options.fusion), sets
// seen and sources; points without a sample keep NaN.
void FusePoints(const Sampler& sampler, const DataPoints& points, const MappingOptions& options,
                MappingResult* result) {
  core::ThermalCloud& cloud = result->cloud;
  base::ParallelFor(points.size(), 4096, options.threads, [&](std::size_t begin, std::size_t end) {
    std::size_t s = points.StationOf(begin);
    for (std::size_t i = begin; i < end; ++i) {
      while (i >= points.station_begin[s + 1]) ++s;
      double sum_w = 0.0, sum_wt = 0.0, best_r2 = std::numeric_limits<double>::infinity();
      float best_t = 0.0f;
      std::size_t best_view = 0;
      std::uint64_t* point_sources = result->sources.data() + i * result->source_words;
      sampler.ForEach(i, s, [&](std::size_t v, float t, double r2) {
        if (options.fusion == FusionMode::kMostCentral) {
          if (r2 < best_r2) {
            best_r2 = r2;
            best_t = t;
            best_view = v;
          }
        } else {
          const double w = std::max(1e-3, 1.0 - r2);
          sum_w += w;
          sum_wt += w * t;
          point_sources[v / 64] |= std::uint64_t{1} << (v % 64);
        }
      });
      if (options.fusion == FusionMode::kMostCentral) {
        if (std::isfinite(best_r2)) {
          cloud.temperature_c[i] = best_t;
          result->seen[i] = 1;
          point_sources[best_view / 64] |= std::uint64_t{1} << (best_view % 64);
        }
      } else if (sum_w > 0) {
        cloud.temperature_c[i] = static_cast<float>(sum_wt / sum_w);
        result->seen[i] = 1;
      }
    }
  });
}

}  // namespace

Eigen::Isometry3d CameraPose(const Dataset& dataset, int station, int image) {
  const StationData& data = dataset.stations.at(static_cast<std::size_t>(station));
  const double angle = data.images.at(static_cast<std::size_t>(image)).head_angle_rad;
  return data.T_data_scanner * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) *
         dataset.calibration.T_head_camera;
}

MappingResult MapThermal(const Dataset& dataset, const MappingOptions& options) {
  MappingResult result;
  std::string error;
  if (!ValidateDataset(dataset, &error)) {
    result.failure = "MapThermal: " + error;
    return result;
  }
  result.failure = OptionsFailure(options);
  if (!result.failure.empty()) return result;
  const CameraCalibration& calib = dataset.calibration;
  const DataPoints points = TransformScans(dataset, options.threads, &result);
  std::vector<ImageView> views = MakeViews(dataset, &result);
  const Projector projector{&calib, MaxNormalizedRadius2(calib), options.min_depth_m};
  // Depth buffers: one per image, built from every point that may colour it.
  if (options.occlusion_test) BuildDepthBuffers(projector, points, options, &views);
  // Line-of-sight maps of every station's scanner (for cross-station colouring).
  std::vector<RangeMap> range_maps;
  if (options.cross_station && options.cross_station_scan_check && options.occlusion_test &&
      dataset.stations.size() > 1)
    for (const StationData& station : dataset.stations)
      range_maps.emplace_back(station.scan, station.T_data_scanner.inverse(Eigen::Isometry));
  // Colouring: each point independently, images in a fixed order.
  result.source_words = (views.size() + 63) / 64;
  result.sources.assign(points.size() * result.source_words, 0);
  // Frames found faulty are dropped before anything is fused.
  std::vector<std::uint8_t> dropped(views.size(), 0);
  const Sampler sampler(views, dropped, range_maps, projector, points, options);
  if (options.screen_frames) DropFaultyFrames(views, &dropped, &result);
  if (options.screen_frames && views.size() > 2)
    DropDisagreeingFrames(sampler, points, &dropped, &result);
  FusePoints(sampler, points, options, &result);
  result.ok = true;
  return result;
}

bool WriteMappedFolder(const Dataset& dataset, const MappingResult& result,
                       const std::filesystem::path& dir, std::string* error) {
  std::size_t n = 0;
  for (const StationData& station : dataset.stations) n += station.scan.points_scanner.size();
  if (!result.ok || result.cloud.size() != n || result.seen.size() != n) {
    *error = "WriteMappedFolder(" + dir.string() +
             "): the mapping result does not belong to this dataset (or failed)";
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir / "mapped", ec);
  if (ec) {
    *error = (dir / "mapped").string() + ": cannot create folder: " + ec.message();
    return false;
  }
  if (!WriteMappedCloud(result.cloud, result.seen, dir / "mapped" / "cloud.ply", error))
    return false;
  const auto range = DisplayRange(result.cloud.temperature_c);
  std::size_t offset = 0;
  std::vector<threedtk::ColoredPoint> points;
  for (std::size_t s = 0; s < dataset.stations.size(); ++s) {
    const ScanFrame& scan = dataset.stations[s].scan;
    points.resize(scan.points_scanner.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const float t = result.cloud.temperature_c[offset + i];
      points[i].p_scanner = scan.points_scanner[i];
      points[i].reflectance = scan.reflectance[i];
      points[i].temperature_c = t;
      points[i].rgb = Ironbow((t - range[0]) / (range[1] - range[0]));
    }
    offset += points.size();
    if (!threedtk::WriteUosRrgbt(points, dir / "mapped" / (ScanStem(static_cast<int>(s)) + ".3d"),
                                 error))
      return false;
  }
  return true;
}

MappingErrorStats ComputeMappingErrorStats(const MappingResult& result,
                                           const std::vector<float>& reference_c) {
  MappingErrorStats stats;
  stats.points = result.cloud.size();
  std::vector<double> errors;
  double sum_abs = 0, sum_sq = 0, sum = 0;
  for (std::size_t i = 0; i < std::min(reference_c.size(), result.cloud.size()); ++i) {
    if (!result.seen[i] || !std::isfinite(reference_c[i])) continue;
    const double e = static_cast<double>(result.cloud.temperature_c[i]) - reference_c[i];
    errors.push_back(std::abs(e));
    sum_abs += std::abs(e);
    sum_sq += e * e;
    sum += e;
  }
  for (std::uint8_t s : result.seen) stats.seen += s;
  stats.seen_fraction = stats.points ? static_cast<double>(stats.seen) / stats.points : 0.0;
  if (errors.empty()) return stats;
  const std::size_t m = errors.size();
  std::sort(errors.begin(), errors.end());
  stats.median_abs_error_k = m % 2 ? errors[m / 2] : 0.5 * (errors[m / 2 - 1] + errors[m / 2]);
  stats.p90_abs_error_k = errors[std::min(m - 1, static_cast<std::size_t>(0.9 * m))];
  stats.max_abs_error_k = errors.back();
  stats.mean_abs_error_k = sum_abs / m;
  stats.rmse_k = std::sqrt(sum_sq / m);
  stats.bias_k = sum / m;
  return stats;
}

}  // namespace thermo::hw
