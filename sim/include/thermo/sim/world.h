// The simulated world of one room: triangle meshes of walls (with window
// openings and reveals), floor, ceiling, frames, glass, sashes, clutter,
// heaters, the facade across the street and the ground, each triangle tagged
// with a surface; an Embree 3 scene over them (RTC_SCENE_FLAG_ROBUST); and the
// temperature field over every surface. Everything is in the world frame W.
// Thread safety: after construction every const method may be called from
// many threads at once.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "thermo/sim/room_spec.h"

namespace thermo::sim {

// Ground-truth class of a surface (and so of every point that hits it).
enum class SurfaceLabel : std::uint8_t {
  kNone = 0,  // no return
  kWall = 1,
  kFloor = 2,
  kCeiling = 3,
  kGlass = 4,
  kFrame = 5,  // window frame and reveal
  kSash = 6,   // the moving part of an open or tilted window
  kClutter = 7,
  kHeater = 8,
  kOutside = 9,  // facade, ground, anything beyond the walls
};
const char* ToString(SurfaceLabel label);

struct Surface {
  SurfaceLabel label = SurfaceLabel::kNone;
  int window = -1;           // index into RoomSpec::windows, or -1
  int object = -1;           // index into RoomSpec::objects, or -1
  int wall = -1;             // WallSide as int for walls/frames/glass/heaters, or -1
  float reflectance = 0.5f;  // near-infrared, 0..1
  bool glass = false;
  float emissivity = 0.93f;  // long-wave infrared
  // kFrame surfaces only: true for a reveal (the wall material lining the
  // opening through the wall thickness), false for the window frame itself.
  bool reveal = false;
};

struct RayHit {
  bool hit = false;
  float distance = 0.0f;                                   // along the unit direction, metres
  Eigen::Vector3f normal_world = Eigen::Vector3f::Zero();  // unit, facing the ray origin
  std::uint32_t surface = 0;                               // index into World::surfaces()
};

namespace internal {
struct WorldAccess;  // sim/src only: the Embree scene for the scanner's fast path
}  // namespace internal

class World {
 public:
  // Builds meshes, the Embree scene and the temperature field. Precondition:
  // spec has passed scenario validation. Throws std::runtime_error when Embree
  // fails (the message includes Embree's own).
  explicit World(const RoomSpec& spec);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const RoomSpec& spec() const;
  const std::vector<Surface>& surfaces() const;

  // T_world_room = Rz(room.yaw_deg), same origin (docs/frames.md).
  Eigen::Isometry3d T_world_room() const;
  // True pose of station i: origin at the station position (given in R), heading
  // yaw_deg about z in W.
  Eigen::Isometry3d T_world_station(int i) const;

  // Nearest hit of the ray origin + s·dir for s in [t_near, t_far]; dir unit.
  RayHit Intersect(const Eigen::Vector3f& origin_world, const Eigen::Vector3f& dir_world,
                   float t_near, float t_far) const;
  // Same for many rays at once (coherent packets); hits.size() == origins.size().
  void IntersectMany(const std::vector<Eigen::Vector3f>& origins_world,
                     const std::vector<Eigen::Vector3f>& dirs_world, float t_near, float t_far,
                     std::vector<RayHit>* hits) const;

  // True surface temperature (°C) of `surface` at a point on it (the thermal
  // field, before radiometry and camera effects). Deterministic from the seed.
  double TemperatureAt(std::uint32_t surface, const Eigen::Vector3d& p_world) const;
  // Apparent temperature of the sky/background for rays that hit nothing (°C).
  double SkyTemperature() const;

  // The triangle mesh the Embree scene is built from, in the world frame W:
  // vertices, triangles (indices into vertices()) and, per triangle, its index
  // into surfaces(). For rasterizers and for benchmarks against raw Embree.
  const std::vector<Eigen::Vector3f>& vertices() const;
  const std::vector<Eigen::Vector3i>& triangles() const;
  const std::vector<std::uint32_t>& triangle_surfaces() const;

 private:
  friend struct internal::WorldAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace thermo::sim
