// Test and benchmark helper: a ray-cast synthetic thermal cloud of a box room
// (walls, floor, ceiling, windows — opaque, recessed or see-through with a
// facade behind —, clutter boxes), seen from one or more stations, in frame D
// (the first station at the origin, the room turned by yaw). Temperatures and
// range noise are drawn from an explicit seed. Also the ground truth in D
// (walls, window corners) and the comparison helpers the tests use.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "thermo/core/pipeline.h"
#include "thermo/core/thermal_cloud.h"

namespace thermo::core::testing {

inline constexpr double kPi = 3.14159265358979323846;

struct SynthWindow {
  int wall = 0;  // 0 south (y = 0), 1 east (x = size.x), 2 north (y = size.y), 3 west (x = 0)
  double offset = 1.0;  // from the wall's corner with the smaller coordinate
  double sill = 0.9;
  double width = 1.2;
  double height = 1.2;
  double temp_c = 15.0;
  double recess_m = 0.0;     // glass this far beyond the wall's inner face
  bool see_through = false;  // rays pass the glass and hit the facade
};

struct SynthBox {
  Eigen::Vector3d lo, hi;  // room frame
  double temp_c = 21.5;
};

struct SynthRoom {
  Eigen::Vector3d size{5.0, 4.0, 2.8};
  std::vector<Eigen::Vector3d> stations{{2.0, 1.6, 1.1}};  // room frame; the first defines D
  double yaw_deg = 20.0;                                   // the room's rotation in frame D
  double step_deg = 0.5;
  double elevation_min_deg = -40.0, elevation_max_deg = 60.0;
  double range_noise_m = 0.003;
  double wall_temp_c = 21.0;
  double temp_noise_c = 0.2;
  double facade_distance_m = 12.0;  // beyond each wall, for see-through windows
  double facade_temp_c = 5.0;
  double nan_fraction = 0.0;  // points without a temperature
  std::vector<SynthWindow> windows;
  std::vector<SynthBox> boxes;
  std::uint64_t seed = 1;
};

// Inward unit normal of wall w in the room frame, and its plane n·p = c.
inline Eigen::Vector2d RoomWallNormal(int wall) {
  switch (wall) {
    case 0:
      return {0, 1};
    case 1:
      return {-1, 0};
    case 2:
      return {0, -1};
    default:
      return {1, 0};
  }
}
inline double RoomWallOffset(const SynthRoom& room, int wall) {
  switch (wall) {
    case 0:
      return 0.0;
    case 1:
      return -room.size.x();
    case 2:
      return -room.size.y();
    default:
      return 0.0;
  }
}

inline Eigen::Matrix2d YawMatrix(double yaw_deg) {
  return Eigen::Rotation2Dd(yaw_deg * kPi / 180.0).toRotationMatrix();
}

// Frame D from the room frame.
inline Eigen::Vector3d RoomToData(const SynthRoom& room, const Eigen::Vector3d& p_room) {
  const Eigen::Vector3d d = p_room - room.stations.front();
  const Eigen::Vector2d xy = YawMatrix(room.yaw_deg) * d.head<2>();
  return {xy.x(), xy.y(), d.z()};
}

inline WallLine TrueWall(const SynthRoom& room, int wall) {
  WallLine line;
  const Eigen::Vector2d n = RoomWallNormal(wall);
  line.normal = YawMatrix(room.yaw_deg) * n;
  line.offset = RoomWallOffset(room, wall) - n.dot(room.stations.front().head<2>());
  return line;
}

// Window corners (bottom-left, bottom-right, top-right, top-left from inside)
// on the wall's inner face, frame D.
inline std::array<Eigen::Vector3d, 4> TrueWindowCorners(const SynthRoom& room,
                                                        const SynthWindow& w) {
  // Along-wall start point and direction (room frame) for offsets.
  Eigen::Vector2d start, along;
  switch (w.wall) {
    case 0:
      start = {0, 0};
      along = {1, 0};
      break;
    case 1:
      start = {room.size.x(), 0};
      along = {0, 1};
      break;
    case 2:
      start = {0, room.size.y()};
      along = {1, 0};
      break;
    default:
      start = {0, 0};
      along = {0, 1};
      break;
  }
  const Eigen::Vector2d a = start + w.offset * along, b = start + (w.offset + w.width) * along;
  std::array<Eigen::Vector3d, 4> c = {RoomToData(room, {a.x(), a.y(), w.sill}),
                                      RoomToData(room, {b.x(), b.y(), w.sill}),
                                      RoomToData(room, {b.x(), b.y(), w.sill + w.height}),
                                      RoomToData(room, {a.x(), a.y(), w.sill + w.height})};
  // Seen from inside, "right" is (−n_y, n_x) of the inward normal.
  const WallLine wall = TrueWall(room, w.wall);
  const Eigen::Vector2d right(-wall.normal.y(), wall.normal.x());
  if (right.dot(c[1].head<2>() - c[0].head<2>()) < 0) {
    std::swap(c[0], c[1]);
    std::swap(c[2], c[3]);
  }
  return c;
}

namespace internal_synth {

// Ray/axis-aligned-box entry distance, +inf when missed.
inline double RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const SynthBox& box) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d(a)) < 1e-12) {
      if (o(a) < box.lo(a) || o(a) > box.hi(a)) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (box.lo(a) - o(a)) / d(a), tb = (box.hi(a) - o(a)) / d(a);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return (t0 <= t1 && t0 > 1e-9) ? t0 : std::numeric_limits<double>::infinity();
}

