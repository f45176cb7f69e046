// Tests of sim::World (sim/src/world.cpp, sim/src/mesh_builder.cpp): Embree
// distances against analytic ray–plane distances in a box room, watertightness
// of a closed room, window geometry (closed, open, tilted), clutter, heaters,
// frames, the fast batched path against single rays, and input errors.
#include "thermo/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "thermo/sim/room_spec.h"
#include "thermo/sim/thermal_field.h"

namespace thermo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kInf = std::numeric_limits<float>::infinity();

RoomSpec BoxRoom() {
  RoomSpec spec;
  spec.name = "box";
  spec.seed = 7;
  spec.size = Eigen::Vector3d(5.0, 4.0, 2.8);
  spec.yaw_deg = 23.0;
  spec.stations.push_back({Eigen::Vector3d(2.1, 1.7, 1.1), 35.0});
  return spec;
}

// Distance from p_room (inside the box [0, size]) along unit d_room to the box
// boundary, and the index of the face it leaves through (0..5: x=0, x=S, y=0, y=S, z=0, z=S).
double BoxExit(const Eigen::Vector3d& size, const Eigen::Vector3d& p, const Eigen::Vector3d& d,
               int* face) {
  double best = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0.0) continue;
    const double target = d[axis] > 0.0 ? size[axis] : 0.0;
    const double t = (target - p[axis]) / d[axis];
    if (t < best) {
      best = t;
      *face = 2 * axis + (d[axis] > 0.0 ? 1 : 0);
    }
  }
  return best;
}

Eigen::Vector3d RandomUnit(std::mt19937_64* rng) {
  std::normal_distribution<double> gauss;
  Eigen::Vector3d d(gauss(*rng), gauss(*rng), gauss(*rng));
  return d.normalized();
}

TEST(WorldTest, BoxRoomDistancesMatchAnalyticPlanes) {
  const RoomSpec spec = BoxRoom();
  const World world(spec);
  const Eigen::Isometry3d T_world_room = world.T_world_room();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(0.05, 0.95);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p_room(unit(rng) * spec.size.x(), unit(rng) * spec.size.y(),
                                 unit(rng) * spec.size.z());
    const Eigen::Vector3d d_room = RandomUnit(&rng);
    int face = -1;
    const double expected = BoxExit(spec.size, p_room, d_room, &face);
    const Eigen::Vector3f origin = (T_world_room * p_room).cast<float>();
    const Eigen::Vector3f dir = (T_world_room.linear() * d_room).cast<float>();
    const RayHit hit = world.Intersect(origin, dir, 0.0f, kInf);
    ASSERT_TRUE(hit.hit) << "ray " << i << " escaped the closed room";
    ASSERT_NEAR(hit.distance, expected, 1e-4) << "ray " << i;
    const Surface& surface = world.surfaces()[hit.surface];
    const SurfaceLabel expected_label = face == 4   ? SurfaceLabel::kFloor
                                        : face == 5 ? SurfaceLabel::kCeiling
                                                    : SurfaceLabel::kWall;
    // Rays that leave within a millimetre of an edge may hit either face.
    const Eigen::Vector3d exit = p_room + expected * d_room;
    int near_faces = 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(exit[axis]) < 1e-3 || std::abs(exit[axis] - spec.size[axis]) < 1e-3) {
        ++near_faces;
      }
    }
    if (near_faces == 1) {
      ASSERT_EQ(surface.label, expected_label) << "ray " << i;
      if (expected_label == SurfaceLabel::kWall) {
        const int wall_of_face[4] = {
            static_cast<int>(WallSide::kWest), static_cast<int>(WallSide::kEast),
            static_cast<int>(WallSide::kSouth), static_cast<int>(WallSide::kNorth)};
        ASSERT_EQ(surface.wall, wall_of_face[face]) << "ray " << i;
      }
    }
    // The normal faces the origin and is perpendicular to the face.
    ASSERT_LT(hit.normal_world.dot(dir), 0.0f);
    const Eigen::Vector3d n_room =
        T_world_room.linear().transpose() * hit.normal_world.cast<double>();
    if (near_faces == 1) {
      ASSERT_NEAR(std::abs(n_room[face / 2]), 1.0, 1e-4);
    }
  }
}

