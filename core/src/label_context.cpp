// The surroundings of a detected window for the robust labeling
// (label_context.h): one pass over the cloud for all rectangles (a grid
// along each wall hands each finite point to the rectangles near it), sorting
// it into the window, the wall ring, the strip below the sill, and the
// rectangle's rows, edge band and centre; medians and quantiles of each.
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
  double d = 0.0;        // depth behind the wall plane
  int edge = 0;          // the nearest edge (0 bottom, 1 right = larger u, 2 top, 3 left) …
  double to_edge = 0.0;  // … and the distance to it
};

// An inside point at (u, z) from the bottom-left corner of a width × height
// rectangle, with its nearest edge.
InsidePoint MakeInsidePoint(double u, double z, double t, double d, double width, double height) {
  InsidePoint p{u, z, t, d};
  const std::array<double, 4> to_edge = {z, width - u, height - z, u};
  p.edge = static_cast<int>(std::min_element(to_edge.begin(), to_edge.end()) - to_edge.begin());
  p.to_edge = to_edge[static_cast<std::size_t>(p.edge)];
  return p;
}

// Each occupied bin of a profile against the median of the occupied bins
// within half_window either side (at least 3 of them).
std::vector<double> ProfileResiduals(const std::vector<double>& sum, const std::vector<int>& count,
                                     int half_window) {
  const int bins = static_cast<int>(sum.size());
  std::vector<double> residuals, around;
  for (int b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    around.clear();
    for (int k = std::max(0, b - half_window); k <= std::min(bins - 1, b + half_window); ++k) {
      if (count[k] > 0) around.push_back(sum[k] / count[k]);
    }
    if (around.size() < 3) continue;
    residuals.push_back(sum[b] / count[b] - internal::Quantile(&around, 0.5));
  }
  return residuals;
}

// RMS of ProfileResiduals; NaN with fewer than 8 residuals.
double ProfileStreakRms(const std::vector<double>& sum, const std::vector<int>& count,
                        int half_window) {
  const std::vector<double> residuals = ProfileResiduals(sum, count, half_window);
  if (residuals.size() < 8) return kNaN;
  double square_sum = 0.0;
  for (double r : residuals) square_sum += r * r;
  return std::sqrt(square_sum / static_cast<double>(residuals.size()));
}

// Zeroed along-edge profiles of bin_m bins for the four edges (0 bottom, 1
// right, 2 top, 3 left: even edges run along the width, odd along the height).
void EmptyEdgeProfiles(double width, double height, double bin_m,
                       std::array<std::vector<double>, 4>* sum,
                       std::array<std::vector<int>, 4>* count) {
  for (int e = 0; e < 4; ++e) {
    const double length = (e % 2 == 0) ? width : height;
    const int bins = std::clamp(static_cast<int>(std::ceil(length / bin_m)), 1, 100000);
    (*sum)[e].assign(static_cast<std::size_t>(bins), 0.0);
    (*count)[e].assign(static_cast<std::size_t>(bins), 0);
  }
}

// Lengths of one rectangle's edge zones (shares of its smaller side) and the
// measured cell.
struct EdgeZones {
  double band = 0.0, inner = 0.0, outer = 0.0;
  double near_from = 0.0, near_to = 0.0, inner_from = 0.0, inner_to = 0.0;
  double cell = 0.0;
};

EdgeZones ZonesOf(double width, double height, double cell, const WindowContextOptions& o) {
  const double side = std::min(width, height);
  return EdgeZones{o.leak_band_share * side,      o.leak_inner_share * side,
                   o.leak_outer_share * side,     o.glass_near_from_share * side,
                   o.glass_near_to_share * side,  o.glass_inner_from_share * side,
                   o.glass_inner_to_share * side, cell};
}

