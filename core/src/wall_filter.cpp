// Wall filter (paper §III-A-2): points near a wall line and inside the room.
#include "thermo/core/wall_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry_util.h"

namespace thermo::core {

bool WallFilterOptions::IsValid(std::string* error) const {
  if (!(depth_bin_m > 0.0) || !(depth_gap_m >= depth_bin_m) || !(depth_search_m > depth_gap_m) ||
      !(depth_noise_fraction >= 0.0 && depth_noise_fraction < 1.0)) {
    if (error)
      *error =
          "wall_filter: need depth_bin_m > 0, depth_gap_m >= depth_bin_m, depth_search_m > "
          "depth_gap_m and depth_noise_fraction in [0, 1)";
    return false;
  }
  if (!(distance_m > 0.0) || !(inside_sigma_factor > 0.0) || !(inside_min_m > 0.0) ||
      !(inside_max_m >= inside_min_m) || !(outside_distance_m >= 0.0) ||
      !(lateral_margin_m >= 0.0) || !(vertical_margin_m >= 0.0)) {
    if (error)
      *error = "wall_filter: distances must be > 0 (margins >= 0) and inside_max_m >= inside_min_m";
    return false;
  }
  return true;
}

double DepthBandBeyondWalls(const std::vector<Eigen::Vector3f>& points,
                            const std::vector<std::uint32_t>& candidates, const WallResult& walls,
                            const VerticalSpan& span, const WallFilterOptions& options) {
  const double z_lo = span.has_floor ? span.floor_z - options.vertical_margin_m
                                     : -std::numeric_limits<double>::infinity();
  const double z_hi = span.has_ceiling ? span.ceiling_z + options.vertical_margin_m
                                       : std::numeric_limits<double>::infinity();
  const std::size_t bins = static_cast<std::size_t>(options.depth_search_m / options.depth_bin_m);
  std::vector<std::size_t> histogram(bins, 0);
  std::size_t near = 0;
  for (const std::uint32_t index : candidates) {
    const Eigen::Vector3f& p3 = points[index];
    if (p3.z() < z_lo || p3.z() > z_hi) continue;
    const Eigen::Vector2d p(p3.x(), p3.y());
    std::array<double, 4> r;
    for (int k = 0; k < 4; ++k) r[k] = walls.walls[k].normal.dot(p) - walls.walls[k].offset;
    for (int k = 0; k < 4; ++k) {
      if (r[(k + 3) % 4] < -options.lateral_margin_m || r[(k + 1) % 4] < -options.lateral_margin_m)
        continue;
      if (std::abs(r[k]) <= options.distance_m) ++near;
      if (r[k] >= 0.0) continue;
      const auto bin = static_cast<std::size_t>(-r[k] / options.depth_bin_m);
      if (bin < bins) ++histogram[bin];
    }
  }
  const double noise = options.depth_noise_fraction * static_cast<double>(near);
  const std::size_t gap_bins =
      static_cast<std::size_t>(std::lround(options.depth_gap_m / options.depth_bin_m));
  std::size_t end = 0;  // one past the last occupied bin of the run from the wall plane
  for (std::size_t b = 0; b < bins && b < end + gap_bins; ++b)
    if (static_cast<double>(histogram[b]) > noise) end = b + 1;
  return std::max(options.distance_m, static_cast<double>(end) * options.depth_bin_m);
}

WallFilterResult FilterWallPoints(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<std::uint32_t>& candidates,
                                  const WallResult& walls, const VerticalSpan& span,
                                  const WallFilterOptions& options) {
  WallFilterResult result;
  const double z_lo = span.has_floor ? span.floor_z - options.vertical_margin_m
                                     : -std::numeric_limits<double>::infinity();
  const double z_hi = span.has_ceiling ? span.ceiling_z + options.vertical_margin_m
                                       : std::numeric_limits<double>::infinity();
  double inside = options.distance_m, outside = options.distance_m;
  if (options.variant == Variant::kPaper)
    outside = DepthBandBeyondWalls(points, candidates, walls, span, options);
  if (options.variant == Variant::kRobust) {
    // Robust spread of the signed residuals of points near the walls.
    std::vector<double> residuals;
    residuals.reserve(candidates.size() / 2);
    const std::size_t stride = std::max<std::size_t>(1, candidates.size() / 200000);
    for (std::size_t j = 0; j < candidates.size(); j += stride) {
      const Eigen::Vector3f& p = points[candidates[j]];
      for (const WallLine& wall : walls.walls) {
        const double r = wall.normal.dot(Eigen::Vector2d(p.x(), p.y())) - wall.offset;
        if (std::abs(r) < options.inside_max_m) residuals.push_back(r);
      }
    }
    double sigma = options.inside_min_m;
    if (residuals.size() >= 10) {
      const double median = internal::Quantile(&residuals, 0.5);
      for (double& r : residuals) r = std::abs(r - median);
      sigma = 1.4826 * internal::Quantile(&residuals, 0.5);
    }
    inside =
        std::clamp(options.inside_sigma_factor * sigma, options.inside_min_m, options.inside_max_m);
    outside = options.outside_distance_m;
  }
  result.inside_distance_m = inside;
  result.outside_distance_m = outside;
  result.indices.reserve(candidates.size());
  result.wall.reserve(candidates.size());
  for (const std::uint32_t index : candidates) {
    const Eigen::Vector3f& p3 = points[index];
    if (p3.z() < z_lo || p3.z() > z_hi) continue;
    const Eigen::Vector2d p(p3.x(), p3.y());
    // Signed distance into the room for each wall: > 0 inside.
    std::array<double, 4> signed_distance;
    for (int k = 0; k < 4; ++k)
      signed_distance[k] = walls.walls[k].normal.dot(p) - walls.walls[k].offset;
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const double r = signed_distance[k];
      if (r > inside || r < -outside) continue;
      // Along the wall: between its two neighbours (their signed distances >= −margin).
      const double left = signed_distance[(k + 3) % 4], right = signed_distance[(k + 1) % 4];
      if (left < -options.lateral_margin_m || right < -options.lateral_margin_m) continue;
      if (std::abs(r) < best_distance) {
        best_distance = std::abs(r);
        best = k;
      }
    }
    if (best < 0) continue;
    result.indices.push_back(index);
    result.wall.push_back(best);
    ++result.support[best];
  }
  return result;
}

}  // namespace thermo::core
