// Stage 4 (paper §III-A-2, last step): keep only points on the detected walls
// — within a distance of a wall line and inside the room's vertical span —
// which drops clutter and the points seen through windows. Each kept point is
// assigned to its wall. The paper gives no value for the distance; the
// variants read it as:
//  - kPaperLiteral: |n·p − offset| <= distance_m on both sides;
//  - kPaper: distance_m towards the room; beyond the wall plane, the end of
//    the contiguous run of depths behind the walls (DepthBandBeyondWalls): the
//    reveals and the glass recessed in them follow the wall's points within
//    depth_gap_m, the outdoors seen through the glass lies metres beyond;
//  - kRobust: the asymmetric band below.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/types.h"

namespace thermo::core {

struct WallFilterOptions {
  Variant variant = Variant::kRobust;
  // kPaper, kPaperLiteral: keep n·p − offset <= distance_m (the paper's
  // "threshold") towards the room; kPaperLiteral also beyond the wall plane.
  double distance_m = 0.10;
  // kPaper: depths beyond the wall plane are binned by depth_bin_m up to
  // depth_search_m; the band ends at the last occupied bin before an empty
  // run of depth_gap_m (a bin is occupied with more than depth_noise_fraction
  // of the points within distance_m of a wall), and is at least distance_m.
  double depth_bin_m = 0.01;
  double depth_gap_m = 0.4;
  double depth_search_m = 1.0;
  double depth_noise_fraction = 1e-5;
  // kRobust: an asymmetric band. Towards the room: inside_sigma_factor times
  // the walls' robust residual spread (1.4826·MAD), clamped to
  // [inside_min_m, inside_max_m]; beyond the wall plane: outside_distance_m, so
  // glass recessed in the reveal stays while the outdoors seen through it goes.
  double inside_sigma_factor = 5.0;
  double inside_min_m = 0.03;
  double inside_max_m = 0.10;
  double outside_distance_m = 0.35;
  double lateral_margin_m = 0.05;   // beyond the neighbouring walls along the wall
  double vertical_margin_m = 0.05;  // beyond the floor / ceiling heights
  bool IsValid(std::string* error) const;
};

// The room's vertical span from the floor/ceiling stage; a missing side is unbounded.
struct VerticalSpan {
  bool has_floor = false;
  double floor_z = 0.0;
  bool has_ceiling = false;
  double ceiling_z = 0.0;
};

struct WallFilterResult {
  std::vector<std::uint32_t> indices;  // kept points (indices into the cloud), ascending
  std::vector<int> wall;               // wall index (0..3) of each kept point
  std::array<std::size_t, 4> support{};
  double inside_distance_m = 0.0;   // band actually used towards the room
  double outside_distance_m = 0.0;  // band used beyond the wall plane
};

// kPaper's band beyond the wall plane (see WallFilterOptions): from the depths
// of the candidates behind each wall, between its neighbours and inside span.
double DepthBandBeyondWalls(const std::vector<Eigen::Vector3f>& points,
                            const std::vector<std::uint32_t>& candidates, const WallResult& walls,
                            const VerticalSpan& span, const WallFilterOptions& options);

// Keeps the candidates (indices into points) that lie on one of walls.walls.
// Precondition: walls.ok.
WallFilterResult FilterWallPoints(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<std::uint32_t>& candidates,
                                  const WallResult& walls, const VerticalSpan& span,
                                  const WallFilterOptions& options);

}  // namespace thermo::core
