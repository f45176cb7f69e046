// The surroundings of a detected window for the robust labeling
// (label_context.h): one pass over the cloud sorting each finite point into
// the window, the wall ring, the strip below the sill, and the rectangle's
// rows, edge band and centre; medians and quantiles of each.
#include "thermo/core/label_context.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geometry_util.h"

namespace thermo::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Median (or q-quantile) of values, NaN when fewer than min_count.
double QuantileOrNaN(std::vector<double>* values, double q, int min_count) {
  if (static_cast<int>(values->size()) < min_count || values->empty()) return kNaN;
  return internal::Quantile(values, q);
}

// A mapped point inside the rectangle, relative to its bottom-left corner.
struct InsidePoint {
  double u = 0.0;
  double z = 0.0;
  double t = 0.0;
};

// RMS of a profile's occupied bins about the median of the occupied bins within
// half_window either side (at least 3 of them); NaN with fewer than 8 residuals.
double ProfileStreakRms(const std::vector<double>& sum, const std::vector<int>& count,
                        int half_window) {
  const int bins = static_cast<int>(sum.size());
  double square_sum = 0.0;
  int residuals = 0;
  std::vector<double> around;
  for (int b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    around.clear();
    for (int k = std::max(0, b - half_window); k <= std::min(bins - 1, b + half_window); ++k) {
      if (count[k] > 0) around.push_back(sum[k] / count[k]);
    }
    if (around.size() < 3) continue;
    const double r = sum[b] / count[b] - internal::Quantile(&around, 0.5);
    square_sum += r * r;
    ++residuals;
  }
  return residuals >= 8 ? std::sqrt(square_sum / residuals) : kNaN;
}

// The per-edge statistics of WindowContext (edge_q10_c, edge_streak_k,
// edge_cold_fraction) from the rectangle's points; `base` supplies the wall
// and window medians already computed.
void EdgeStrips(const std::vector<InsidePoint>& points, double width, double height,
                const WindowContext& base, const WindowContextOptions& options,
                WindowContext* context) {
  std::array<std::vector<double>, 4> strip;
  std::array<std::vector<double>, 4> profile_sum;
  std::array<std::vector<int>, 4> profile_count;
  for (int e = 0; e < 4; ++e) {
    const double length = (e % 2 == 0) ? width : height;
    const int bins =
        std::clamp(static_cast<int>(std::ceil(length / options.streak_bin_m)), 1, 100000);
    profile_sum[e].assign(static_cast<std::size_t>(bins), 0.0);
    profile_count[e].assign(static_cast<std::size_t>(bins), 0);
  }
  const double cold_threshold =
      base.median_c - 0.25 * (std::abs(base.wall_c - base.median_c) + 0.5);
  int band_points = 0, cold_points = 0;
  for (const InsidePoint& p : points) {
    // Distances to the bottom, right, top and left edges; the nearest owns the point.
    const std::array<double, 4> to_edge = {p.z, width - p.u, height - p.z, p.u};
    const int e =
        static_cast<int>(std::min_element(to_edge.begin(), to_edge.end()) - to_edge.begin());
    const double d = to_edge[e];
    if (d > options.leak_band_m) continue;
    strip[e].push_back(p.t);
    if (d < options.leak_inner_m || d > options.leak_outer_m) continue;
    ++band_points;
    if (p.t < cold_threshold) ++cold_points;
    const double along = (e % 2 == 0) ? p.u : p.z;
    const int bins = static_cast<int>(profile_sum[e].size());
    const int b = std::clamp(static_cast<int>(along / options.streak_bin_m), 0, bins - 1);
    profile_sum[e][b] += p.t;
    ++profile_count[e][b];
  }
  for (int e = 0; e < 4; ++e) {
    context->edge_q10_c[e] = QuantileOrNaN(&strip[e], 0.1, options.min_points);
    context->edge_streak_k[e] =
        ProfileStreakRms(profile_sum[e], profile_count[e], options.streak_half_window);
  }
  context->edge_cold_fraction = band_points >= options.min_points && std::isfinite(cold_threshold)
                                    ? static_cast<double>(cold_points) / band_points
                                    : kNaN;
}

}  // namespace

