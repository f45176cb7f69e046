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

}  // namespace thermo::core
