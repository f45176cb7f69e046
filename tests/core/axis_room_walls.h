// Test helper: the walls of the axis-aligned room x ∈ [−2, 3], y ∈ [−1.5, 2.5]
// that several stage tests share, in the order +x, +y, −x, −y
// (counter-clockwise), each with its inward normal. Seen from inside, looking
// along +x at wall 0, "right" is −y.
#pragma once

#include <Eigen/Core>

#include "thermo/core/pipeline.h"

namespace thermo::core::testing {

// Four walls marked found: +x at x = 3, +y at y = 2.5, −x at x = −2, −y at y = −1.5.
inline WallResult AxisRoomWalls() {
  WallResult walls;
  walls.ok = true;
  walls.walls[0] = {Eigen::Vector2d(-1, 0), -3.0, 0};
  walls.walls[1] = {Eigen::Vector2d(0, -1), -2.5, 0};
  walls.walls[2] = {Eigen::Vector2d(1, 0), -2.0, 0};
  walls.walls[3] = {Eigen::Vector2d(0, 1), -1.5, 0};
  return walls;
}

}  // namespace thermo::core::testing
