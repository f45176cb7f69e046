// Internal: direct access to a World's Embree scene for code inside sim/ that
// casts rays by the million (the scanner) and cannot afford the RayHit
// conversion of World::IntersectMany. Nothing outside sim/src includes it.
#pragma once

#include <embree3/rtcore.h>

#include "thermo/sim/world.h"

namespace thermo::sim::internal {

struct WorldAccess {
  // The committed scene (RTC_SCENE_FLAG_ROBUST); valid as long as the World.
  // rtcIntersect* on it may be called from any number of threads.
  static RTCScene Scene(const World& world);
};

// Fills `rayhit` for a ray from origin along unit dir over [t_near, t_far],
// with no hit recorded.
inline void FillRayHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_near,
                       float t_far, RTCRayHit* rayhit) {
  RTCRay& ray = rayhit->ray;
  ray.org_x = origin.x();
  ray.org_y = origin.y();
  ray.org_z = origin.z();
  ray.dir_x = dir.x();
  ray.dir_y = dir.y();
  ray.dir_z = dir.z();
  ray.tnear = t_near;
  ray.tfar = t_far;
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rayhit->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit->hit.primID = RTC_INVALID_GEOMETRY_ID;
  rayhit->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace thermo::sim::internal