// Along-wall coordinate (same convention as offsets) of p on wall w.
inline double AlongWall(int wall, const Eigen::Vector3d& p) {
  return (wall == 0 || wall == 2) ? p.x() : p.y();
}

}  // namespace internal_synth

// Casts a spherical grid of rays from every station; see SynthRoom.
inline ThermalCloud MakeRoomCloud(const SynthRoom& room) {
  using internal_synth::AlongWall;
  ThermalCloud cloud;
  std::mt19937_64 rng(room.seed);
  std::normal_distribution<double> range_noise(0.0, room.range_noise_m);
  std::normal_distribution<double> temp_noise(0.0, room.temp_noise_c);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double step = room.step_deg * kPi / 180.0;
  const int n_az = static_cast<int>(std::lround(2 * kPi / step));
  const int n_el = static_cast<int>(
      std::lround((room.elevation_max_deg - room.elevation_min_deg) / room.step_deg));
  for (const Eigen::Vector3d& o : room.stations) {
    for (int ia = 0; ia < n_az; ++ia) {
      const double az = ia * step;
      for (int ie = 0; ie <= n_el; ++ie) {
        const double el = (room.elevation_min_deg + ie * room.step_deg) * kPi / 180.0;
        const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
        // Nearest room surface: walls 0..3, floor 4, ceiling 5.
        double t = std::numeric_limits<double>::infinity();
        int surface = -1;
        const auto consider = [&](double plane, int axis, int id) {
          if (std::abs(d(axis)) < 1e-12) return;
          const double tt = (plane - o(axis)) / d(axis);
          if (tt > 1e-9 && tt < t) {
            t = tt;
            surface = id;
          }
        };
        consider(0.0, 1, 0);
        consider(room.size.x(), 0, 1);
        consider(room.size.y(), 1, 2);
        consider(0.0, 0, 3);
        consider(0.0, 2, 4);
        consider(room.size.z(), 2, 5);
        double temp = room.wall_temp_c;
        double t_hit = t;
        int box_hit = -1;
        for (std::size_t b = 0; b < room.boxes.size(); ++b) {
          const double tb = internal_synth::RayBox(o, d, room.boxes[b]);
          if (tb < t_hit) {
            t_hit = tb;
            box_hit = static_cast<int>(b);
          }
        }
        if (box_hit >= 0) {
          temp = room.boxes[box_hit].temp_c;
        } else if (surface >= 0 && surface < 4) {
          const Eigen::Vector3d p = o + t * d;
          for (const SynthWindow& w : room.windows) {
            if (w.wall != surface) continue;
            const double s = AlongWall(w.wall, p);
            if (s < w.offset || s > w.offset + w.width || p.z() < w.sill ||
                p.z() > w.sill + w.height)
              continue;
            const Eigen::Vector2d n = RoomWallNormal(w.wall);
            const double d_out = -n.dot(d.head<2>());  // speed away from the room through the wall
            if (w.see_through) {
              t_hit = t + room.facade_distance_m / d_out;
              temp = room.facade_temp_c;
            } else {
              t_hit = t + w.recess_m / d_out;
              temp = w.temp_c;
            }
            break;
          }
        }
        if (!std::isfinite(t_hit)) continue;
        const Eigen::Vector3d p_room = o + (t_hit + range_noise(rng)) * d;
        cloud.points_data.push_back(RoomToData(room, p_room).cast<float>());
        float t_c = static_cast<float>(temp + temp_noise(rng));
        if (room.nan_fraction > 0.0 && uniform(rng) < room.nan_fraction)
          t_c = std::numeric_limits<float>::quiet_NaN();
        cloud.temperature_c.push_back(t_c);
        cloud.reflectance.push_back(0.5f);
      }
    }
  }
  return cloud;
}