TEST(WorldTest, ClosedRoomIsWatertightAtSeamsAndCorners) {
  RoomSpec spec = BoxRoom();
  spec.objects.push_back({});  // a box in the room
  spec.objects.back().center = Eigen::Vector3d(1.0, 3.0, 0.4);
  spec.objects.back().size = Eigen::Vector3d(0.8, 0.6, 0.8);
  spec.objects.back().yaw_deg = 30.0;
  const World world(spec);
  const Eigen::Isometry3d T_world_room = world.T_world_room();
  const Eigen::Vector3d p_room = spec.stations[0].position;
  const Eigen::Vector3f origin = (T_world_room * p_room).cast<float>();
  // Rays aimed exactly at corners, along edges and seams, and at random points.
  std::vector<Eigen::Vector3d> targets;
  const Eigen::Vector3d s = spec.size;
  for (double x : {0.0, s.x()})
    for (double y : {0.0, s.y()})
      for (double z : {0.0, s.z()}) targets.emplace_back(x, y, z);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double a = unit(rng);
    switch (i % 6) {  // points on the twelve edges of the box
      case 0:
        targets.emplace_back(a * s.x(), 0.0, (i % 12 < 6) ? 0.0 : s.z());
        break;
      case 1:
        targets.emplace_back(a * s.x(), s.y(), (i % 12 < 6) ? 0.0 : s.z());
        break;
      case 2:
        targets.emplace_back(0.0, a * s.y(), (i % 12 < 6) ? 0.0 : s.z());
        break;
      case 3:
        targets.emplace_back(s.x(), a * s.y(), (i % 12 < 6) ? 0.0 : s.z());
        break;
      case 4:
        targets.emplace_back((i % 12 < 6) ? 0.0 : s.x(), 0.0, a * s.z());
        break;
      default:
        targets.emplace_back((i % 12 < 6) ? 0.0 : s.x(), s.y(), a * s.z());
        break;
    }
  }
  std::vector<Eigen::Vector3f> origins, dirs;
  for (const Eigen::Vector3d& target : targets) {
    origins.push_back(origin);
    dirs.push_back((T_world_room.linear() * (target - p_room).normalized()).cast<float>());
  }
  std::vector<RayHit> hits;
  world.IntersectMany(origins, dirs, 0.0f, kInf, &hits);
  for (std::size_t i = 0; i < hits.size(); ++i) {
    ASSERT_TRUE(hits[i].hit) << "ray to " << targets[i].transpose() << " escaped";
    const Eigen::Vector3d hit_room =
        T_world_room.inverse() * (origin + hits[i].distance * dirs[i]).cast<double>();
    ASSERT_TRUE((hit_room.array() >= -1e-3).all() && (hit_room.array() <= s.array() + 1e-3).all())
        << "ray to " << targets[i].transpose() << " hit " << hit_room.transpose();
  }
}

TEST(WorldTest, IntersectManyEqualsIntersect) {
  RoomSpec spec = BoxRoom();
  spec.windows.push_back({});
  spec.windows.back().id = "w1";
  spec.windows.back().offset = 1.0;
  spec.windows.back().width = 1.4;
  spec.windows.back().state = WindowState::kOpen;
  spec.objects.push_back({});
  spec.objects.back().center = Eigen::Vector3d(3.5, 2.5, 0.5);
  const World world(spec);
  std::mt19937_64 rng(5);
  const Eigen::Vector3f origin = world.T_world_station(0).translation().cast<float>();
  std::vector<Eigen::Vector3f> origins, dirs;
  for (int i = 0; i < 5000; ++i) {
    origins.push_back(origin);
    dirs.push_back(RandomUnit(&rng).cast<float>());
  }
  std::vector<RayHit> hits;
  world.IntersectMany(origins, dirs, 0.0f, kInf, &hits);
  ASSERT_EQ(hits.size(), origins.size());
  int outside = 0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    const RayHit single = world.Intersect(origins[i], dirs[i], 0.0f, kInf);
    ASSERT_EQ(single.hit, hits[i].hit);
    if (!single.hit) continue;
    ASSERT_NEAR(single.distance, hits[i].distance, 1e-5);
    ASSERT_EQ(single.surface, hits[i].surface);
    outside += world.surfaces()[single.surface].label == SurfaceLabel::kOutside;
  }
  EXPECT_GT(outside, 0);  // the open window lets some rays out
  EXPECT_THROW(world.IntersectMany(origins, {}, 0.0f, kInf, &hits), std::invalid_argument);
}