bool WindowContextOptions::IsValid(std::string* error) const {
  const bool ok =
      wall_band_m > 0.0 && window_depth_min_m < window_depth_max_m && ring_inner_m >= 0.0 &&
      ring_outer_m > ring_inner_m && below_gap_m >= 0.0 && below_depth_m > 0.0 &&
      edge_band_m > 0.0 && centre_margin_m > 0.0 && min_points >= 1 && fine_cell_m > 0.0 &&
      leak_band_m > 0.0 && leak_inner_m >= 0.0 && leak_outer_m > leak_inner_m &&
      leak_outer_m <= leak_band_m && streak_bin_m > 0.0 && streak_half_window >= 1 &&
      std::isfinite(leak_band_m) && std::isfinite(ring_outer_m) && std::isfinite(below_depth_m) &&
      std::isfinite(window_depth_max_m) && std::isfinite(window_depth_min_m);
  if (!ok && error != nullptr) {
    *error =
        "window context options: need wall_band_m > 0, window_depth_min_m < window_depth_max_m, "
        "0 <= ring_inner_m < ring_outer_m, below_gap_m >= 0, below_depth_m > 0, edge_band_m > 0, "
        "centre_margin_m > 0, min_points >= 1, fine_cell_m > 0, 0 <= leak_inner_m < "
        "leak_outer_m <= leak_band_m, streak_bin_m > 0, streak_half_window >= 1 (all finite)";
  }
  return ok;
}

const char* ToString(ContextFeature feature) {
  switch (feature) {
    case kColdness:
      return "coldness";
    case kBelowCooling:
      return "below_cooling";
    case kVerticalTilt:
      return "vertical_tilt";
    case kEdgeContrast:
      return "edge_contrast";
    case kFill:
      return "fill";
    case kColdTail:
      return "cold_tail";
    case kFineRoughness:
      return "fine_roughness";
    case kEdgeColdMax:
      return "edge_cold_max";
    case kEdgeColdRange:
      return "edge_cold_range";
    case kEdgeStreak:
      return "edge_streak";
    case kEdgeFineRoughness:
      return "edge_fine_roughness";
    case kEdgeColdFraction:
      return "edge_cold_fraction";
    case kNumContextFeatures:
      break;
  }
  return "?";
}

