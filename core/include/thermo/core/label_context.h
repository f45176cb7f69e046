// The surroundings of a detected window that the robust labeling uses besides
// its 64 octree samples: the temperature of the wall around it, of
// the wall strip below it, and robust statistics of every mapped point inside
// its rectangle (rows, edge band, centre). The physics (docs/physics-families.md) says
// where each state puts its cold: an open or tilted window lets cold air fall
// down the wall below it and has a vertical gradient on the sash; a closed
// pane sits near T_si with the frame as a colder rim; a damaged pane is
// colder than the wall in streaks from its edges. The features below turn
// these into numbers that do not depend on the room's ΔT or season by
// construction: every temperature is first put into the room's own frame
// (ContextFrame: t' = sign·t / scale, sign from the season the detection
// found, so "cold" always means "towards the outdoors", and scale the room's
// wall-to-frame contrast, ∝ ΔT whatever the glazing), then the features are
// ratios of differences or logs of frame-unit differences. Nothing here uses
// ground truth: only the cloud, the wall line, the rectangle the detector
// found and the detected season.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"
#include "thermo/core/types.h"

namespace thermo::core {

// Regions around a window rectangle (metres, in the wall's u/z coordinates and
// the depth d behind the wall plane, d > 0 outside). Temperatures below are in
// frame units (ContextFrame). core/README.md lists how each length is obtained.
struct WindowContextOptions {
  double wall_band_m = 0.08;          // |d| of a point on the wall surface
  double window_depth_min_m = -0.05;  // window points: d in [min, max]; max is the
  double window_depth_max_m = 0.6;    //   search limit, the band's back is measured
                                      //   (MeasuredDepthBack) from the rectangle's depths
  double ring_inner_m = 0.2;          // wall reference: from this far outside the rectangle …
  double ring_outer_m = 1.0;          // … to this far, at or above the sill height
  double below_gap_m = 0.08;          // strip below: from this far under the sill …
  double below_depth_m = 0.5;         // … to this far, over the central 80 % of the width
  double edge_band_m = 0.08;          // edge band of the rectangle (frame, gaps)
  double centre_margin_m = 0.2;       // centre: at least this far from every edge
  int min_points = 20;                // fewer points in a region: that region unknown
  // The fine roughness grid's cell, the along-edge profiles' bins and the
  // glass depth tolerance are spacing_multiple × the rectangle's measured point
  // spacing (the median nearest-neighbour distance of its points in (u, z),
  // MeasuredSpacing), never below min_cell_m: a texture finer than the scan
  // cannot be resolved, and a scan twice as dense gives the same features.
  double spacing_multiple = 2.0;
  double min_cell_m = 0.005;
  // Leak statistics over the points near an edge: bands as fractions of the
  // rectangle's smaller side (a pane's edge zone scales with the pane).
  double leak_band_share = 0.2;    // a point this close to its nearest edge belongs to that edge
  double leak_inner_share = 0.05;  // streak profile / cold fraction: from this far inside …
  double leak_outer_share = 0.15;  // … to this far
  int streak_half_window = 5;      // bins either side of the profile's running median
  // A sash leaning into the room about its sill hinge is out of the depth band
  // above; the top/bottom quarters and the depth profile use a band whose
  // front edge moves forward with the height above the sill:
  // d >= window_depth_min_m − sash_lean_max·(z − z0). 1 = 45°, the geometric
  // limit beyond which a sash no longer reads as a lean of the pane.
  double sash_lean_max = 1.0;
  // The wall reference and the strip below leave out the neighbourhood of the
  // other rectangles on the same wall (ComputeWindowContexts): an open
  // neighbour's cold air and frame are not this window's wall.
  double neighbour_margin_m = 0.3;
  // The pane: its depth is the median d of the window points at d >=
  // glass_min_depth_m; glass points lie within the measured tolerance (the
  // spread of the depths around that median, ≥ one cell) of it, frame and
  // reveal points between frame_min_depth_m and the pane minus twice that
  // tolerance. The glass statistics leave out the reveal that an oblique view
  // sees along one side. Near/inner bands are shares of the smaller side.
  double glass_min_depth_m = 0.05;
  double frame_min_depth_m = 0.01;
  double glass_near_from_share = 0.05;   // near an edge: this far from it …
  double glass_near_to_share = 0.15;     // … to this far
  double glass_inner_from_share = 0.25;  // the same edge's inner glass: this far …
  double glass_inner_to_share = 0.45;    // … to this far
  double glass_end_share = 0.15;         // the near band leaves out this much of each end
  double dip_share = 0.08;               // a dip: colder than the running median by
  double dip_floor = 0.05;               //   dip_share·glass scale + dip_floor (frame units)
  bool IsValid(std::string* error) const;
};

// Medians and quantiles (°C) of the regions; NaN where a region had fewer than
// min_points points.
struct WindowContext {
  bool valid = false;  // the window region itself had enough points
  int window_points = 0;
  int wall_points = 0;
  int below_points = 0;
  double wall_c = 0.0;    // median of the wall ring around the window
  double below_c = 0.0;   // median of the wall strip below the sill
  double median_c = 0.0;  // median of the window's points
  double q05_c = 0.0;     // 5 % and 95 % quantiles of the window's points
  double q95_c = 0.0;
  double top_c = 0.0;             // median of the top quarter of the rectangle
  double bottom_c = 0.0;          // median of the bottom quarter
  double edge_c = 0.0;            // median of the edge band
  double centre_c = 0.0;          // median of the centre
  double fine_deviation_k = 0.0;  // q90 of the fine grid's neighbour deviation (NaN: too few)
  double window_area_m2 = 0.0;    // the rectangle
  double ring_area_m2 = 0.0;      // the wall ring (before any clipping by corners or ceiling)
  // Per edge (0 bottom, 1 right = larger u, 2 top, 3 left), over the points
  // nearer that edge than any other and within the leak band of it; NaN where
  // an edge had too few points.
  std::array<double, 4> edge_q10_c{};     // 10 % quantile of the edge strip
  std::array<double, 4> edge_streak_k{};  // RMS of the along-edge profile (one-cell bins
                                          //   in the leak inner…outer band) about its running
                                          //   median: cold fingers at a lattice along the edge
  double edge_fine_deviation_k = 0.0;     // q90 of the fine grid's deviation, leak band cells only
  double edge_cold_fraction = 0.0;        // share of the leak inner…outer points colder than
                                          //   median − 0.25·(|wall − median| + 0.1)
  // Medians of the depth d (m) of the top and bottom quarters' points in the
  // leaning band (sash_lean_max); NaN with too few.
  double top_depth_m = 0.0;
  double bottom_depth_m = 0.0;
  double height_m = 0.0;  // the rectangle's height
  // The measured length scales (core/README.md).
  double spacing_m = 0.0;     // median nearest-neighbour distance of the window's points
  double cell_m = 0.0;        // spacing_multiple · spacing_m (≥ min_cell_m)
  double depth_back_m = 0.0;  // back of the window's depth band (MeasuredDepthBack)
  // The pane and the frame (options' glass_* and frame_*).
  int glass_points = 0;
  double glass_depth_m = 0.0;       // NaN with too few points behind glass_min_depth_m
  double frame_c = 0.0;             // median of the frame and reveal points (NaN: too few)
  double glass_scale_k = 0.0;       // max(|wall − median|, |wall − frame|) + 0.1: the window's
                                    //   temperature scale (frame units)
  double glass_edge_drop_k = 0.0;   // max over edges of (inner glass median − near glass q10)
  double glass_dip_fraction = 0.0;  // max over edges of the share of the near band's bins
                                    //   colder than their running median by a dip
  double glass_streak_k = 0.0;      // max over edges of the RMS of those residuals
};

// The room's temperature frame: a context sees t' = sign·(t − 0)/scale_k.
// sign = −1 in the cooling season (DetectionResult::season), so a warm
// window in summer reads like a cold one in winter; scale_k = the room's
// wall-to-frame contrast (RoomTemperatureScale), so a room with twice the ΔT
// gives the same features. Offsets cancel in every feature (differences only).
struct ContextFrame {
  double sign = 1.0;
  double scale_k = 1.0;  // > 0
};

// sign of `season` (kCooling: −1, else +1) with scale 1.
ContextFrame SeasonFrame(Season season);

// The room's temperature scale from contexts computed in a frame of scale 1:
// the median over the valid contexts with a measured frame of |wall − frame|
// (the frame profile's U is the same on every window, so this contrast is ∝ ΔT
// and independent of the glazing); without any frame, the median of
// |wall − median|; NaN without any valid context. Values below
// `min_scale_k` (the thermal camera's noise floor) are raised to it.
double RoomTemperatureScale(const std::vector<WindowContext>& contexts, double min_scale_k = 0.05);

// t' = frame.sign · t / frame.scale_k of every temperature (NaN stays NaN).
std::vector<float> InFrame(const std::vector<float>& temperature_c, const ContextFrame& frame);

// The measured point spacing (m) of points in a plane: the median over the
// points of the distance to their nearest other point; NaN with fewer than 2.
double MeasuredSpacing(const std::vector<Eigen::Vector2d>& points);

// The back of a window's depth band from its points' depths d (m) in [front,
// search limit]: the depth after which the sorted depths leave a gap wider than
// `gap_m` (the pane and reveal end, the outdoors begins far behind); the
// search limit when there is no such gap; NaN without depths.
double MeasuredDepthBack(std::vector<double> depths, double gap_m, double search_limit_m);

// Computes the context of the rectangle `corners_data` (DetectedWindow order:
// bottom-left, bottom-right, top-right, top-left) on `wall` from every finite
// point of `cloud`. Never throws; a rectangle with too few points gives
// valid == false, and so do invalid options.
// `neighbours`: the other rectangles on the same wall, whose neighbourhoods
// (neighbour_margin_m) the wall reference and the strip below leave out.
WindowContext ComputeWindowContext(
    const ThermalCloud& cloud, const WallLine& wall,
    const std::array<Eigen::Vector3d, 4>& corners_data, const WindowContextOptions& options = {},
    const std::vector<std::array<Eigen::Vector3d, 4>>& neighbours = {},
    const ContextFrame& frame = {});

// A rectangle on a wall line for ComputeWindowContexts.
struct WindowRectangle {
  WallLine wall;
  std::array<Eigen::Vector3d, 4> corners_data{};
};

// ComputeWindowContext of every rectangle in one pass over the cloud: the points are sorted to the
// rectangles through a grid along each wall, so the cost is O(points × walls + Σ points near each
// rectangle) instead of O(points × rectangles); each context equals ComputeWindowContext's exactly
// with the other rectangles on the same wall line (bitwise equal normal and
// offset) as its neighbours.
// Temperatures enter in `frame`.
std::vector<WindowContext> ComputeWindowContexts(const ThermalCloud& cloud,
                                                 const std::vector<WindowRectangle>& rectangles,
                                                 const WindowContextOptions& options = {},
                                                 const ContextFrame& frame = {});

// The context features, each a dimensionless or log-kelvin number; NaN where
// its regions are unknown (the labeling then leaves that feature out).
enum ContextFeature {
  kColdness = 0,   // log(max(wall − median, 0) + 0.05): how much colder than the wall
  kBelowCooling,   // (wall − below)/(|wall − median| + 0.1): cold air falling below the sill
  kVerticalTilt,   // (top − bottom)/(q95 − q05 + 0.06): sign and size of the vertical gradient
                   // (top/bottom quarters from the leaning band, so that a widely tilted
                   // sash in front of the wall plane still has both)
  kEdgeContrast,   // (centre − edge)/(|wall − median| + 0.1): a cold rim (frame, gaps)
  kFill,           // log(density inside / density of the wall ring + 0.05): an opening
                   // shows the outdoors beyond the glass band, so an open window is sparse
  kColdTail,       // (median − q05)/(|wall − median| + 0.1): a few much colder points
                   // (streaks, fingers) against a uniform pane
  kFineRoughness,  // log(q90 of |cell − median of its 8 neighbours| / (q95 − q05 + 0.06)
                   // + 0.005) on a grid of measured cells: sharp-sided streaks
  // Leak features where leaks start (the edge strips):
  kEdgeColdMax,        // max over edges of (median − edge q10)/(|wall − median| + 0.1)
  kEdgeColdRange,      // (max − min) over edges of the same: one leaky edge against the others
  kEdgeStreak,         // log(max over edges of edge_streak_k/(|wall − median| + 0.1) + 0.005)
  kEdgeFineRoughness,  // kFineRoughness on the leak band's cells only
  kEdgeColdFraction,   // log(edge_cold_fraction + 0.005)
  // The laser's depth structure:
  kSashLean,  // (bottom_depth − top_depth)/(0.75 · height): the tangent of a sash leaning
              // into the room about its sill hinge (tilted ≈ sin 15°·opening, a closed or
              // damaged pane ≈ 0: a cold top without a lean is not a tilted sash)
  // The pane alone (glass points, reveal and frame left out):
  kGlassEdgeDrop,     // clamp(glass_edge_drop_k / glass_scale_k, −4, 4): an edge colder than
                      //   the same edge's inner glass
  kGlassDipFraction,  // log(glass_dip_fraction + 0.01): cold fingers along an edge
  kGlassStreak,       // log(glass_streak_k / glass_scale_k + 0.005)
  kNumContextFeatures
};
const char* ToString(ContextFeature feature);  // "coldness", "below_cooling", …

std::array<double, kNumContextFeatures> ContextFeatures(const WindowContext& context);

// The context features of every detected window (NoContextFeatures for a
// window whose `wall` is not a wall of `walls`) in one pass over the cloud
// (ComputeWindowContexts; the windows on one wall are each other's
// neighbours): what RunPipeline hands the labeling, and what the fit trains
// on. Entry k belongs to windows[k]. Two passes: contexts in SeasonFrame(season)
// give RoomTemperatureScale, then the features come from contexts in the room's
// frame, which *frame receives (when not null) for the labeling's samples.
std::vector<std::array<double, kNumContextFeatures>> DetectedWindowsContextFeatures(
    const ThermalCloud& cloud, const WallResult& walls, const std::vector<DetectedWindow>& windows,
    Season season = Season::kHeating, ContextFrame* frame = nullptr);

// Every feature unknown (NaN): a window labelled from its samples alone.
std::array<double, kNumContextFeatures> NoContextFeatures();

}  // namespace thermo::core
