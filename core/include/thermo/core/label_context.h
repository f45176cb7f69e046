// The surroundings of a detected window that the robust labeling uses besides
// its 64 octree samples (issue 8): the temperature of the wall around it, of
// the wall strip below it, and robust statistics of every mapped point inside
// its rectangle (rows, edge band, centre). The physics (DESIGN.md §7) says
// where each state puts its cold: an open or tilted window lets cold air fall
// down the wall below it and has a vertical gradient on the sash; a closed
// pane sits near T_si with the frame as a colder rim; a damaged pane is
// colder than the wall in streaks from its edges. The features below turn
// these into numbers that do not depend on the room's ΔT (ratios of
// temperature differences), except `coldness`, whose spread the fitted width
// absorbs. Nothing here uses ground truth: only the cloud, the wall line and
// the rectangle the detector found.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "thermo/core/pipeline.h"
#include "thermo/core/thermal_cloud.h"

namespace thermo::core {

// Regions around a window rectangle (metres, in the wall's u/z coordinates and
// the depth d behind the wall plane, d > 0 outside).
struct WindowContextOptions {
  double wall_band_m = 0.08;          // |d| of a point on the wall surface
  double window_depth_min_m = -0.05;  // window points: d in [min, max] (glass sits
  double window_depth_max_m = 0.35;   //   ~0.15 m behind; the outdoors is beyond)
  double ring_inner_m = 0.2;          // wall reference: from this far outside the rectangle …
  double ring_outer_m = 1.0;          // … to this far, at or above the sill height
  double below_gap_m = 0.08;          // strip below: from this far under the sill …
  double below_depth_m = 0.5;         // … to this far, over the central 80 % of the width
  double edge_band_m = 0.08;          // edge band of the rectangle (frame, gaps)
  double centre_margin_m = 0.2;       // centre: at least this far from every edge
  int min_points = 20;                // fewer points in a region: that region unknown
  double fine_cell_m = 0.02;          // cell of the fine roughness grid
  // --- Added in session 4: where leaks start (sim: cold fingers grow from the
  // glass edge, 6 cm inside the frame's outer edge, up to 0.5 m inward). ---
  double leak_band_m = 0.2;    // a point this close to its nearest edge belongs to that edge
  double leak_inner_m = 0.05;  // streak profile / cold fraction: from this far inside …
  double leak_outer_m = 0.15;  // … to this far (past the frame, where fingers start)
  double streak_bin_m = 0.02;  // bins of the along-edge profile
  int streak_half_window = 5;  // bins either side of the profile's running median
  // --- Added in session 5: a tilted sash leans into the room about its sill
  // hinge (sim: up to 15° at full opening, the top 0.2–0.4 m in front of the
  // wall plane), out of the depth band above. The top/bottom quarters and the
  // depth profile use a band whose front edge moves forward with the height
  // above the sill: d >= window_depth_min_m − sash_lean_max·(z − z0). ---
  double sash_lean_max = 0.47;  // tan 25°: the steepest lean followed
  // --- Session 6: the wall reference and the strip below leave out the
  // neighbourhood of the other rectangles on the same wall (ComputeWindowContexts):
  // an open neighbour's cold air and frame are not this window's wall (measured:
  // regression_gen_0013 w1, 0.44 m from a tilted window, read 0.95 K warmer than
  // its wall ring and was labelled damaged). ---
  double neighbour_margin_m = 0.3;
  // The pane (session 6): its depth is the median d of the window points at
  // d >= glass_min_depth_m; glass points lie within glass_tolerance_m of it, frame
  // and reveal points between frame_min_depth_m and the pane minus
  // frame_gap_m. Leaks show on the glass near an edge (sim: cold fingers from
  // the glass edge inward), so the glass statistics leave out the reveal that
  // an oblique view sees along one side.
  double glass_min_depth_m = 0.05;
  double glass_tolerance_m = 0.015;
  double frame_min_depth_m = 0.01;
  double frame_gap_m = 0.025;
  double glass_near_from_m = 0.06;   // near an edge: this far from it …
  double glass_near_to_m = 0.16;     // … to this far
  double glass_inner_from_m = 0.25;  // the same edge's inner glass: this far …
  double glass_inner_to_m = 0.45;    // … to this far
  double glass_end_margin_m = 0.15;  // the near band leaves out this much of each end (corners)
  double dip_share = 0.08;           // a dip: colder than the running median by
  double dip_floor_k = 0.2;          //   dip_share·glass scale + dip_floor_k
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
  // --- Added in session 4: per edge (0 bottom, 1 right = larger u, 2 top,
  // 3 left), over the points nearer that edge than any other and within
  // leak_band_m of it; NaN where an edge had too few points. ---
  std::array<double, 4> edge_q10_c{};     // 10 % quantile of the edge strip
  std::array<double, 4> edge_streak_k{};  // RMS of the along-edge profile (streak_bin_m bins
                                          //   at leak_inner_m…leak_outer_m) about its running
                                          //   median: cold fingers at a lattice along the edge
  double edge_fine_deviation_k = 0.0;     // q90 of the fine grid's deviation, leak band cells only
  double edge_cold_fraction = 0.0;        // share of leak_inner…leak_outer points colder than
                                          //   median − 0.25·(|wall − median| + 0.5 K)
  // --- Added in session 5: medians of the depth d (m) of the top and bottom
  // quarters' points in the leaning band (sash_lean_max); NaN with too few. ---
  double top_depth_m = 0.0;
  double bottom_depth_m = 0.0;
  double height_m = 0.0;  // the rectangle's height
  // --- Session 6: the pane and the frame (options' glass_* and frame_*). ---
  int glass_points = 0;
  double glass_depth_m = 0.0;      // NaN with too few points behind glass_min_depth_m
  double frame_c = 0.0;            // median of the frame and reveal points (NaN: too few)
  double glass_scale_k = 0.0;      // max(|wall − median|, |wall − frame|) + 0.5 K: the window's
                                   //   temperature scale, which the frame keeps ∝ ΔT when the
                                   //   pane itself is near the wall's temperature (low U)
  double glass_edge_drop_k = 0.0;  // max over edges of (inner glass median − near glass q10)
  double glass_dip_fraction = 0.0;  // max over edges of the share of the near band's 2 cm bins
                                    //   colder than their running median by a dip
  double glass_streak_k = 0.0;      // max over edges of the RMS of those residuals
};

// Computes the context of the rectangle `corners_data` (DetectedWindow order:
// bottom-left, bottom-right, top-right, top-left) on `wall` from every finite
// point of `cloud`. Never throws; a rectangle with too few points gives
// valid == false, and so do invalid options.
// `neighbours`: the other rectangles on the same wall, whose neighbourhoods
// (neighbour_margin_m) the wall reference and the strip below leave out.
WindowContext ComputeWindowContext(
    const ThermalCloud& cloud, const WallLine& wall,
    const std::array<Eigen::Vector3d, 4>& corners_data, const WindowContextOptions& options = {},
    const std::vector<std::array<Eigen::Vector3d, 4>>& neighbours = {});

// A rectangle on a wall line for ComputeWindowContexts.
struct WindowRectangle {
  WallLine wall;
  std::array<Eigen::Vector3d, 4> corners_data{};
};

// ComputeWindowContext of every rectangle in one pass over the cloud (session
// 5): the points are sorted to the rectangles through a grid along each wall,
// so the cost is O(points × walls + Σ points near each rectangle) instead of
// O(points × rectangles); each context equals ComputeWindowContext's exactly
// with the other rectangles on the same wall line (bitwise equal normal and
// offset) as its neighbours.
std::vector<WindowContext> ComputeWindowContexts(const ThermalCloud& cloud,
                                                 const std::vector<WindowRectangle>& rectangles,
                                                 const WindowContextOptions& options = {});

// The context features, each a dimensionless or log-kelvin number; NaN where
// its regions are unknown (the labeling then leaves that feature out).
enum ContextFeature {
  kColdness = 0,   // log(max(wall − median, 0) + 0.25 K): how much colder than the wall
  kBelowCooling,   // (wall − below)/(|wall − median| + 0.5 K): cold air falling below the sill
  kVerticalTilt,   // (top − bottom)/(q95 − q05 + 0.3 K): sign and size of the vertical gradient
                   // (session 5: top/bottom quarters from the leaning band, so that a widely
                   // tilted sash in front of the wall plane still has both)
  kEdgeContrast,   // (centre − edge)/(|wall − median| + 0.5 K): a cold rim (frame, gaps)
  kFill,           // log(density inside / density of the wall ring + 0.05): an opening
                   // shows the outdoors beyond the glass band, so an open window is sparse
  kColdTail,       // (median − q05)/(|wall − median| + 0.5 K): a few much colder points
                   // (streaks, fingers) against a uniform pane
  kFineRoughness,  // log(q90 of |cell − median of its 8 neighbours| / (q95 − q05 + 0.3 K)
                   // + 0.005) on a grid of fine_cell_m cells: sharp-sided streaks
  // Session 4, leak features where leaks start (the edge strips):
  kEdgeColdMax,        // max over edges of (median − edge q10)/(|wall − median| + 0.5 K)
  kEdgeColdRange,      // (max − min) over edges of the same: one leaky edge against the others
  kEdgeStreak,         // log(max over edges of edge_streak_k/(|wall − median| + 0.5 K) + 0.005)
  kEdgeFineRoughness,  // kFineRoughness on the leak band's cells only
  kEdgeColdFraction,   // log(edge_cold_fraction + 0.005)
  // Session 5, the laser's depth structure:
  kSashLean,  // (bottom_depth − top_depth)/(0.75 · height): the tangent of a sash leaning
              // into the room about its sill hinge (tilted ≈ sin 15°·opening, a closed or
              // damaged pane ≈ 0: a cold top without a lean is not a tilted sash)
  // Session 6, the pane alone (glass points, reveal and frame left out):
  kGlassEdgeDrop,     // clamp(glass_edge_drop_k / glass_scale_k, −4, 4): an edge colder than
                      //   the same edge's inner glass (a closed pane's edge loss is 4 cm deep)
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
// on. Entry k belongs to windows[k].
std::vector<std::array<double, kNumContextFeatures>> DetectedWindowsContextFeatures(
    const ThermalCloud& cloud, const WallResult& walls, const std::vector<DetectedWindow>& windows);

// Every feature unknown (NaN): a window labelled from its samples alone.
std::array<double, kNumContextFeatures> NoContextFeatures();

}  // namespace thermo::core
