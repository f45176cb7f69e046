// Stage 4 (paper §III-A-2, last step): keep only points on the detected walls
// — within a distance of a wall line and inside the room's vertical span —
// which drops clutter and the points seen through windows. Each kept point is
// assigned to its wall.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/pipeline.h"

namespace thermo::core {

struct WallFilterOptions {
  Variant variant = Variant::kRobust;
  // kPaper: keep |n·p − offset| <= distance_m (the paper's "threshold").
  double distance_m = 0.10;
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

// Keeps the candidates (indices into points) that lie on one of walls.walls.
// Precondition: walls.ok.
WallFilterResult FilterWallPoints(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<std::uint32_t>& candidates,
                                  const WallResult& walls, const VerticalSpan& span,
                                  const WallFilterOptions& options);

}  // namespace thermo::core