// Angle (degrees) and offset error (m) between a detected and a true wall.
struct WallError {
  double angle_deg = 1e9;
  double offset_m = 1e9;
};
inline WallError CompareWall(const WallLine& detected, const WallLine& truth) {
  WallError e;
  e.angle_deg = std::acos(std::clamp(detected.normal.dot(truth.normal), -1.0, 1.0)) * 180.0 / kPi;
  e.offset_m = std::abs(detected.offset - truth.offset);
  return e;
}

// For each true wall the detected wall with the most similar normal.
inline std::array<WallError, 4> MatchWalls(const WallResult& walls, const SynthRoom& room) {
  std::array<WallError, 4> errors;
  for (int k = 0; k < 4; ++k) {
    const WallLine truth = TrueWall(room, k);
    int best = 0;
    for (int j = 1; j < 4; ++j)
      if (walls.walls[j].normal.dot(truth.normal) > walls.walls[best].normal.dot(truth.normal))
        best = j;
    errors[k] = CompareWall(walls.walls[best], truth);
  }
  return errors;
}

// IoU of two rectangles given by corners, measured in the (u, z) frame of wall.
inline double RectIoU(const std::array<Eigen::Vector3d, 4>& a,
                      const std::array<Eigen::Vector3d, 4>& b, const WallLine& wall) {
  const Eigen::Vector2d right(-wall.normal.y(), wall.normal.x());
  const auto box = [&](const std::array<Eigen::Vector3d, 4>& c) {
    std::array<double, 4> r{1e300, -1e300, 1e300, -1e300};
    for (const Eigen::Vector3d& p : c) {
      const double u = right.dot(p.head<2>());
      r[0] = std::min(r[0], u);
      r[1] = std::max(r[1], u);
      r[2] = std::min(r[2], p.z());
      r[3] = std::max(r[3], p.z());
    }
    return r;
  };
  const auto ra = box(a), rb = box(b);
  const double iu = std::max(0.0, std::min(ra[1], rb[1]) - std::max(ra[0], rb[0]));
  const double iz = std::max(0.0, std::min(ra[3], rb[3]) - std::max(ra[2], rb[2]));
  const double inter = iu * iz;
  const double uni = (ra[1] - ra[0]) * (ra[3] - ra[2]) + (rb[1] - rb[0]) * (rb[3] - rb[2]) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

// The Phase-1 reference room: 5 × 4 × 2.8 m, yaw 20°, one cold 1.2 m window.
inline SynthRoom ReferenceRoom() {
  SynthRoom room;
  SynthWindow w;
  w.wall = 0;
  w.offset = 1.5;
  w.sill = 0.9;
  w.width = 1.2;
  w.height = 1.2;
  w.temp_c = 15.0;
  room.windows.push_back(w);
  return room;
}

}  // namespace thermo::core::testing
