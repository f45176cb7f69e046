// Variance and roughness of every true window's temperatures in the mapped cloud.
#include "thermo/scenarios/window_stats.h"

#include <cmath>
#include <limits>

#include "thermo/core/energy.h"

namespace thermo::scenarios {

std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options) {
  std::vector<WindowStats> all;
  for (const TruthWindow& window : truth.windows) {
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
    const Eigen::Vector3d normal = u.cross(v).normalized();
    // One point per grid cell: the one nearest the cell centre.
    const int g = options.grid;
    std::vector<int> best(static_cast<std::size_t>(g) * g, -1);
    std::vector<double> best_d2(best.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!std::isfinite(cloud.temperature_c[i])) continue;
      const Eigen::Vector3d d = cloud.points_data[i].cast<double>() - origin;
      if (std::abs(d.dot(normal)) > options.plane_tolerance_m) continue;
      const double a = d.dot(u) / width, b = d.dot(v) / height;
      if (a < 0.0 || a >= 1.0 || b < 0.0 || b >= 1.0) continue;
      const int cu = static_cast<int>(a * g), cv = static_cast<int>(b * g);
      const double du = a * g - cu - 0.5, dv = b * g - cv - 0.5;
      const std::size_t cell = static_cast<std::size_t>(cv) * g + cu;
      if (du * du + dv * dv < best_d2[cell]) {
        best_d2[cell] = du * du + dv * dv;
        best[cell] = static_cast<int>(i);
      }
    }
    std::vector<Eigen::Vector3f> points;
    std::vector<double> t;
    for (int index : best) {
      if (index < 0) continue;
      points.push_back(cloud.points_data[index]);
      t.push_back(cloud.temperature_c[index]);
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
