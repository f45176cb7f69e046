// Window openings as holes in the walls (robust variant of stage 7). A ray
// that returns from beyond a wall plane (outdoors seen through an open sash or
// transmitting glass, recessed glass, the frame or the reveal) crossed that
// plane inside the wall's opening, because the wall itself is opaque. The
// crossing points of such rays, in the wall's (u, z) coordinates, fill the
// opening; their connected components on a grid give the opening rectangles.
// Each ray starts at its point's station origin (ThermalCloud::station), or at
// the origin of D when the cloud carries no stations.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/pipeline.h"
#include "thermo/core/thermal_cloud.h"

namespace thermo::core {

struct OpeningOptions {
  // A point counts as beyond a wall when n·p − offset < −beyond_m (the wall's
  // own points scatter within ± the wall filter's inside band).
  double beyond_m = 0.03;
  // Crossings farther than this outside the neighbouring walls are ignored.
  double lateral_margin_m = 0.05;
  double cell_m = 0.05;            // grid cell of the hole map in (u, z)
  int link_cells = 2;              // occupied cells at most this many cells apart connect
  std::size_t min_crossings = 40;  // smaller components are noise (mixed returns)
  double trim_quantile = 0.002;    // extents: this / 1 − this quantile of the crossings
  // Added (session 4), BridgeOccludedGaps: openings of one wall at most
  // bridge_max_gap_m apart along it, overlapping in z by at least
  // bridge_min_z_overlap of the lower one, merge when fewer than
  // bridge_max_wall_fraction of the rays aimed at the gap between them end on
  // the wall (within ± bridge_wall_band_m of its plane) and at least
  // bridge_min_rays such rays exist, and the merged opening is at most
  // bridge_max_width_m wide (a box against the wall between two windows hides
  // the gap too: regression_gen_0002 w3/w4, 3.21 m merged; the generator's
  // windows are at most 1.8 m wide). 0 gap disables bridging.
  double bridge_max_gap_m = 0.4;
  double bridge_max_width_m = 2.0;
  double bridge_min_z_overlap = 0.5;
  double bridge_max_wall_fraction = 0.2;
  double bridge_wall_band_m = 0.05;
  std::size_t bridge_min_rays = 20;
  // Added (session 5): a gap with fewer than bridge_min_rays returns of which
  // none is on the wall is bridged too (subject to the width and z tests): no
  // ray saw a wall there. Measured: regression_gen_0019 w5, a closed window
  // whose middle third returned nothing (the beams through the glass went to
  // the sky), leaving two openings 0.11 m apart; the left one alone was the
  // detection (IoU 0.48). false: such gaps stay.
  bool bridge_void_gaps = true;
  // Added (session 5), FillShadowedOpenings: an opening at least
  // shadow_min_extent_m in both directions whose side borders a part of its
  // wall that no ray reached (fewer than shadow_void_fraction of the grid cells
  // of each strip beyond it hold a wall point or a crossing) is extended into
  // that shadow, cell_m by cell_m, while its extent in that direction is below
  // shadow_fill_size_m (0 disables). See FillShadowedOpenings.
  double shadow_fill_size_m = 1.2;
  double shadow_min_extent_m = 0.15;
  double shadow_void_fraction = 0.8;
  // A void cell counts as shadow only when some station is farther from it
  // than the scanner's minimum range (estimated from the cloud) plus this.
  double shadow_min_range_margin_m = 0.15;
  bool IsValid(std::string* error) const;
};

// The point where the ray to cloud point `point` crossed wall `wall`'s plane.
struct WallCrossing {
  int wall = -1;
  double u = 0.0;  // WallU coordinate (see window_rect.h)
  double z = 0.0;
  std::uint32_t point = 0;
};

// A connected hole in one wall, extents in (u, z).
struct Opening {
  int wall = -1;
  double u0 = 0.0, u1 = 0.0, z0 = 0.0, z1 = 0.0;
  std::size_t crossings = 0;
};

// Crossings of every ray that ends beyond a wall plane: the first wall plane
// the ray crosses (from its station origin), if the origin is inside that wall
// and the crossing lies between the neighbouring walls. Precondition:
// walls.ok and cloud.IsConsistent(). Deterministic, in point order.
std::vector<WallCrossing> ComputeWallCrossings(const ThermalCloud& cloud, const WallResult& walls,
                                               const OpeningOptions& options);

// Connected components of the crossings per wall (grid cells with a crossing,
// linked within link_cells), with at least min_crossings crossings; ordered by
// wall, then u0. Never allocates more than ~4 million cells (coarser cells then).
std::vector<Opening> FindOpenings(const std::vector<WallCrossing>& crossings,
                                  const OpeningOptions& options);

// Added (session 4): merges neighbouring openings of one wall that an object in
// front of the wall splits, so one window is one opening. The sash of an open
// window swung into the room hides a vertical strip of its own opening from
// the station: the opening's crossings form two parts 0.15–0.25 m apart
// (measured: regression_gen_0004 w1, 0037 w1, 0045 w1). Two real windows are
// as close (gen_0029 w2/w3, 0.21 m), so the gap's width does not tell them
// apart; what does is where the rays aimed at the gap end: on the wall strip
// between two windows, or in front of the wall on the sash (see the bridge_*
// options). One pass over the points (O(points · openings)); the result is
// ordered like FindOpenings'. Precondition: walls.ok, cloud.IsConsistent().
std::vector<Opening> BridgeOccludedGaps(const ThermalCloud& cloud, const WallResult& walls,
                                        std::vector<Opening> openings,
                                        const OpeningOptions& options);

// Added (session 5): openings partly hidden by an object in front of the wall
// are extended into its shadow. An object between the station and a window
// (a cabinet, a box) leaves a region of the wall that no ray reached: no wall
// point, no crossing. The opening then ends at the shadow's edge, not at the
// window's, and covers 30–50 % of the window (measured, session 4: damaged
// and tilted windows regression_gen_0000 w4, 0033 w5, 0053 w4, 0059 w3, open
// gen_0004 w3; their rectangles missed IoU 0.5 and counted as a miss and a false
// detection each). The scan cannot tell how far the window goes on in the
// shadow; the estimate is the typical window size shadow_fill_size_m (1.2 m,
// the middle of the generator's 0.6–1.8 m × 0.8–1.6 m and of common windows),
// never beyond the shadow (a strip with a wall point or a crossing in more than
// 1 − shadow_void_fraction of its cells stops it), the wall's seen extent, or
// another opening. Void within the scanner's minimum range of every station is
// no shadow: the wall there returns nothing by itself, while glass still
// leaves crossings (the beams return from outdoors), so a window that ends at
// such void ends there (measured: regression_gen_0049 w4, station 1.15 m from
// the wall; the minimum range is the 0.1 % quantile of the point ranges). An opening bordered by
// seen wall or reveal (every fully seen window) is unchanged. Sides along the wall (u) first, then
// z, two void strips ahead required per step. One pass over the wall points (session 6: before,
// two per wall with openings) and one over the crossings per such wall, on a cell_m grid (coarser
// beyond ~4 million cells). wall_indices / wall_of: the
// wall filter's points and walls; crossings: ComputeWallCrossings' output. Order of the openings is
// kept.
std::vector<Opening> FillShadowedOpenings(const ThermalCloud& cloud, const WallResult& walls,
                                          const std::vector<std::uint32_t>& wall_indices,
                                          const std::vector<int>& wall_of,
                                          const std::vector<WallCrossing>& crossings,
                                          std::vector<Opening> openings,
                                          const OpeningOptions& options);

// Added (session 5): the season the windows' temperatures show, decided from
// the openings rather than from the size of the temperature tails. The tail
// count of ThresholdTemperatures (Season::kAuto) is fooled by warm walls: the
// air rising above a 56–64 °C heater warms more wall than two windows cool
// (measured: regression_gen_0014, heating at ΔT 12 K, two heaters; the warm
// tail won, the heater plumes became windows and the windows were found only
// as orphan openings; gen_0007 likewise). Openings are holes in the wall, which
// a heater plume or a sunlit patch never is, so the wall points inside an
// opening (glass, frame, sash) show which side of the wall's temperature the
// windows lie on. Each opening with at least min_points finite temperatures
// votes heating when their median is at least min_contrast_k below its wall's
// median outside the openings, cooling when that much above; the majority
// decides, a tie (or no vote) leaves kAuto. wall_indices / wall_of are the wall
// filter's points (indices into cloud) and walls (0..3). O(points · openings
// per wall).
struct SeasonVote {
  Season season = Season::kAuto;  // kAuto: undecided
  int heating = 0;                // openings that voted heating
  int cooling = 0;                // openings that voted cooling
};
SeasonVote SeasonFromOpenings(const ThermalCloud& cloud, const WallResult& walls,
                              const std::vector<std::uint32_t>& wall_indices,
                              const std::vector<int>& wall_of, const std::vector<Opening>& openings,
                              double min_contrast_k = 0.5, std::size_t min_points = 20);

}  // namespace thermo::core