// A room with one window in the middle of the south wall; the station faces it.
RoomSpec WindowRoom(WindowState state, double opening) {
  RoomSpec spec = BoxRoom();
  spec.yaw_deg = 0.0;
  WindowSpec window;
  window.id = "w1";
  window.wall = WallSide::kSouth;
  window.offset = 1.8;
  window.sill = 0.9;
  window.width = 1.4;
  window.height = 1.3;
  window.state = state;
  window.opening = opening;
  spec.windows.push_back(window);
  spec.stations[0].position = Eigen::Vector3d(2.5, 2.0, 1.55);
  return spec;
}

RayHit CastRoom(const World& world, const Eigen::Vector3d& from_room,
                const Eigen::Vector3d& to_room) {
  const Eigen::Isometry3d T = world.T_world_room();
  const Eigen::Vector3d d = (to_room - from_room).normalized();
  return world.Intersect((T * from_room).cast<float>(), (T.linear() * d).cast<float>(), 0.0f, kInf);
}

TEST(WorldTest, ClosedWindowHasGlassRecessedInTheOpening) {
  const RoomSpec spec = WindowRoom(WindowState::kClosed, 0.0);
  const World world(spec);
  const Eigen::Vector3d from = spec.stations[0].position;
  // Straight at the pane: glass at mid-depth of the wall.
  const RayHit glass = CastRoom(world, from, Eigen::Vector3d(2.5, -1.0, 1.55));
  ASSERT_TRUE(glass.hit);
  const Surface& pane = world.surfaces()[glass.surface];
  EXPECT_EQ(pane.label, SurfaceLabel::kGlass);
  EXPECT_TRUE(pane.glass);
  EXPECT_EQ(pane.window, 0);
  EXPECT_EQ(pane.wall, static_cast<int>(WallSide::kSouth));
  EXPECT_NEAR(pane.emissivity, 0.84f, 1e-6);
  EXPECT_NEAR(glass.distance, 2.0 + 0.5 * spec.wall_thickness, 1e-4);
  // Behind the pane, from just beyond it: the facade across the street.
  const Eigen::Isometry3d T = world.T_world_room();
  const RayHit behind = world.Intersect((T * from).cast<float>(), -Eigen::Vector3f::UnitY(),
                                        glass.distance + 1e-3f, kInf);
  ASSERT_TRUE(behind.hit);
  EXPECT_EQ(world.surfaces()[behind.surface].label, SurfaceLabel::kOutside);
  EXPECT_NEAR(behind.distance, 2.0 + spec.wall_thickness + spec.facade_distance, 1e-3);
  // 3 cm inside the opening's edge: the frame (6 cm border), at the frame's interior face.
  const RayHit frame =
      CastRoom(world, Eigen::Vector3d(1.83, 2.0, 1.55), Eigen::Vector3d(1.83, -1.0, 1.55));
  ASSERT_TRUE(frame.hit);
  EXPECT_EQ(world.surfaces()[frame.surface].label, SurfaceLabel::kFrame);
  EXPECT_FALSE(world.surfaces()[frame.surface].reveal);
  EXPECT_NEAR(frame.distance, 2.0 + 0.5 * (spec.wall_thickness - 0.07), 1e-4);
  // Obliquely at the opening's side: the reveal.
  const RayHit reveal =
      CastRoom(world, Eigen::Vector3d(2.5, 2.0, 1.55), Eigen::Vector3d(1.8, -0.05, 1.55));
  ASSERT_TRUE(reveal.hit);
  EXPECT_EQ(world.surfaces()[reveal.surface].label, SurfaceLabel::kFrame);
  EXPECT_TRUE(world.surfaces()[reveal.surface].reveal);
  // Next to the window: the wall.
  const RayHit wall = CastRoom(world, from, Eigen::Vector3d(1.0, 0.0, 1.55));
  ASSERT_TRUE(wall.hit);
  EXPECT_EQ(world.surfaces()[wall.surface].label, SurfaceLabel::kWall);
}

