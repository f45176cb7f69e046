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

#include "thermo/core/thermal_cloud.h"
#include "thermo/core/types.h"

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
  // BridgeOccludedGaps: consecutive openings of one wall merge when the gap
  // between them is at most as wide as the wider of the two, they overlap in
  // z by at least bridge_min_z_overlap of the lower one and share the sill or
  // the head (z0 or z1 within bridge_z_tolerance_cells · cell_m: an object in
  // front of one window hides a vertical strip of all of it, while two
  // windows side by side have their own sill and head), and fewer than
  // bridge_max_wall_fraction of the rays aimed at the gap end on the wall
  // (within ± bridge_wall_band_m of its plane) with at least bridge_min_rays
  // such rays. false: no bridging.
  bool bridge_gaps = true;
  double bridge_min_z_overlap = 0.5;
  int bridge_z_tolerance_cells = 2;
  double bridge_max_wall_fraction = 0.2;
  double bridge_wall_band_m = 0.05;
  std::size_t bridge_min_rays = 20;
  // A gap with fewer than bridge_min_rays returns of which none is on the wall
  // is bridged too (subject to the width and height tests): no ray saw a wall
  // there (a closed window whose middle returned nothing, the beams through
  // the glass going on to the sky). false: such gaps stay.
  bool bridge_void_gaps = true;
  // FillShadowedOpenings: an opening at least shadow_min_extent_m in both
  // directions whose side borders a part of its wall that no ray reached
  // (at least shadow_void_fraction of the grid cells of each strip beyond it
  // hold no wall point and no crossing) is extended into that shadow, cell_m
  // by cell_m, up to its own seen extent along the other axis (see
  // FillShadowedOpenings). false: no filling.
  bool fill_shadows = true;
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

// Merges neighbouring openings of one wall that an object in front of the
// wall splits, so one window is one opening. The sash of an open window swung
// into the room hides a vertical strip of its own opening from the station:
// the opening's crossings form two parts a sash's projection apart, with the
// same sill and head. Two real windows can be as close, so the gap's width
// does not tell them apart; what does is where the rays aimed at the gap end
// (on the wall strip between two windows, or in front of the wall on the
// sash) and whether both parts span the same heights (see the bridge_*
// options). One pass over the points (O(points · openings)); the result is
// ordered like FindOpenings'. Precondition: walls.ok, cloud.IsConsistent().
std::vector<Opening> BridgeOccludedGaps(const ThermalCloud& cloud, const WallResult& walls,
                                        std::vector<Opening> openings,
                                        const OpeningOptions& options);

// Openings partly hidden by an object in front of the wall are extended into
// its shadow. An object between the station and a window (a cabinet, a box)
// leaves a region of the wall that no ray reached: no wall point, no
// crossing. The opening then ends at the shadow's edge, not at the window's.
// The scan cannot tell how far the window goes on in the shadow; the estimate
// comes from the opening's own seen part: it is extended along u while
// narrower than its seen height, then along z while lower than its seen
// width (a window cut to a strip by a shadow is taken to be about as wide as
// tall), and never beyond the
// shadow (a strip with a wall point or a crossing in more than
// 1 − shadow_void_fraction of its cells stops it, two void strips ahead are
// required per step), the wall's seen extent, or another opening. Void
// within the scanner's minimum range of every station is no shadow: the wall
// there returns nothing by itself, while glass still leaves crossings, so a
// window that ends at such void ends there (the minimum range is the 0.1 %
// quantile of the point ranges). An opening bordered by seen wall or reveal
// (every fully seen window) is unchanged. One pass over the wall points and
// one over the crossings per wall with openings, on a cell_m grid (coarser
// beyond ~4 million cells). wall_indices / wall_of: the wall filter's points
// and walls; crossings: ComputeWallCrossings' output. Order of the openings
// is kept.
std::vector<Opening> FillShadowedOpenings(const ThermalCloud& cloud, const WallResult& walls,
                                          const std::vector<std::uint32_t>& wall_indices,
                                          const std::vector<int>& wall_of,
                                          const std::vector<WallCrossing>& crossings,
                                          std::vector<Opening> openings,
                                          const OpeningOptions& options);

// The season the windows' temperatures show, decided from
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