WindowContext ComputeWindowContext(const ThermalCloud& cloud, const WallLine& wall,
                                   const std::array<Eigen::Vector3d, 4>& corners_data,
                                   const WindowContextOptions& options) {
  WindowContext context;
  if (!options.IsValid(nullptr)) return context;
  const Eigen::Vector2d normal = wall.normal;
  const Eigen::Vector2d right(-normal.y(), normal.x());  // the u axis of window_rect.cpp
  double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, z0 = u0, z1 = -u0;
  for (const Eigen::Vector3d& corner : corners_data) {
    if (!corner.allFinite()) return context;
    const double u = right.dot(corner.head<2>());
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    z0 = std::min(z0, corner.z());
    z1 = std::max(z1, corner.z());
  }
  const double width = u1 - u0, height = z1 - z0;
  if (!(width > 0.0) || !(height > 0.0) || !normal.allFinite() || !std::isfinite(wall.offset) ||
      cloud.temperature_c.size() != cloud.points_data.size()) {
    return context;
  }
  const double quarter = 0.25 * height;
  const double below_margin = 0.1 * width;
  std::vector<double> window, ring, below, top, bottom, edge, centre;
  // The fine grid over the rectangle (at most 400 × 400 cells: coarser cells
  // for a huge rectangle rather than unbounded memory).
  const double cell = std::max({options.fine_cell_m, width / 400.0, height / 400.0});
  const int grid_u = static_cast<int>(std::ceil(width / cell)) + 1;
  const int grid_z = static_cast<int>(std::ceil(height / cell)) + 1;
  std::vector<double> cell_sum(static_cast<std::size_t>(grid_u) * grid_z, 0.0);
  std::vector<int> cell_count(cell_sum.size(), 0);
  std::vector<InsidePoint> inside_points;  // for the edge strips (session 4)
  for (std::size_t i = 0; i < cloud.points_data.size(); ++i) {
    const float t = cloud.temperature_c[i];
    const Eigen::Vector3f& p = cloud.points_data[i];
    if (!std::isfinite(t) || !p.allFinite()) continue;
    const Eigen::Vector2d xy(p.x(), p.y());
    const double depth = wall.offset - normal.dot(xy);  // > 0 behind the wall plane
    const double u = right.dot(xy);
    const double z = p.z();
    const bool inside = u >= u0 && u <= u1 && z >= z0 && z <= z1;
    if (inside) {
      if (depth < options.window_depth_min_m || depth > options.window_depth_max_m) continue;
      window.push_back(t);
      inside_points.push_back(InsidePoint{u - u0, z - z0, t});
      const int iu = std::min(grid_u - 1, static_cast<int>((u - u0) / cell));
      const int iz = std::min(grid_z - 1, static_cast<int>((z - z0) / cell));
      cell_sum[static_cast<std::size_t>(iz) * grid_u + iu] += t;
      ++cell_count[static_cast<std::size_t>(iz) * grid_u + iu];
      if (z >= z1 - quarter) top.push_back(t);
      if (z <= z0 + quarter) bottom.push_back(t);
      const double to_edge = std::min(std::min(u - u0, u1 - u), std::min(z - z0, z1 - z));
      if (to_edge <= options.edge_band_m) edge.push_back(t);
      if (to_edge >= options.centre_margin_m) centre.push_back(t);
      continue;
    }
    if (std::abs(depth) > options.wall_band_m) continue;
    // Distance outside the rectangle (Chebyshev, in the wall plane).
    const double du = std::max(u0 - u, u - u1), dz = std::max(z0 - z, z - z1);
    const double outside = std::max(du, dz);
    if (z >= z0 && outside >= options.ring_inner_m && outside <= options.ring_outer_m) {
      ring.push_back(t);
    }
    if (u >= u0 + below_margin && u <= u1 - below_margin && z < z0 - options.below_gap_m &&
        z >= z0 - options.below_gap_m - options.below_depth_m) {
      below.push_back(t);
    }
  }
  const int m = options.min_points;
  context.window_points = static_cast<int>(window.size());
  context.wall_points = static_cast<int>(ring.size());
  context.below_points = static_cast<int>(below.size());
  context.wall_c = QuantileOrNaN(&ring, 0.5, m);
  context.below_c = QuantileOrNaN(&below, 0.5, m);
  context.median_c = QuantileOrNaN(&window, 0.5, m);
  context.q05_c = QuantileOrNaN(&window, 0.05, m);
  context.q95_c = QuantileOrNaN(&window, 0.95, m);
  context.top_c = QuantileOrNaN(&top, 0.5, m);
  context.bottom_c = QuantileOrNaN(&bottom, 0.5, m);
  context.edge_c = QuantileOrNaN(&edge, 0.5, m);
  context.centre_c = QuantileOrNaN(&centre, 0.5, m);
  // Fine roughness: each occupied cell's mean against the median of its
  // occupied 8-neighbours (at least 3 of them).
  std::vector<double> deviation, edge_deviation;
  for (int iz = 0; iz < grid_z; ++iz) {
    for (int iu = 0; iu < grid_u; ++iu) {
      const std::size_t c = static_cast<std::size_t>(iz) * grid_u + iu;
      if (cell_count[c] == 0) continue;
      std::vector<double> around;
      for (int dz = -1; dz <= 1; ++dz) {
        for (int du = -1; du <= 1; ++du) {
          const int nu = iu + du, nz = iz + dz;
          if ((du == 0 && dz == 0) || nu < 0 || nz < 0 || nu >= grid_u || nz >= grid_z) continue;
          const std::size_t k = static_cast<std::size_t>(nz) * grid_u + nu;
          if (cell_count[k] > 0) around.push_back(cell_sum[k] / cell_count[k]);
        }
      }
      if (around.size() < 3) continue;
      const double d = std::abs(cell_sum[c] / cell_count[c] - internal::Quantile(&around, 0.5));
      deviation.push_back(d);
      const double cu = (iu + 0.5) * cell, cz = (iz + 0.5) * cell;
      if (std::min(std::min(cu, width - cu), std::min(cz, height - cz)) <= options.leak_band_m) {
        edge_deviation.push_back(d);
      }
    }
  }
  context.fine_deviation_k = QuantileOrNaN(&deviation, 0.9, m);
  context.edge_fine_deviation_k = QuantileOrNaN(&edge_deviation, 0.9, m);
  EdgeStrips(inside_points, width, height, context, options, &context);
  context.window_area_m2 = width * height;
  // The ring at or above the sill: the Chebyshev annulus minus its part below z0.
  const double ri = options.ring_inner_m, ro = options.ring_outer_m;
  context.ring_area_m2 = (width + 2 * ro) * (height + ro) - (width + 2 * ri) * (height + ri);
  context.valid = std::isfinite(context.median_c);
  return context;
}