TEST(WorldTest, FullyOpenWindowLetsRaysThroughTheOpening) {
  const RoomSpec spec = WindowRoom(WindowState::kOpen, 1.0);
  const World world(spec);
  const Eigen::Vector3d from = spec.stations[0].position;
  // Across the opening away from the hinge side (u0 = 1.8): the facade.
  for (double u = 1.95; u < 3.15; u += 0.1) {
    for (double v = 1.0; v < 2.15; v += 0.1) {
      const RayHit hit = CastRoom(world, from, Eigen::Vector3d(u, 0.0, v));
      ASSERT_TRUE(hit.hit);
      ASSERT_EQ(world.surfaces()[hit.surface].label, SurfaceLabel::kOutside)
          << "u " << u << " v " << v;
    }
  }
  // The sash stands perpendicular to the wall on the hinge side (u0 = 1.8),
  // reaching 1.4 m into the room; its pane is at mid-depth, u = 1.8 + 0.035.
  for (double y : {0.1, 0.6, 1.1}) {
    const RayHit sash =
        CastRoom(world, Eigen::Vector3d(2.5, y, 1.55), Eigen::Vector3d(0.0, y, 1.55));
    ASSERT_TRUE(sash.hit);
    const Surface& surface = world.surfaces()[sash.surface];
    EXPECT_EQ(surface.label, SurfaceLabel::kGlass) << "y " << y;
    EXPECT_EQ(surface.window, 0);
    EXPECT_NEAR(sash.distance, 2.5 - 1.835, 1e-4) << "y " << y;
  }
  // Beyond its reach, the wall.
  const RayHit wall =
      CastRoom(world, Eigen::Vector3d(2.5, 1.5, 1.55), Eigen::Vector3d(0.0, 1.5, 1.55));
  ASSERT_TRUE(wall.hit);
  EXPECT_EQ(world.surfaces()[wall.surface].label, SurfaceLabel::kWall);
  EXPECT_NEAR(wall.distance, 2.5, 1e-4);
}

TEST(WorldTest, OutsideGeometryFollowsFacadeDistanceAndGround) {
  RoomSpec spec = WindowRoom(WindowState::kOpen, 1.0);
  const Eigen::Vector3d from = spec.stations[0].position;
  const Eigen::Vector3d level(2.5, 0.0, 1.55), down(2.5, 0.0, 1.2);
  {
    const World world(spec);  // facade at 12 m, ground on
    const RayHit facade = CastRoom(world, from, level);
    ASSERT_TRUE(facade.hit);
    EXPECT_NEAR(facade.distance, 2.0 + spec.wall_thickness + 12.0, 1e-3);
  }
  spec.facade_distance = 5.0;
  spec.ground = false;
  {
    const World world(spec);
    const RayHit facade = CastRoom(world, from, level);
    ASSERT_TRUE(facade.hit);
    EXPECT_NEAR(facade.distance, 2.0 + spec.wall_thickness + 5.0, 1e-3);
    // Down through the opening: no ground, so the facade's foot (y = −5.3 at z ≈ 0.27).
    const RayHit foot = CastRoom(world, from, down);
    ASSERT_TRUE(foot.hit);
    EXPECT_EQ(world.surfaces()[foot.surface].label, SurfaceLabel::kOutside);
    const Eigen::Vector3d d = (down - from).normalized();
    EXPECT_NEAR(foot.distance, (from.y() + spec.wall_thickness + 5.0) / -d.y(), 1e-3);
  }
  spec.facade_distance = 0.0;
  spec.ground = true;
  {
    const World world(spec);
    EXPECT_FALSE(CastRoom(world, from, level).hit);  // nothing across the street: the sky
    // Down through the opening: the ground, at the analytic distance to z = 0.
    const RayHit ground = CastRoom(world, from, down);
    ASSERT_TRUE(ground.hit);
    EXPECT_EQ(world.surfaces()[ground.surface].label, SurfaceLabel::kOutside);
    const Eigen::Vector3d d = (down - from).normalized();
    EXPECT_NEAR(ground.distance, from.z() / -d.z(), 1e-3);
  }
}

