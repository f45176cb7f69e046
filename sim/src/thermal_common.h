// Internal: the building blocks the thermal-field families share (sim/src/
// thermal_field.cpp, sim/src/thermal_flow.cpp): hash-based value noise (no
// state, identical for any thread count), wall-local coordinates of a point
// and the rectangles of windows and heaters on a wall.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "thermo/sim/room_spec.h"

namespace thermo::sim::internal {

inline constexpr double kPi = 3.14159265358979323846;

// splitmix64 finaliser: a well-mixed 64-bit hash.
inline std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline std::uint64_t Hash(std::uint64_t seed, std::uint64_t a, std::int64_t i = 0,
                          std::int64_t j = 0) {
  std::uint64_t h = Mix(seed ^ Mix(a));
  h = Mix(h ^ static_cast<std::uint64_t>(i));
  return Mix(h ^ (static_cast<std::uint64_t>(j) * 0x632be59bd9b4e019ULL));
}

// Uniform in [0, 1) from a hash.
inline double Unit(std::uint64_t h) {
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

inline double SmoothStep(double t) { return t * t * (3.0 - 2.0 * t); }

// Value noise in [−1, 1] on a unit lattice, C1-smooth (smoothstep interpolation).
inline double ValueNoise(std::uint64_t seed, std::uint64_t tag, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = SmoothStep(x - fx), ty = SmoothStep(y - fy);
  auto v = [&](std::int64_t a, std::int64_t b) { return 2.0 * Unit(Hash(seed, tag, a, b)) - 1.0; };
  const double v0 = v(ix, iy) + tx * (v(ix + 1, iy) - v(ix, iy));
  const double v1 = v(ix, iy + 1) + tx * (v(ix + 1, iy + 1) - v(ix, iy + 1));
  return v0 + ty * (v1 - v0);
}

// Tags that keep the noise of different elements independent.
enum NoiseTag : std::uint64_t {
  kTagWall = 1,
  kTagFloor = 2,
  kTagCeiling = 3,
  kTagLeak = 4,
  kTagRough = 5,
  kTagClutter = 6,
  kTagOutside = 7,
  kTagFlowLeak = 8,
};

// A point in the 2D coordinates of a wall: u along the wall from its start corner
// (the room-frame corner with the smaller coordinate), z above the floor, depth
// outward from the interior wall plane (positive inside the wall), length of the wall.
struct WallCoords {
  double u = 0, z = 0, depth = 0, length = 0;
};

inline WallCoords ToWall(WallSide side, const Eigen::Vector3d& size,
                         const Eigen::Vector3d& p_room) {
  WallCoords c;
  c.z = p_room.z();
  switch (side) {
    case WallSide::kSouth:
      c.u = p_room.x(), c.depth = -p_room.y(), c.length = size.x();
      break;
    case WallSide::kNorth:
      c.u = p_room.x(), c.depth = p_room.y() - size.y(), c.length = size.x();
      break;
    case WallSide::kEast:
      c.u = p_room.y(), c.depth = p_room.x() - size.x(), c.length = size.y();
      break;
    case WallSide::kWest:
      c.u = p_room.y(), c.depth = -p_room.x(), c.length = size.y();
      break;
  }
  return c;
}

// An axis-aligned rectangle on a wall: [u0, u1] × [z0, z1].
struct Rect {
  double u0 = 0, u1 = 0, z0 = 0, z1 = 0;
  // Euclidean distance from (u, z) to the rectangle, 0 inside.
  double DistanceOutside(double u, double z) const {
    const double du = std::max({u0 - u, 0.0, u - u1});
    const double dz = std::max({z0 - z, 0.0, z - z1});
    return std::hypot(du, dz);
  }
  // Distance from (u, z) inside the rectangle to its boundary, 0 outside.
  double DistanceInside(double u, double z) const {
    return std::max(0.0, std::min({u - u0, u1 - u, z - z0, z1 - z}));
  }
  // Relative height in [0, 1] (clamped).
  double RelZ(double z) const { return std::clamp((z - z0) / std::max(z1 - z0, 1e-9), 0.0, 1.0); }
  // Distance beyond the sides in u, 0 within [u0, u1].
  double SideDistance(double u) const { return std::max({u0 - u, 0.0, u - u1}); }
};

inline Rect WindowRect(const WindowSpec& w) {
  return {w.offset, w.offset + w.width, w.sill, w.sill + w.height};
}
inline Rect HeaterRect(const ObjectSpec& o) {
  return {o.offset, o.offset + o.width, o.sill, o.sill + o.height};
}

// "left"/"right" are as seen from inside the room facing the wall; on the south
// and east walls that is the larger-u side, on the north and west walls the smaller.
inline bool LeftIsLargerU(WallSide side) {
  return side == WallSide::kSouth || side == WallSide::kEast;
}

// The air stream of an open or tilted window at a wall point: coupling weight C
// and air temperature T_air; a surface at T_base becomes T_base + C·(T_air − T_base).
struct AirStream {
  double weight = 0.0;
  double t_air = 0.0;
};

}  // namespace thermo::sim::internal
