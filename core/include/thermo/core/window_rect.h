// Stage 7 (paper §III-B, last paragraph): a rectangle per window cluster and
// its octree subsample for labeling.
//  - kPaper: the window plane by dropping the axis (x, y or z) with the
//    smallest variance, extents = the extreme values of the two other axes,
//    the dropped coordinate set to the cluster mean.
//  - kRobust: extents from the q / 1−q quantiles of the cluster's core (see
//    core_fraction) in the wall's
//    (u, z) coordinates (widened by 1/(1−2q), exact for uniform density),
//    corners snapped onto the detected wall plane; clusters on the same wall
//    whose rectangles overlap or nearly touch are merged (glass and frame
//    pieces); rectangles are then snapped to the holes in the wall that the
//    rays through the window leave (opening.h) — the cold air below an open
//    window is cold but not a hole; rectangles that are too small or not on a
//    wall are dropped. Split openings are bridged (BridgeOccludedGaps),
//    openings partly hidden by an object are extended into its shadow
//    (FillShadowedOpenings), and an opening no rectangle owns goes to a
//    touching rectangle without one (claim_touching_openings).
// Then OctreeSubsample picks samples_per_window points with finite temperature
// (kPaper: from the cluster; kRobust: from every wall point inside the
// rectangle, so the warm parts of an open window are labeled too).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "thermo/core/clustering.h"
#include "thermo/core/opening.h"
#include "thermo/core/thermal_cloud.h"
#include "thermo/core/types.h"
#include "thermo/core/wall_filter.h"

namespace thermo::core {

struct WindowRectOptions {
  Variant variant = Variant::kRobust;
  double quantile = 0.02;  // kRobust: lower/upper extent quantile
  // kRobust: extents come from the cluster's core, the points whose contrast to
  // the wall's median temperature is at least this fraction of the cluster's
  // 95 %-quantile contrast (drops the mildly cooled wall below an open window;
  // keeps the glass of a damaged window whose leaks are colder still). 0 = all.
  double core_fraction = 0.35;
  double merge_gap_m = 0.15;  // kRobust: merge rectangles closer than this on one wall
  // kRobust: rectangles narrower or lower than MinWindowSize(opening) are
  // dropped (see there).
  double max_wall_distance_m = 0.4;  // kRobust: cluster mean farther from its wall: dropped
  int samples_per_window = 64;       // octree subsample size
  std::uint64_t seed = 0;
  // kRobust: snap rectangles to the wall openings (opening.h). Each opening
  // goes to the rectangle it overlaps most (when at least min_opening_overlap
  // of the opening's area lies inside it); a rectangle with openings becomes
  // one window per group of its openings (openings closer than merge_gap_m
  // group), a rectangle touching another's opening is merged into it, and a
  // rectangle without any opening keeps its temperature extents.
  bool use_openings = true;
  double min_opening_overlap = 0.3;
  // kRobust: an opening no rectangle overlaps by
  // min_opening_overlap goes to a rectangle without an opening that touches it
  // (opening grown by merge_gap_m), e.g. the cold air below an open window;
  // false: such a rectangle stays a window of its own beside an orphan opening.
  bool claim_touching_openings = true;
  // kRobust: an opening no rectangle owns becomes a window when the median
  // temperature of the wall points inside it differs from the wall's
  // reference temperature by at least this (a closed window the threshold
  // missed). 0: a hole in the wall that rays pass through is a window
  // whatever its contrast — closed low-U glazing at a small ΔT differs from
  // the wall by 0.3–0.7 K (measured: regression_gen_0052 w2, 0055 w2, 0018
  // w2), below any contrast threshold; the labeling decides.
  // With 0 the opening needs no wall point with a temperature either (a window
  // within the scanner's 1.5 m minimum range has none: gen_0039 w4,
  // station_near_wall w1); with > 0 it needs at least 20.
  double orphan_min_contrast_k = 0.0;
  OpeningOptions opening;
  // kRobust: each wall's own temperature, the reference of
  // the core contrast and the orphan test. NaN (default): the median of the
  // wall's points outside the clusters. DetectWindows passes the threshold
  // stage's ThresholdResult::wall_reference_c.
  std::array<double, 4> wall_reference_c{
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  bool IsValid(std::string* error) const;
};

struct WindowRectResult {
  std::vector<DetectedWindow> windows;  // ordered by wall, then along the wall
  std::size_t merged = 0;               // clusters merged into another
  std::size_t dropped = 0;              // implausible rectangles
  std::size_t snapped = 0;              // windows whose extents come from an opening
  std::size_t openings = 0;             // openings found in the walls
};

// Wall-frame coordinate along wall (left to right seen from inside): u = r·p
// with r = (−n_y, n_x).
double WallU(const WallLine& wall, const Eigen::Vector3f& point);

// The point of wall at along-wall coordinate u and height z, frame D.
Eigen::Vector3d WallPoint(const WallLine& wall, double u, double z);

// The smallest window (width and height) the robust rectangles keep: two
// link distances of the hole map (2 · link_cells · cell_m), the smallest
// extent at which the map tells a hole from the mixed returns along an
// object's edge; smaller cold patches are sash gaps and corners.
double MinWindowSize(const OpeningOptions& opening);

// Rectangles and subsamples of clusters. Preconditions: walls.ok, the
// clusters index cloud, wall_points was computed on the same cloud and walls.
WindowRectResult FitWindowRectangles(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                     const WallResult& walls, const WallFilterResult& wall_points,
                                     const WindowRectOptions& options);

// The options the robust rectangles compute the walls' ray crossings with
// (options.opening, its beyond_m at least the wall filter's inside band).
OpeningOptions CrossingOptions(const WindowRectOptions& options,
                               const WallFilterResult& wall_points);

// The same with the crossings already computed (ComputeWallCrossings with
// CrossingOptions on the same cloud and walls), for a caller that needs them
// before the rectangles too (detection's season vote): one pass over the
// cloud instead of two. Identical results to the overload above.
WindowRectResult FitWindowRectangles(const ThermalCloud& cloud, const ClusteringResult& clusters,
                                     const WallResult& walls, const WallFilterResult& wall_points,
                                     const WindowRectOptions& options,
                                     const std::vector<WallCrossing>& crossings);

}  // namespace thermo::core