TEST(WorldTest, TiltedWindowOpensAGapAtTheTop) {
  const RoomSpec spec = WindowRoom(WindowState::kTilted, 1.0);
  const World world(spec);
  const Eigen::Vector3d from = spec.stations[0].position;
  // The pane (at mid-depth 0.035 m of the sash) turned about the hinge line
  // (v = 0.9, w = w0) by 15°: a horizontal ray at height z meets it where
  // 0.9 + cos·dv + sin·0.035 = z, at w = w0 − sin·dv + cos·0.035.
  const double w0 = 0.5 * (spec.wall_thickness - 0.07);
  const double tilt = 15.0 * kPi / 180.0;
  const double z = 1.3;
  const double dv = (z - 0.9 - std::sin(tilt) * 0.035) / std::cos(tilt);
  const double w_glass = w0 - std::sin(tilt) * dv + std::cos(tilt) * 0.035;
  const RayHit flat = CastRoom(world, Eigen::Vector3d(2.5, 2.0, z), Eigen::Vector3d(2.5, 0.0, z));
  ASSERT_TRUE(flat.hit);
  EXPECT_EQ(world.surfaces()[flat.surface].label, SurfaceLabel::kGlass);
  EXPECT_NEAR(flat.distance, 2.0 + w_glass, 1e-4);
  // Over the sash's top edge (leaning in to y ≈ 0.22..0.29, z ≈ 2.16..2.17)
  // and under the head of the opening (z = 2.2): the gap lets the ray out.
  const RayHit gap =
      CastRoom(world, Eigen::Vector3d(2.5, 2.0, 2.5), Eigen::Vector3d(2.5, 0.0, 2.19));
  ASSERT_TRUE(gap.hit);
  EXPECT_EQ(world.surfaces()[gap.surface].label, SurfaceLabel::kOutside);
  // The same ray with the window closed hits the glass.
  const World closed(WindowRoom(WindowState::kClosed, 0.0));
  const RayHit pane =
      CastRoom(closed, Eigen::Vector3d(2.5, 2.0, 2.5), Eigen::Vector3d(2.5, 0.0, 2.19));
  ASSERT_TRUE(pane.hit);
  EXPECT_NE(closed.surfaces()[pane.surface].label, SurfaceLabel::kOutside);
  (void)from;
}

TEST(WorldTest, ClutterBoxAndHeaterAreHitWhereTheyStand) {
  RoomSpec spec = BoxRoom();
  spec.yaw_deg = 0.0;
  ObjectSpec box;
  box.kind = ObjectKind::kBox;
  box.center = Eigen::Vector3d(4.0, 2.0, 0.5);
  box.size = Eigen::Vector3d(0.6, 1.0, 1.0);
  box.yaw_deg = 90.0;  // turned: its 1.0 side now runs along x
  spec.objects.push_back(box);
  ObjectSpec heater;
  heater.kind = ObjectKind::kHeater;
  heater.wall = WallSide::kWest;
  heater.offset = 1.0;
  heater.sill = 0.15;
  heater.width = 1.2;
  heater.height = 0.6;
  spec.objects.push_back(heater);
  const World world(spec);
  const RayHit hit_box =
      CastRoom(world, Eigen::Vector3d(1.0, 2.0, 0.5), Eigen::Vector3d(5.0, 2.0, 0.5));
  ASSERT_TRUE(hit_box.hit);
  EXPECT_EQ(world.surfaces()[hit_box.surface].label, SurfaceLabel::kClutter);
  EXPECT_EQ(world.surfaces()[hit_box.surface].object, 0);
  EXPECT_NEAR(hit_box.distance, 4.0 - 0.5 - 1.0, 1e-4);
  const RayHit hit_heater =
      CastRoom(world, Eigen::Vector3d(2.0, 1.6, 0.45), Eigen::Vector3d(0.0, 1.6, 0.45));
  ASSERT_TRUE(hit_heater.hit);
  EXPECT_EQ(world.surfaces()[hit_heater.surface].label, SurfaceLabel::kHeater);
  EXPECT_EQ(world.surfaces()[hit_heater.surface].object, 1);
  EXPECT_NEAR(hit_heater.distance, 2.0 - 0.08, 1e-4);
  // Clutter reflectance differs between boxes, drawn from the seed within 0.2..0.8.
  const float rho = world.surfaces()[hit_box.surface].reflectance;
  EXPECT_GE(rho, 0.2f);
  EXPECT_LE(rho, 0.8f);
}

