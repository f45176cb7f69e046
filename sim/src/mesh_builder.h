// Internal: the triangle mesh of a room built from its RoomSpec, in the room
// frame R — walls as slabs with rectangular openings, reveals, window frames,
// glass and (for open/tilted windows) swung sashes, floor, ceiling, roof,
// clutter boxes, heaters, the facades across the street and the ground. Every
// triangle carries an index into the surface table. World moves it to W and
// builds the Embree scene over it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/world.h"

namespace thermo::sim::internal {

// Geometry constants of the mesh (documented in sim/README.md).
struct MeshParams {
  double frame_width = 0.06;     // m, frame border around the glass
  double frame_depth = 0.07;     // m, frame depth through the wall (clamped to 0.8·thickness)
  double heater_depth = 0.08;    // m, heater panel depth in front of its wall
  double open_swing_deg = 90.0;  // sash swing of an open window at opening = 1
  double tilt_deg = 15.0;        // sash tilt of a tilted window at opening = 1
  double ground_extent = 200.0;  // m, the ground reaches this far beyond the house
  double facade_height = 12.0;   // m, height of the buildings across the street
  double facade_margin = 20.0;   // m, a facade extends this far beyond its wall's ends
};

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;  // room frame R
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::uint32_t> triangle_surfaces;
  std::vector<Surface> surfaces;
};

// Maps a wall-local point (u along the wall from its start corner, v up from
// the floor, w outward from the interior face) of wall `side` into the room frame.
Eigen::Vector3d WallToRoom(const RoomSpec& spec, WallSide side, double u, double v, double w);
// Interior length of a wall (size.x for south/north, size.y for east/west).
double WallLength(const RoomSpec& spec, WallSide side);

// Builds the mesh. Throws std::invalid_argument naming the offending field
// when the room is degenerate (non-positive sizes) or a window or heater does
// not fit its wall, or two windows on one wall overlap.
Mesh BuildRoomMesh(const RoomSpec& spec, const MeshParams& params = MeshParams());

}  // namespace thermo::sim::internal
