// Scoring truths of a thermal mapping (sim_backend.h): whether the images that
// coloured a point can see it in the simulated world (occlusion errors), and
// which points lie near depth edges of their scan.
#include <algorithm>
#include <cmath>
#include <limits>

#include "thermo/base/parallel.h"
#include "thermo/hw/sim/sim_backend.h"

namespace thermo::hw::simbackend {

std::vector<std::uint8_t> OcclusionErrors(const sim::World& world,
                                          const SimulatedRecording& recording,
                                          const MappingResult& mapping, double tolerance_m,
                                          int threads) {
  const Dataset& dataset = recording.dataset;
  std::vector<std::size_t> station_begin(dataset.stations.size() + 1, 0);
  for (std::size_t s = 0; s < dataset.stations.size(); ++s)
    station_begin[s + 1] = station_begin[s] + dataset.stations[s].scan.points_scanner.size();
  const std::size_t n = station_begin.back();
  if (!mapping.ok || mapping.cloud.size() != n ||
      recording.truth.size() != dataset.stations.size() ||
      mapping.sources.size() != n * mapping.source_words)
    return {};
  // True camera centre of every view, world frame.
  std::vector<Eigen::Vector3f> centres_world;
  for (const MappingResult::View& view : mapping.views) {
    if (view.station < 0 || static_cast<std::size_t>(view.station) >= dataset.stations.size())
      return {};
    const StationData& station = dataset.stations[static_cast<std::size_t>(view.station)];
    if (view.image < 0 || static_cast<std::size_t>(view.image) >= station.images.size()) return {};
    const double angle = station.images[static_cast<std::size_t>(view.image)].head_angle_rad;
    const Eigen::Isometry3d T_world_camera = world.T_world_station(view.station) *
                                             Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) *
                                             recording.camera_true.T_head_camera;
    centres_world.push_back(T_world_camera.translation().cast<float>());
  }
  std::vector<std::uint8_t> occluded(n, 0);
  for (std::size_t s = 0; s < dataset.stations.size(); ++s) {
    const ScanFrame& scan = dataset.stations[s].scan;
    const std::vector<PointTruth>& truth = recording.truth[s];
    if (truth.size() != scan.points_scanner.size()) return {};
    const Eigen::Isometry3d T_world_scanner = world.T_world_station(static_cast<int>(s));
    base::ParallelFor(
        scan.points_scanner.size(), 4096, threads, [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i) {
            const std::size_t j = station_begin[s] + i;
            if (!mapping.seen[j]) continue;
            const Eigen::Vector3f p_world =
                (T_world_scanner * scan.points_scanner[i].cast<double>()).cast<float>();
            for (std::size_t v = 0; v < mapping.views.size() && !occluded[j]; ++v) {
              if (!mapping.ColouredBy(j, v)) continue;
              const Eigen::Vector3f d = p_world - centres_world[v];
              const float distance = d.norm();
              const float t_far = distance - static_cast<float>(tolerance_m);
              if (!(t_far > 0)) continue;
              const sim::RayHit hit = world.Intersect(centres_world[v], d / distance, 0.0f, t_far);
              if (hit.hit && hit.surface != truth[i].surface) occluded[j] = 1;
            }
          }
        });
  }
  return occluded;
}

std::vector<std::uint8_t> NearDepthEdges(const Dataset& dataset, double radius_deg, double jump_m) {
  std::vector<std::uint8_t> flags;
  for (const StationData& station : dataset.stations) {
    const ScanFrame& scan = station.scan;
    const std::size_t rows = scan.rows, cols = scan.cols, m = scan.points_scanner.size();
    const std::size_t begin = flags.size();
    flags.resize(begin + m, 0);
    if (rows < 3 || cols < 3 || scan.row.size() != m || scan.col.size() != m) continue;
    // Range image (NaN: no return).
    std::vector<float> range(rows * cols, std::numeric_limits<float>::quiet_NaN());
    for (std::size_t i = 0; i < m; ++i)
      if (scan.row[i] < rows && scan.col[i] < cols)
        range[scan.row[i] * cols + scan.col[i]] = scan.points_scanner[i].norm();
    auto at = [&](std::size_t r, std::size_t c) { return range[r * cols + (c % cols)]; };
    // Edge cells: a missing neighbour or a large second difference (a plane's
    // range is smooth in the scan angles; a jump between surfaces is not).
    std::vector<std::uint8_t> edge(rows * cols, 0);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        const float here = at(r, c);
        if (std::isnan(here)) continue;
        const float left = at(r, c + cols - 1), right = at(r, c + 1);
        const float up = r > 0 ? at(r - 1, c) : here, down = r + 1 < rows ? at(r + 1, c) : here;
        const bool missing =
            std::isnan(left) || std::isnan(right) || std::isnan(up) || std::isnan(down);
        const bool jump = !missing && (std::abs(left - 2 * here + right) > jump_m ||
                                       std::abs(up - 2 * here + down) > jump_m);
        edge[r * cols + c] = missing || jump;
      }
    // Dilation by the radius in cells, separably (columns, then rows; azimuth
    // wraps). The grid is square: rows and columns share the angular step.
    const double step_deg = 360.0 / static_cast<double>(cols);
    const long long radius = static_cast<long long>(std::ceil(radius_deg / step_deg - 1e-9));
    const long long rr = radius, rc = std::min<long long>(radius, static_cast<long long>(cols));
    const long long ncols = static_cast<long long>(cols);
    std::vector<std::uint8_t> along(rows * cols, 0);
    for (std::size_t r = 0; r < rows; ++r)
      for (long long c = 0; c < ncols; ++c) {
        if (!edge[r * cols + static_cast<std::size_t>(c)]) continue;
        for (long long d = -rc; d <= rc; ++d)
          along[r * cols + static_cast<std::size_t>(((c + d) % ncols + ncols) % ncols)] = 1;
      }
    std::vector<std::uint8_t> near(rows * cols, 0);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        if (!along[r * cols + c]) continue;
        const std::size_t r0 =
            r >= static_cast<std::size_t>(rr) ? r - static_cast<std::size_t>(rr) : 0;
        const std::size_t r1 = std::min(rows - 1, r + static_cast<std::size_t>(rr));
        for (std::size_t q = r0; q <= r1; ++q) near[q * cols + c] = 1;
      }
    for (std::size_t i = 0; i < m; ++i)
      if (scan.row[i] < rows && scan.col[i] < cols)
        flags[begin + i] = near[scan.row[i] * cols + scan.col[i]];
  }
  return flags;
}

}  // namespace thermo::hw::simbackend