// The per-edge statistics of WindowContext (edge_q10_c, edge_streak_k,
// edge_cold_fraction) from the rectangle's points; `base` supplies the wall
// and window medians already computed.
void EdgeStrips(const std::vector<InsidePoint>& points, double width, double height,
                const EdgeZones& zones, const WindowContext& base,
                const WindowContextOptions& options, WindowContext* context) {
  std::array<std::vector<double>, 4> strip;
  std::array<std::vector<double>, 4> profile_sum;
  std::array<std::vector<int>, 4> profile_count;
  EmptyEdgeProfiles(width, height, zones.cell, &profile_sum, &profile_count);
  const double cold_threshold =
      base.median_c - 0.25 * (std::abs(base.wall_c - base.median_c) + 0.1);
  int band_points = 0, cold_points = 0;
  for (const InsidePoint& p : points) {
    // The nearest edge owns the point.
    const int e = p.edge;
    const double d = p.to_edge;
    if (d > zones.band) continue;
    strip[e].push_back(p.t);
    if (d < zones.inner || d > zones.outer) continue;
    ++band_points;
    if (p.t < cold_threshold) ++cold_points;
    const double along = (e % 2 == 0) ? p.u : p.z;
    const int bins = static_cast<int>(profile_sum[e].size());
    const int b = std::clamp(static_cast<int>(along / zones.cell), 0, bins - 1);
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

// The pane's depth and its measured depth tolerance: the median d of the
// points at d >= glass_min_depth_m and 3 robust σ of those depths about it
// (at least one cell's worth of range noise, options.min_cell_m).
void PaneDepth(const std::vector<InsidePoint>& points, const WindowContextOptions& options,
               double* pane, double* tolerance) {
  std::vector<double> depths;
  for (const InsidePoint& p : points) {
    if (p.d >= options.glass_min_depth_m) depths.push_back(p.d);
  }
  *pane = QuantileOrNaN(&depths, 0.5, options.min_points);
  *tolerance = kNaN;
  if (!std::isfinite(*pane)) return;
  for (double& d : depths) d = std::abs(d - *pane);
  *tolerance = std::max(3.0 * 1.4826 * internal::Quantile(&depths, 0.5), options.min_cell_m);
}

// Per edge, the near band's drop below the same edge's inner glass and the
// along-edge dips of the near band (GlassEdges).
void GlassEdgeStatistics(std::array<std::vector<double>, 4>& near,
                         std::array<std::vector<double>, 4>& inner,
                         const std::array<std::vector<double>, 4>& profile_sum,
                         const std::array<std::vector<int>, 4>& profile_count,
                         const WindowContextOptions& options, WindowContext* context) {
  const int m = options.min_points;
  const double dip = options.dip_share * context->glass_scale_k + options.dip_floor;
  double drop_max = -std::numeric_limits<double>::infinity(), dip_max = drop_max,
         streak_max = drop_max;
  for (int e = 0; e < 4; ++e) {
    const double inner_median = QuantileOrNaN(&inner[e], 0.5, m);
    const double near_q10 = QuantileOrNaN(&near[e], 0.1, m);
    if (std::isfinite(inner_median) && std::isfinite(near_q10)) {
      drop_max = std::max(drop_max, inner_median - near_q10);
    }
    const std::vector<double> residuals =
        ProfileResiduals(profile_sum[e], profile_count[e], options.streak_half_window);
    if (residuals.size() < 8) continue;
    double square_sum = 0.0;
    int dips = 0;
    for (double r : residuals) {
      square_sum += r * r;
      dips += r < -dip ? 1 : 0;
    }
    const double count = static_cast<double>(residuals.size());
    dip_max = std::max(dip_max, dips / count);
    streak_max = std::max(streak_max, std::sqrt(square_sum / count));
  }
  if (std::isfinite(drop_max)) context->glass_edge_drop_k = drop_max;
  if (std::isfinite(dip_max)) context->glass_dip_fraction = dip_max;
  if (std::isfinite(streak_max)) context->glass_streak_k = streak_max;
}

// The pane's statistics of WindowContext: its depth, the frame's median, the
// scale, and per edge the near band's drop below the same edge's inner glass
// and its along-edge dips; `context` already holds the wall and window medians.
void GlassEdges(const std::vector<InsidePoint>& points, double width, double height,
                const EdgeZones& zones, const WindowContextOptions& options,
                WindowContext* context) {
  double pane = kNaN, tolerance = kNaN;
  PaneDepth(points, options, &pane, &tolerance);
  context->glass_depth_m = pane;
  context->frame_c = kNaN;
  context->glass_scale_k = kNaN;
  context->glass_edge_drop_k = kNaN;
  context->glass_dip_fraction = kNaN;
  context->glass_streak_k = kNaN;
  context->glass_points = 0;
  if (!std::isfinite(pane)) return;
  std::vector<double> frame;
  std::array<std::vector<double>, 4> near, inner;
  std::array<std::vector<double>, 4> profile_sum;
  std::array<std::vector<int>, 4> profile_count;
  EmptyEdgeProfiles(width, height, zones.cell, &profile_sum, &profile_count);
  for (const InsidePoint& p : points) {
    if (p.d >= options.frame_min_depth_m && p.d <= pane - 2.0 * tolerance) {
      frame.push_back(p.t);
      continue;
    }
    if (std::abs(p.d - pane) > tolerance) continue;
    ++context->glass_points;
    const int e = p.edge;
    const double d = p.to_edge;
    if (d >= zones.inner_from && d < zones.inner_to) inner[e].push_back(p.t);
    const double along = (e % 2 == 0) ? p.u : p.z;
    const double length = (e % 2 == 0) ? width : height;
    const double end = options.glass_end_share * length;
    if (d < zones.near_from || d >= zones.near_to || along < end || along > length - end) {
      continue;
    }
    near[e].push_back(p.t);
    const int bins = static_cast<int>(profile_sum[e].size());
    const int b = std::clamp(static_cast<int>(along / zones.cell), 0, bins - 1);
    profile_sum[e][b] += p.t;
    ++profile_count[e][b];
  }
  context->frame_c = QuantileOrNaN(&frame, 0.5, options.min_points);
  const double contrast = std::abs(context->wall_c - context->median_c);
  const double frame_drop =
      std::isfinite(context->frame_c) ? std::abs(context->wall_c - context->frame_c) : 0.0;
  const double scale = std::max(contrast, frame_drop) + 0.1;
  if (!std::isfinite(scale)) return;
  context->glass_scale_k = scale;
  GlassEdgeStatistics(near, inner, profile_sum, profile_count, options, context);
}

}  // namespace

bool WindowContextOptions::IsValid(std::string* error) const {
  auto finite = [](std::initializer_list<double> values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  };
  const bool ok =
      finite({wall_band_m,
              window_depth_min_m,
              window_depth_max_m,
              ring_inner_m,
              ring_outer_m,
              below_gap_m,
              below_depth_m,
              edge_band_m,
              centre_margin_m,
              spacing_multiple,
              min_cell_m,
              leak_band_share,
              leak_inner_share,
              leak_outer_share,
              sash_lean_max,
              neighbour_margin_m,
              glass_min_depth_m,
              frame_min_depth_m,
              glass_near_from_share,
              glass_near_to_share,
              glass_inner_from_share,
              glass_inner_to_share,
              glass_end_share,
              dip_share,
              dip_floor}) &&
      wall_band_m > 0.0 && window_depth_min_m < window_depth_max_m && ring_inner_m >= 0.0 &&
      ring_outer_m > ring_inner_m && below_gap_m >= 0.0 && below_depth_m > 0.0 &&
      edge_band_m > 0.0 && centre_margin_m > 0.0 && min_points >= 1 && spacing_multiple > 0.0 &&
      min_cell_m > 0.0 && leak_band_share > 0.0 && leak_inner_share >= 0.0 &&
      leak_outer_share > leak_inner_share && leak_outer_share <= leak_band_share &&
      streak_half_window >= 1 && sash_lean_max >= 0.0 && neighbour_margin_m >= 0.0 &&
      glass_near_from_share >= 0.0 && glass_near_to_share > glass_near_from_share &&
      glass_inner_from_share >= 0.0 && glass_inner_to_share > glass_inner_from_share &&
      glass_end_share >= 0.0 && glass_end_share < 0.5 && dip_share >= 0.0 && dip_floor >= 0.0;
  if (!ok && error != nullptr) {
    *error =
        "window context options: need wall_band_m > 0, window_depth_min_m < window_depth_max_m, "
        "0 <= ring_inner_m < ring_outer_m, below_gap_m >= 0, below_depth_m > 0, edge_band_m > 0, "
        "centre_margin_m > 0, min_points >= 1, spacing_multiple > 0, min_cell_m > 0, 0 <= "
        "leak_inner_share < leak_outer_share <= leak_band_share, streak_half_window >= 1, "
        "sash_lean_max >= 0, neighbour_margin_m >= 0, 0 <= glass_near_from_share < "
        "glass_near_to_share, 0 <= glass_inner_from_share < glass_inner_to_share, 0 <= "
        "glass_end_share < 0.5, dip_share >= 0, dip_floor >= 0 (all finite)";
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
    case kSashLean:
      return "sash_lean";
    case kGlassEdgeDrop:
      return "glass_edge_drop";
    case kGlassDipFraction:
      return "glass_dip_fraction";
    case kGlassStreak:
      return "glass_streak";
    case kNumContextFeatures:
      break;
  }
  return "?";
}

namespace {

// A candidate window point (inside the rectangle, in the widest depth band)
// kept until Finish knows the measured band and cell.
struct RawPoint {
  double u = 0.0, z = 0.0, t = 0.0, d = 0.0;  // from the bottom-left corner; t in frame units
};

// The regions of one rectangle filled point by point (ComputeWindowContext):
// Init fixes the geometry and the box outside of which no point counts, Add
// takes one finite point in the wall's coordinates, Finish measures the depth
// band and the point spacing and computes the medians and quantiles. Points
// must come in cloud order for the result to be the same whichever other
// rectangles share the pass.
class ContextAccumulator {
 public:
  // False when the rectangle or wall is unusable (the context stays invalid).
  bool Init(const WallLine& wall, const std::array<Eigen::Vector3d, 4>& corners_data,
            const WindowContextOptions& options) {
    options_ = &options;
    normal_ = wall.normal;
    offset_ = wall.offset;
    const Eigen::Vector2d right(-normal_.y(), normal_.x());  // the u axis of window_rect.cpp
    u0_ = std::numeric_limits<double>::infinity();
    u1_ = -u0_;
    z0_ = u0_;
    z1_ = -u0_;
    for (const Eigen::Vector3d& corner : corners_data) {
      if (!corner.allFinite()) return false;
      const double u = right.dot(corner.head<2>());
      u0_ = std::min(u0_, u);
      u1_ = std::max(u1_, u);
      z0_ = std::min(z0_, corner.z());
      z1_ = std::max(z1_, corner.z());
    }
    width_ = u1_ - u0_;
    height_ = z1_ - z0_;
    if (!(width_ > 0.0) || !(height_ > 0.0) || !normal_.allFinite() || !std::isfinite(offset_)) {
      return false;
    }
    quarter_ = 0.25 * height_;
    below_margin_ = 0.1 * width_;
    // Every region lies in this box: the ring reaches ring_outer_m beyond the
    // sides and the top, the strip below reaches below_gap_m + below_depth_m
    // under the sill; depths from the leaning band's front to the search limit.
    u_lo = u0_ - options.ring_outer_m;
    u_hi = u1_ + options.ring_outer_m;
    z_lo = z0_ - options.below_gap_m - options.below_depth_m;
    z_hi = z1_ + options.ring_outer_m;
    depth_lo = std::min(options.window_depth_min_m - options.sash_lean_max * height_,
                        -options.wall_band_m);
    depth_hi = std::max(options.window_depth_max_m, options.wall_band_m);
    return true;
  }

  // One finite point at depth d (> 0 behind the wall plane), u, z; t in frame units.
  void Add(double depth, double u, double z, double t) {
    const WindowContextOptions& options = *options_;
    const bool inside = u >= u0_ && u <= u1_ && z >= z0_ && z <= z1_;
    if (inside) {
      if (depth <= options.window_depth_max_m &&
          depth >= options.window_depth_min_m - options.sash_lean_max * (z - z0_)) {
        raw_.push_back(RawPoint{u - u0_, z - z0_, t, depth});
      }
      return;
    }
    if (std::abs(depth) > options.wall_band_m) return;
    for (const std::array<double, 4>& box : excluded_) {  // a neighbour's surroundings
      if (u >= box[0] && u <= box[1] && z >= box[2] && z <= box[3]) return;
    }
    // Distance outside the rectangle (Chebyshev, in the wall plane).
    const double du = std::max(u0_ - u, u - u1_), dz = std::max(z0_ - z, z - z1_);
    const double outside = std::max(du, dz);
    if (z >= z0_ && outside >= options.ring_inner_m && outside <= options.ring_outer_m) {
      ring_.push_back(t);
    }
    if (u >= u0_ + below_margin_ && u <= u1_ - below_margin_ && z < z0_ - options.below_gap_m &&
        z >= z0_ - options.below_gap_m - options.below_depth_m) {
      below_.push_back(t);
    }
  }

  // The context of the points added (consumes the accumulated points).
  WindowContext Finish() {
    WindowContext context;
    MeasureScales(&context);
    SortInside();
    Regions(&context);
    FineRoughness(&context);
    const EdgeZones zones = ZonesOf(width_, height_, cell_, *options_);
    EdgeStrips(inside_points_, width_, height_, zones, context, *options_, &context);
    GlassEdges(inside_points_, width_, height_, zones, *options_, &context);
    context.window_area_m2 = width_ * height_;
    // The ring at or above the sill: the Chebyshev annulus minus its part below z0.
    const double ri = options_->ring_inner_m, ro = options_->ring_outer_m;
    context.ring_area_m2 = (width_ + 2 * ro) * (height_ + ro) - (width_ + 2 * ri) * (height_ + ri);
    context.valid = std::isfinite(context.median_c);
    return context;
  }

  // Leaves the surroundings of `other` (a rectangle on the same wall, grown by
  // neighbour_margin_m) out of the wall ring and the strip below.
  void ExcludeNeighbour(const ContextAccumulator& other) {
    const double m = options_->neighbour_margin_m;
    excluded_.push_back({other.u0_ - m, other.u1_ + m, other.z0_ - m, other.z1_ + m});
  }

  Eigen::Vector2d normal_ = Eigen::Vector2d::Zero();  // the wall's, for grouping
  double offset_ = 0.0;
  double u_lo = 0.0, u_hi = 0.0, z_lo = 0.0, z_hi = 0.0, depth_lo = 0.0, depth_hi = 0.0;

 private:
  // The band's back (MeasuredDepthBack with a gap of ten mean spacings) and
  // the point spacing of the points in front of it.
  void MeasureScales(WindowContext* context) {
    const WindowContextOptions& options = *options_;
    std::vector<double> depths;
    for (const RawPoint& p : raw_) {
      if (p.d >= options.window_depth_min_m) depths.push_back(p.d);
    }
    const double mean_spacing =
        std::sqrt(width_ * height_ / std::max<double>(1.0, static_cast<double>(depths.size())));
    back_ = MeasuredDepthBack(depths, 10.0 * mean_spacing, options.window_depth_max_m);
    if (!std::isfinite(back_)) back_ = options.window_depth_max_m;
    std::vector<Eigen::Vector2d> plane;
    for (const RawPoint& p : raw_) {
      if (p.d >= options.window_depth_min_m && p.d <= back_) plane.emplace_back(p.u, p.z);
    }
    const double spacing = MeasuredSpacing(plane);
    // At most 400 × 400 cells: coarser cells for a huge rectangle rather than
    // unbounded memory.
    cell_ = std::max({std::isfinite(spacing) ? options.spacing_multiple * spacing : 0.0,
                      options.min_cell_m, width_ / 400.0, height_ / 400.0});
    context->spacing_m = spacing;
    context->cell_m = cell_;
    context->depth_back_m = back_;
  }

  // Sorts the candidates into the window, the quarters (leaning band), the
  // edge band, the centre and the fine grid.
  void SortInside() {
    const WindowContextOptions& options = *options_;
    grid_u_ = static_cast<int>(std::ceil(width_ / cell_)) + 1;
    grid_z_ = static_cast<int>(std::ceil(height_ / cell_)) + 1;
    cell_sum_.assign(static_cast<std::size_t>(grid_u_) * grid_z_, 0.0);
    cell_count_.assign(cell_sum_.size(), 0);
    for (const RawPoint& p : raw_) {
      if (p.d > back_) continue;
      if (p.z >= height_ - quarter_) {
        top_.push_back(p.t);
        top_depth_.push_back(p.d);
      }
      if (p.z <= quarter_) {
        bottom_.push_back(p.t);
        bottom_depth_.push_back(p.d);
      }
      if (p.d < options.window_depth_min_m) continue;
      window_.push_back(p.t);
      inside_points_.push_back(MakeInsidePoint(p.u, p.z, p.t, p.d, width_, height_));
      const int iu = std::min(grid_u_ - 1, static_cast<int>(p.u / cell_));
      const int iz = std::min(grid_z_ - 1, static_cast<int>(p.z / cell_));
      cell_sum_[static_cast<std::size_t>(iz) * grid_u_ + iu] += p.t;
      ++cell_count_[static_cast<std::size_t>(iz) * grid_u_ + iu];
      const double to_edge = inside_points_.back().to_edge;
      if (to_edge <= options.edge_band_m) edge_.push_back(p.t);
      if (to_edge >= options.centre_margin_m) centre_.push_back(p.t);
    }
    raw_.clear();
    raw_.shrink_to_fit();
  }

  // Medians and quantiles of the regions.
  void Regions(WindowContext* context) {
    const int m = options_->min_points;
    context->window_points = static_cast<int>(window_.size());
    context->wall_points = static_cast<int>(ring_.size());
    context->below_points = static_cast<int>(below_.size());
    context->wall_c = QuantileOrNaN(&ring_, 0.5, m);
    context->below_c = QuantileOrNaN(&below_, 0.5, m);
    context->median_c = QuantileOrNaN(&window_, 0.5, m);
    context->q05_c = QuantileOrNaN(&window_, 0.05, m);
    context->q95_c = QuantileOrNaN(&window_, 0.95, m);
    context->top_c = QuantileOrNaN(&top_, 0.5, m);
    context->bottom_c = QuantileOrNaN(&bottom_, 0.5, m);
    context->top_depth_m = QuantileOrNaN(&top_depth_, 0.5, m);
    context->bottom_depth_m = QuantileOrNaN(&bottom_depth_, 0.5, m);
    context->height_m = height_;
    context->edge_c = QuantileOrNaN(&edge_, 0.5, m);
    context->centre_c = QuantileOrNaN(&centre_, 0.5, m);
  }

  // Fine roughness: each occupied cell's mean against the median of its
  // occupied 8-neighbours (at least 3 of them); the leak band's cells apart.
  void FineRoughness(WindowContext* context) const {
    const double leak_band = options_->leak_band_share * std::min(width_, height_);
    std::vector<double> deviation, edge_deviation, around;
    for (int iz = 0; iz < grid_z_; ++iz) {
      for (int iu = 0; iu < grid_u_; ++iu) {
        const std::size_t c = static_cast<std::size_t>(iz) * grid_u_ + iu;
        if (cell_count_[c] == 0) continue;
        around.clear();
        for (int dz = -1; dz <= 1; ++dz) {
          for (int du = -1; du <= 1; ++du) {
            const int nu = iu + du, nz = iz + dz;
            if ((du == 0 && dz == 0) || nu < 0 || nz < 0 || nu >= grid_u_ || nz >= grid_z_) {
              continue;
            }
            const std::size_t k = static_cast<std::size_t>(nz) * grid_u_ + nu;
            if (cell_count_[k] > 0) around.push_back(cell_sum_[k] / cell_count_[k]);
          }
        }
        if (around.size() < 3) continue;
        const double d = std::abs(cell_sum_[c] / cell_count_[c] - internal::Quantile(&around, 0.5));
        deviation.push_back(d);
        const double cu = (iu + 0.5) * cell_, cz = (iz + 0.5) * cell_;
        if (std::min(std::min(cu, width_ - cu), std::min(cz, height_ - cz)) <= leak_band) {
          edge_deviation.push_back(d);
        }
      }
    }
    context->fine_deviation_k = QuantileOrNaN(&deviation, 0.9, options_->min_points);
    context->edge_fine_deviation_k = QuantileOrNaN(&edge_deviation, 0.9, options_->min_points);
  }

  const WindowContextOptions* options_ = nullptr;
  double u0_ = 0.0, u1_ = 0.0, z0_ = 0.0, z1_ = 0.0, width_ = 0.0, height_ = 0.0;
  double quarter_ = 0.0, below_margin_ = 0.0, cell_ = 0.0, back_ = 0.0;
  int grid_u_ = 0, grid_z_ = 0;
  std::vector<RawPoint> raw_;
  std::vector<double> window_, ring_, below_, top_, bottom_, edge_, centre_;
  std::vector<double> top_depth_, bottom_depth_;  // d of the top/bottom quarters' points
  std::vector<double> cell_sum_;
  std::vector<int> cell_count_;
  std::vector<InsidePoint> inside_points_;       // for the edge strips and the pane
  std::vector<std::array<double, 4>> excluded_;  // neighbours' u0, u1, z0, z1 (grown)
};

// Rectangles sharing one wall line (bitwise equal normal and offset) and the
// buckets of a 1-D grid along u that list the rectangles whose box meets them.
struct WallGroup {
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();
  double offset = 0.0;
  double depth_lo = std::numeric_limits<double>::infinity(), depth_hi = -depth_lo;
  double u_lo = depth_lo, u_hi = -depth_lo, bucket_m = 0.5;
  std::vector<std::vector<int>> buckets;
  std::vector<int> members;
};

}  // namespace

std::vector<WindowContext> ComputeWindowContexts(const ThermalCloud& cloud,
                                                 const std::vector<WindowRectangle>& rectangles,
                                                 const WindowContextOptions& options,
                                                 const ContextFrame& frame) {
  std::vector<WindowContext> contexts(rectangles.size());
  if (!options.IsValid(nullptr) || cloud.temperature_c.size() != cloud.points_data.size() ||
      !(frame.scale_k > 0.0) || !std::isfinite(frame.scale_k) || !std::isfinite(frame.sign)) {
    return contexts;
  }
  const double factor = frame.sign / frame.scale_k;
  std::vector<ContextAccumulator> accumulators(rectangles.size());
  std::vector<bool> usable(rectangles.size(), false);
  std::vector<WallGroup> groups;
  for (std::size_t r = 0; r < rectangles.size(); ++r) {
    ContextAccumulator& a = accumulators[r];
    if (!a.Init(rectangles[r].wall, rectangles[r].corners_data, options)) continue;
    usable[r] = true;
    auto g = std::find_if(groups.begin(), groups.end(), [&a](const WallGroup& group) {
      return group.normal == a.normal_ && group.offset == a.offset_;
    });
    if (g == groups.end()) {
      groups.emplace_back();
      g = groups.end() - 1;
      g->normal = a.normal_;
      g->offset = a.offset_;
    }
    g->members.push_back(static_cast<int>(r));
    g->depth_lo = std::min(g->depth_lo, a.depth_lo);
    g->depth_hi = std::max(g->depth_hi, a.depth_hi);
    g->u_lo = std::min(g->u_lo, a.u_lo);
    g->u_hi = std::max(g->u_hi, a.u_hi);
  }
  // The rectangles on one wall are each other's neighbours.
  for (const WallGroup& g : groups) {
    for (int r : g.members) {
      for (int q : g.members) {
        if (q != r) accumulators[r].ExcludeNeighbour(accumulators[q]);
      }
    }
  }
  constexpr int kMaxBuckets = 4096;
  for (WallGroup& g : groups) {
    g.bucket_m = std::max(0.5, (g.u_hi - g.u_lo) / kMaxBuckets);
    const int count = static_cast<int>(std::floor((g.u_hi - g.u_lo) / g.bucket_m)) + 1;
    g.buckets.assign(static_cast<std::size_t>(count), {});
    for (int r : g.members) {
      const ContextAccumulator& a = accumulators[r];
      const int first = static_cast<int>(std::floor((a.u_lo - g.u_lo) / g.bucket_m));
      const int last = static_cast<int>(std::floor((a.u_hi - g.u_lo) / g.bucket_m));
      for (int b = std::max(first, 0); b <= std::min(last, count - 1); ++b) {
        g.buckets[b].push_back(r);
      }
    }
  }
  // One pass over the cloud: each point goes to the rectangles of each wall
  // whose box holds it, in cloud order (the same result as one pass each).
  for (std::size_t i = 0; i < cloud.points_data.size(); ++i) {
    const float t = cloud.temperature_c[i];
    const Eigen::Vector3f& p = cloud.points_data[i];
    if (!std::isfinite(t) || !p.allFinite()) continue;
    const Eigen::Vector2d xy(p.x(), p.y());
    const double z = p.z();
    for (const WallGroup& g : groups) {
      const double depth = g.offset - g.normal.dot(xy);  // > 0 behind the wall plane
      if (depth < g.depth_lo || depth > g.depth_hi) continue;
      const Eigen::Vector2d right(-g.normal.y(), g.normal.x());
      const double u = right.dot(xy);
      if (!(u >= g.u_lo && u <= g.u_hi)) continue;
      const int b = std::min(static_cast<int>((u - g.u_lo) / g.bucket_m),
                             static_cast<int>(g.buckets.size()) - 1);
      for (int r : g.buckets[b]) {
        ContextAccumulator& a = accumulators[r];
        if (u < a.u_lo || u > a.u_hi || z < a.z_lo || z > a.z_hi || depth < a.depth_lo ||
            depth > a.depth_hi) {
          continue;
        }
        a.Add(depth, u, z, factor * t);
      }
    }
  }
  for (std::size_t r = 0; r < rectangles.size(); ++r) {
    if (usable[r]) contexts[r] = accumulators[r].Finish();
  }
  return contexts;
}

WindowContext ComputeWindowContext(const ThermalCloud& cloud, const WallLine& wall,
                                   const std::array<Eigen::Vector3d, 4>& corners_data,
                                   const WindowContextOptions& options,
                                   const std::vector<std::array<Eigen::Vector3d, 4>>& neighbours,
                                   const ContextFrame& frame) {
  std::vector<WindowRectangle> rectangles = {WindowRectangle{wall, corners_data}};
  for (const auto& corners : neighbours) rectangles.push_back(WindowRectangle{wall, corners});
  return ComputeWindowContexts(cloud, rectangles, options, frame).front();
}

ContextFrame SeasonFrame(Season season) {
  return ContextFrame{season == Season::kCooling ? -1.0 : 1.0, 1.0};
}

double RoomTemperatureScale(const std::vector<WindowContext>& contexts, double min_scale_k) {
  std::vector<double> frame_contrast, window_contrast;
  for (const WindowContext& c : contexts) {
    if (!c.valid) continue;
    const double window = std::abs(c.wall_c - c.median_c);
    if (std::isfinite(window)) window_contrast.push_back(window);
    const double frame = std::abs(c.wall_c - c.frame_c);
    if (std::isfinite(frame)) frame_contrast.push_back(frame);
  }
  std::vector<double>& chosen = frame_contrast.empty() ? window_contrast : frame_contrast;
  if (chosen.empty()) return kNaN;
  return std::max(internal::Quantile(&chosen, 0.5), min_scale_k);
}

std::vector<float> InFrame(const std::vector<float>& temperature_c, const ContextFrame& frame) {
  std::vector<float> out(temperature_c.size());
  const double factor = frame.sign / frame.scale_k;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<float>(factor * temperature_c[i]);
  }
  return out;
}

