// Variance and roughness (paper Eq. 5 statistics) of every true window's
// temperatures in the mapped cloud, on the labeler's point set (see the header).
#include "thermo/scenarios/window_stats.h"

#include <cmath>
#include <stdexcept>

#include "thermo/core/energy.h"
#include "thermo/core/octree.h"

namespace thermo::scenarios {

bool WindowStatsOptions::IsValid(std::string* error) const {
  if (!wall_filter.IsValid(error)) return false;
  if (samples_per_window < 2 || k_neighbours < 1 || k_neighbours >= samples_per_window) {
    if (error) {
      *error =
          "window stats: need samples_per_window >= 2 and 1 <= k_neighbours < "
          "samples_per_window";
    }
    return false;
  }
  return true;
}

std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  // The wall filter on the true walls (GroundTruth walls are in counter-clockwise
  // order south, east, north, west with inward normals, as core::WallResult).
  core::WallResult walls;
  walls.ok = true;
  for (int k = 0; k < 4; ++k) {
    walls.walls[k].normal = truth.walls[k].normal_data;
    walls.walls[k].offset = truth.walls[k].offset;
  }
  core::VerticalSpan span;
  span.has_floor = span.has_ceiling = true;
  span.floor_z = truth.floor_z_data;
  span.ceiling_z = truth.ceiling_z_data;
  // Candidates as the pipeline's floor/ceiling stage leaves them: off the slabs.
  constexpr double kSlabBand = 0.05;
  std::vector<std::uint32_t> candidates;
  candidates.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float z = cloud.points_data[i].z();
    if (z > truth.floor_z_data + kSlabBand && z < truth.ceiling_z_data - kSlabBand)
      candidates.push_back(static_cast<std::uint32_t>(i));
  }
  const core::WallFilterResult on_walls =
      core::FilterWallPoints(cloud.points_data, candidates, walls, span, options.wall_filter);

  std::vector<WindowStats> all;
  for (std::size_t w = 0; w < truth.windows.size(); ++w) {
    const TruthWindow& window = truth.windows[w];
    WindowStats stats;
    stats.id = window.id;
    stats.state = sim::ToString(window.state);
    const Eigen::Vector3d origin = window.corners_data[0];
    const Eigen::Vector3d along = window.corners_data[1] - origin;
    const Eigen::Vector3d up = window.corners_data[3] - origin;
    const double width = along.norm(), height = up.norm();
    if (width <= 0.0 || height <= 0.0) {
      all.push_back(stats);
      continue;
    }
    const Eigen::Vector3d u = along / width, v = up / height;
    std::vector<std::uint32_t> pool;
    for (std::size_t j = 0; j < on_walls.indices.size(); ++j) {
      if (on_walls.wall[j] != window.wall) continue;
      const std::uint32_t i = on_walls.indices[j];
      if (!std::isfinite(cloud.temperature_c[i])) continue;
      const Eigen::Vector3d d = cloud.points_data[i].cast<double>() - origin;
      const double a = d.dot(u), b = d.dot(v);
      if (a >= 0.0 && a <= width && b >= 0.0 && b <= height) pool.push_back(i);
    }
    core::OctreeSubsampleOptions octree;
    octree.target_points = options.samples_per_window;
    octree.seed = options.seed + w;
    const core::OctreeSubsampleResult sub = core::OctreeSubsample(cloud.points_data, pool, octree);
    std::vector<Eigen::Vector3f> points;
    std::vector<double> t;
    for (const std::uint32_t i : sub.indices) {
      points.push_back(cloud.points_data[i]);
      t.push_back(cloud.temperature_c[i]);
    }
    if (static_cast<int>(points.size()) > options.k_neighbours) {
      const core::NeighbourGraph graph = core::BuildNeighbourGraph(points, options.k_neighbours);
      const core::EnergyTerms terms = core::ComputeEnergyTerms(graph, t.data());
      const double n = static_cast<double>(points.size());
      double mean = 0.0;
      for (double x : t) mean += x;
      stats.points = static_cast<int>(points.size());
      stats.mean_c = mean / n;
      stats.variance_k2 = terms.variance_sum / n;
      stats.roughness_k = terms.roughness_sum / n;
    }
    all.push_back(stats);
  }
  return all;
}

nlohmann::json WindowStatsToJson(const std::vector<WindowStats>& stats) {
  nlohmann::json out = nlohmann::json::array();
  for (const WindowStats& s : stats) {
    out.push_back({{"id", s.id},
                   {"state", s.state},
                   {"points", s.points},
                   {"mean_c", s.mean_c},
                   {"variance_k2", s.variance_k2},
                   {"roughness_k", s.roughness_k}});
  }
  return out;
}

}  // namespace thermo::scenarios