std::array<double, kNumContextFeatures> DetectedWindowContextFeatures(
    const ThermalCloud& cloud, const WallResult& walls, const DetectedWindow& window) {
  if (window.wall < 0 || window.wall >= static_cast<int>(walls.walls.size())) {
    return NoContextFeatures();
  }
  return ContextFeatures(
      ComputeWindowContext(cloud, walls.walls[window.wall], window.corners_data));
}

std::array<double, kNumContextFeatures> NoContextFeatures() {
  std::array<double, kNumContextFeatures> f;
  f.fill(kNaN);
  return f;
}

std::array<double, kNumContextFeatures> ContextFeatures(const WindowContext& context) {
  std::array<double, kNumContextFeatures> f;
  f.fill(kNaN);
  if (!context.valid) return f;
  // NaN inputs propagate, so a feature whose region is unknown stays NaN.
  const double contrast = context.wall_c - context.median_c;
  const double scale = std::abs(contrast) + 0.5;
  const double spread = context.q95_c - context.q05_c + 0.3;
  f[kColdness] = std::log(std::max(contrast, 0.0) + 0.25);
  if (std::isnan(contrast)) f[kColdness] = kNaN;
  f[kBelowCooling] = std::clamp((context.wall_c - context.below_c) / scale, -4.0, 4.0);
  if (std::isnan(context.below_c) || std::isnan(contrast)) f[kBelowCooling] = kNaN;
  f[kVerticalTilt] = (context.top_c - context.bottom_c) / spread;
  if (context.wall_points >= 1 && context.ring_area_m2 > 0.0 && context.window_area_m2 > 0.0) {
    const double ratio = (context.window_points / context.window_area_m2) /
                         (context.wall_points / context.ring_area_m2);
    f[kFill] = std::log(ratio + 0.05);
  }
  f[kColdTail] = std::clamp((context.median_c - context.q05_c) / scale, -4.0, 4.0);
  if (std::isnan(contrast)) f[kColdTail] = kNaN;
  f[kFineRoughness] = std::log(context.fine_deviation_k / spread + 0.005);
  f[kEdgeContrast] = std::clamp((context.centre_c - context.edge_c) / scale, -4.0, 4.0);
  if (std::isnan(context.centre_c) || std::isnan(context.edge_c) || std::isnan(contrast)) {
    f[kEdgeContrast] = kNaN;
  }
  // Leak features (session 4): the coldest edge strip against the window's
  // median, its excess over the warmest strip, streaks along an edge.
  double cold_max = -std::numeric_limits<double>::infinity(), cold_min = -cold_max;
  double streak_max = -std::numeric_limits<double>::infinity();
  int cold_edges = 0, streak_edges = 0;
  for (int e = 0; e < 4; ++e) {
    if (std::isfinite(context.edge_q10_c[e])) {
      const double cold = (context.median_c - context.edge_q10_c[e]) / scale;
      cold_max = std::max(cold_max, cold);
      cold_min = std::min(cold_min, cold);
      ++cold_edges;
    }
    if (std::isfinite(context.edge_streak_k[e])) {
      streak_max = std::max(streak_max, context.edge_streak_k[e] / scale);
      ++streak_edges;
    }
  }
  if (std::isfinite(contrast)) {
    if (cold_edges >= 1) f[kEdgeColdMax] = std::clamp(cold_max, -4.0, 4.0);
    if (cold_edges >= 2) f[kEdgeColdRange] = std::clamp(cold_max - cold_min, 0.0, 4.0);
    if (streak_edges >= 1) f[kEdgeStreak] = std::log(streak_max + 0.005);
    f[kEdgeColdFraction] = std::log(context.edge_cold_fraction + 0.005);
  }
  f[kEdgeFineRoughness] = std::log(context.edge_fine_deviation_k / spread + 0.005);
  return f;
}

}  // namespace thermo::core