double MeasuredSpacing(const std::vector<Eigen::Vector2d>& points) {
  const std::size_t n = points.size();
  if (n < 2) return kNaN;
  Eigen::Vector2d lo = points.front(), hi = lo;
  for (const Eigen::Vector2d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Grid cells of about one mean spacing (at most 2048 per side); the nearest
  // neighbour is searched ring by ring until no closer cell can remain.
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(1e-9);
  const double cell = std::max({std::sqrt(extent.x() * extent.y() / static_cast<double>(n)),
                                extent.x() / 2048.0, extent.y() / 2048.0, 1e-9});
  const int nx = static_cast<int>(extent.x() / cell) + 1,
            ny = static_cast<int>(extent.y() / cell) + 1;
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(nx) * ny);
  auto cell_of = [&](const Eigen::Vector2d& p, int* ix, int* iy) {
    *ix = std::min(nx - 1, static_cast<int>((p.x() - lo.x()) / cell));
    *iy = std::min(ny - 1, static_cast<int>((p.y() - lo.y()) / cell));
  };
  for (std::size_t i = 0; i < n; ++i) {
    int ix = 0, iy = 0;
    cell_of(points[i], &ix, &iy);
    grid[static_cast<std::size_t>(iy) * nx + ix].push_back(static_cast<int>(i));
  }
  std::vector<double> nearest;
  nearest.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    int ix = 0, iy = 0;
    cell_of(points[i], &ix, &iy);
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < std::max(nx, ny) && (r - 1) * cell < best; ++r) {
      for (int y = std::max(0, iy - r); y <= std::min(ny - 1, iy + r); ++y) {
        for (int x = std::max(0, ix - r); x <= std::min(nx - 1, ix + r); ++x) {
          if (std::max(std::abs(x - ix), std::abs(y - iy)) != r) continue;  // ring r only
          for (int j : grid[static_cast<std::size_t>(y) * nx + x]) {
            if (j != static_cast<int>(i)) best = std::min(best, (points[j] - points[i]).norm());
          }
        }
      }
    }
    if (std::isfinite(best)) nearest.push_back(best);
  }
  return nearest.empty() ? kNaN : internal::Quantile(&nearest, 0.5);
}