TEST(WorldTest, StationPoseAndTemperatureFollowTheFrames) {
  RoomSpec spec = BoxRoom();
  const World world(spec);
  const Eigen::Isometry3d T_world_station = world.T_world_station(0);
  const double yaw = spec.yaw_deg * kPi / 180.0;
  const Eigen::Vector3d p = spec.stations[0].position;
  EXPECT_NEAR(T_world_station.translation().x(), std::cos(yaw) * p.x() - std::sin(yaw) * p.y(),
              1e-12);
  EXPECT_NEAR(T_world_station.translation().y(), std::sin(yaw) * p.x() + std::cos(yaw) * p.y(),
              1e-12);
  EXPECT_NEAR(T_world_station.translation().z(), p.z(), 1e-12);
  const Eigen::Vector3d x_axis = T_world_station.linear().col(0);
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), spec.stations[0].yaw_deg * kPi / 180.0, 1e-12);
  EXPECT_THROW(world.T_world_station(1), std::out_of_range);

  const ThermalField field(spec, ThermalFieldParams(), spec.seed);
  const Eigen::Vector3d p_room(2.5, 0.0, 1.4);  // on the south wall
  const RayHit hit = CastRoom(world, p + Eigen::Vector3d(0, 0, 0.3), p_room);
  ASSERT_TRUE(hit.hit);
  const double t_world = world.TemperatureAt(hit.surface, world.T_world_room() * p_room);
  EXPECT_DOUBLE_EQ(t_world, field.SurfaceTemperature(world.surfaces()[hit.surface], p_room));
  EXPECT_THROW(world.TemperatureAt(static_cast<std::uint32_t>(world.surfaces().size()), p_room),
               std::out_of_range);
}

TEST(WorldTest, MeshAccessorsDescribeTheScene) {
  const World world(WindowRoom(WindowState::kClosed, 0.0));
  ASSERT_EQ(world.triangles().size(), world.triangle_surfaces().size());
  for (const Eigen::Vector3i& triangle : world.triangles()) {
    ASSERT_TRUE((triangle.array() >= 0).all());
    ASSERT_TRUE((triangle.array() < static_cast<int>(world.vertices().size())).all());
  }
  for (std::uint32_t surface : world.triangle_surfaces()) {
    ASSERT_LT(surface, world.surfaces().size());
  }
  bool has_glass = false, has_ground = false;
  for (const Surface& surface : world.surfaces()) {
    has_glass |= surface.label == SurfaceLabel::kGlass;
    has_ground |= surface.label == SurfaceLabel::kOutside;
  }
  EXPECT_TRUE(has_glass);
  EXPECT_TRUE(has_ground);
}

TEST(WorldTest, BadGeometryNamesWhatToFix) {
  RoomSpec spec = WindowRoom(WindowState::kClosed, 0.0);
  spec.windows[0].offset = 4.0;  // 4.0 + 1.4 > 5.0
  try {
    const World world(spec);
    FAIL() << "a window beyond its wall was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'w1'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("south"), std::string::npos) << e.what();
  }
  RoomSpec overlap = WindowRoom(WindowState::kClosed, 0.0);
  overlap.windows.push_back(overlap.windows[0]);
  overlap.windows[1].id = "w2";
  overlap.windows[1].offset = 2.5;
  EXPECT_THROW(World{overlap}, std::invalid_argument);
  RoomSpec flat = BoxRoom();
  flat.size.z() = 0.0;
  EXPECT_THROW(World{flat}, std::invalid_argument);
}

}  // namespace
}  // namespace thermo::sim