double MeasuredDepthBack(std::vector<double> depths, double gap_m, double search_limit_m) {
  if (depths.empty()) return kNaN;
  std::sort(depths.begin(), depths.end());
  for (std::size_t i = 1; i < depths.size(); ++i) {
    if (depths[i] - depths[i - 1] > gap_m) return depths[i - 1] + 0.5 * gap_m;
  }
  return search_limit_m;
}

std::vector<std::array<double, kNumContextFeatures>> DetectedWindowsContextFeatures(
    const ThermalCloud& cloud, const WallResult& walls, const std::vector<DetectedWindow>& windows,
    Season season, ContextFrame* frame_out) {
  std::vector<WindowRectangle> rectangles;
  std::vector<int> rectangle_of(windows.size(), -1);
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const int wall = windows[w].wall;
    if (wall < 0 || wall >= static_cast<int>(walls.walls.size())) continue;
    rectangle_of[w] = static_cast<int>(rectangles.size());
    rectangles.push_back(WindowRectangle{walls.walls[wall], windows[w].corners_data});
  }
  // First pass in the season's frame for the room's scale, then the room's frame.
  ContextFrame frame = SeasonFrame(season);
  const WindowContextOptions options;
  const double scale =
      RoomTemperatureScale(ComputeWindowContexts(cloud, rectangles, options, frame));
  if (std::isfinite(scale)) frame.scale_k = scale;
  if (frame_out != nullptr) *frame_out = frame;
  const std::vector<WindowContext> contexts =
      ComputeWindowContexts(cloud, rectangles, options, frame);
  std::vector<std::array<double, kNumContextFeatures>> features(windows.size(),
                                                                NoContextFeatures());
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (rectangle_of[w] >= 0) features[w] = ContextFeatures(contexts[rectangle_of[w]]);
  }
  return features;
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
  // Floors in frame units (a tenth, a twentieth of the room's frame contrast).
  const double scale = std::abs(contrast) + 0.1;
  const double spread = context.q95_c - context.q05_c + 0.06;
  f[kColdness] = std::log(std::max(contrast, 0.0) + 0.05);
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
  // Leak features: the coldest edge strip against the window's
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
  // The pane alone (NaN propagates).
  f[kGlassEdgeDrop] = std::clamp(context.glass_edge_drop_k / context.glass_scale_k, -4.0, 4.0);
  if (std::isnan(context.glass_edge_drop_k) || std::isnan(context.glass_scale_k)) {
    f[kGlassEdgeDrop] = kNaN;
  }
  f[kGlassDipFraction] = std::log(context.glass_dip_fraction + 0.01);
  f[kGlassStreak] = std::log(context.glass_streak_k / context.glass_scale_k + 0.005);
  // The lean of the sash from the laser's depths (NaN propagates).
  if (context.height_m > 0.0) {
    f[kSashLean] = std::clamp(
        (context.bottom_depth_m - context.top_depth_m) / (0.75 * context.height_m), -1.0, 1.0);
  }
  return f;
}

}  // namespace thermo::core
