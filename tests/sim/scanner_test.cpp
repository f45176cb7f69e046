// Tests of sim::SimulateScan (sim/src/scanner.cpp): exact ranges against
// analytic ray–plane distances in a box room, noise statistics against the
// drawn bias and the 3 mm precision, closed rooms keep every return inside,
// outside points only through windows, glass return probability, minimum and
// maximum range, mixed pixels at depth edges, determinism across thread counts,
// a reused sim::Scanner giving exactly SimulateScan's points in place,
// whatever points the Scan held before, and the AVX2 and baseline builds of
// the inner sweeps giving the same bits.
#include "thermo/sim/scanner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "../../sim/src/scanner_kernels.h"
#include "thermo/sim/room_spec.h"
#include "thermo/sim/world.h"

namespace thermo::sim {
namespace {

RoomSpec BoxRoom() {
  RoomSpec spec;
  spec.name = "box";
  spec.seed = 11;
  spec.size = Eigen::Vector3d(6.0, 4.5, 3.0);
  spec.yaw_deg = 17.0;
  spec.stations.push_back({Eigen::Vector3d(2.5, 2.0, 1.1), -40.0});
  return spec;
}

// Distance from p (inside the box [0, size]) along unit d to the boundary.
double BoxExit(const Eigen::Vector3d& size, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0.0) continue;
    best = std::min(best, ((d[axis] > 0.0 ? size[axis] : 0.0) - p[axis]) / d[axis]);
  }
  return best;
}

// Room-frame position of a scan point.
Eigen::Vector3d PointRoom(const World& world, const Eigen::Isometry3d& T_world_scanner,
                          const ScanPoint& point) {
  return world.T_world_room().inverse() * T_world_scanner * point.p_scanner.cast<double>();
}

TEST(ScannerTest, GridFollowsTheStepAndRowZeroIsTop) {
  ScannerSpec spec;
  spec.step_deg = 0.25;
  const ScanGrid grid = MakeScanGrid(spec);
  EXPECT_EQ(grid.cols, 1440u);
  EXPECT_EQ(grid.rows, 401u);
  const Eigen::Vector3d top = ScanDirection(grid, 0, 0);
  const Eigen::Vector3d bottom = ScanDirection(grid, grid.rows - 1, 0);
  EXPECT_NEAR(std::asin(top.z()), 60.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(std::asin(bottom.z()), -40.0 * M_PI / 180.0, 1e-12);
  const Eigen::Vector3d quarter = ScanDirection(grid, 240, 360);  // e = 0, a = 90°
  EXPECT_NEAR((quarter - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  ScannerSpec bad;
  bad.step_deg = 0.0;
  try {
    MakeScanGrid(bad);
    FAIL() << "step 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_deg"), std::string::npos) << e.what();
  }
  bad = ScannerSpec();
  bad.elevation_min_deg = 70.0;
  EXPECT_THROW(MakeScanGrid(bad), std::invalid_argument);
}

TEST(ScannerTest, NoiseOffRangesEqualAnalyticPlaneDistances) {
  const RoomSpec room = BoxRoom();
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.5;
  spec.noise = false;
  const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
  const Scan scan = SimulateScan(world, T_world_scanner, spec, 5);
  const ScanGrid grid = MakeScanGrid(spec);
  EXPECT_EQ(scan.rows, grid.rows);
  EXPECT_EQ(scan.cols, grid.cols);
  EXPECT_EQ(scan.range_bias_m, 0.0);
  // Every ray hits the closed room; only grazing/dark dropouts are missing.
  EXPECT_GT(scan.points.size(), 0.97 * grid.rows * grid.cols);
  const Eigen::Matrix3d R_room_scanner =
      (world.T_world_room().inverse() * T_world_scanner).linear();
  const Eigen::Vector3d p_room = room.stations[0].position;
  for (const ScanPoint& point : scan.points) {
    const Eigen::Vector3d d_scanner = ScanDirection(grid, point.row, point.col);
    const double expected = BoxExit(room.size, p_room, R_room_scanner * d_scanner);
    ASSERT_NEAR(point.range_m, expected, 1e-4) << "row " << point.row << " col " << point.col;
    ASSERT_NEAR((point.p_scanner.cast<double>() - expected * d_scanner).norm(), 0.0, 1e-4);
    ASSERT_GE(point.reflectance, 0.0f);
    ASSERT_LE(point.reflectance, 0.8f);
  }
}

TEST(ScannerTest, NoiseHasTheDrawnBiasAndThreeMillimetrePrecision) {
  const RoomSpec room = BoxRoom();
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.3;
  const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
  const ScanGrid grid = MakeScanGrid(spec);
  const Eigen::Matrix3d R_room_scanner =
      (world.T_world_room().inverse() * T_world_scanner).linear();
  for (std::uint64_t seed : {1u, 2u}) {
    const Scan scan = SimulateScan(world, T_world_scanner, spec, seed);
    ASSERT_GE(scan.points.size(), 100000u);
    EXPECT_LE(std::abs(scan.range_bias_m), spec.range_bias_max_m);
    double sum = 0.0, sum2 = 0.0;
    for (const ScanPoint& point : scan.points) {
      const Eigen::Vector3d d_scanner = ScanDirection(grid, point.row, point.col);
      const double error =
          point.range_m - BoxExit(room.size, room.stations[0].position, R_room_scanner * d_scanner);
      sum += error;
      sum2 += error * error;
    }
    const double n = static_cast<double>(scan.points.size());
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, scan.range_bias_m, 0.5e-3) << "seed " << seed;
    EXPECT_NEAR(sd, 0.003, 0.05 * 0.003) << "seed " << seed;
  }
  // Different seeds draw different biases.
  EXPECT_NE(SimulateScan(world, T_world_scanner, spec, 1).range_bias_m,
            SimulateScan(world, T_world_scanner, spec, 2).range_bias_m);
}

RoomSpec ClutteredClosedRoom() {
  RoomSpec room = BoxRoom();
  ObjectSpec box;
  box.center = Eigen::Vector3d(4.5, 3.2, 0.45);
  box.size = Eigen::Vector3d(1.2, 0.6, 0.9);
  box.yaw_deg = 20.0;
  room.objects.push_back(box);
  box.center = Eigen::Vector3d(1.0, 1.0, 0.4);
  box.size = Eigen::Vector3d(0.5, 0.5, 0.8);
  box.yaw_deg = -35.0;
  room.objects.push_back(box);
  ObjectSpec heater;
  heater.kind = ObjectKind::kHeater;
  heater.wall = WallSide::kNorth;
  heater.offset = 2.0;
  heater.width = 1.0;
  room.objects.push_back(heater);
  return room;
}

TEST(ScannerTest, ClosedRoomReturnsStayInsideTheWalls) {
  const RoomSpec room = ClutteredClosedRoom();
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.1;
  const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
  const Scan scan = SimulateScan(world, T_world_scanner, spec, 3);
  ASSERT_GT(scan.points.size(), 3000000u);
  const double tol = 0.03;  // bias 5 mm + 5σ of noise
  std::size_t clutter = 0;
  for (const ScanPoint& point : scan.points) {
    const Eigen::Vector3d p_room = PointRoom(world, T_world_scanner, point);
    ASSERT_TRUE((p_room.array() > -tol).all() && (p_room.array() < room.size.array() + tol).all())
        << "return outside the closed room at " << p_room.transpose();
    ASSERT_NE(world.surfaces()[point.surface].label, SurfaceLabel::kOutside);
    clutter += world.surfaces()[point.surface].label == SurfaceLabel::kClutter;
  }
  EXPECT_GT(clutter, 0u);
}

RoomSpec WindowedRoom(WindowState state, double opening) {
  RoomSpec room = BoxRoom();
  WindowSpec window;
  window.id = "w_south";
  window.wall = WallSide::kSouth;
  window.offset = 1.5;
  window.sill = 0.9;
  window.width = 1.4;
  window.height = 1.3;
  window.state = state;
  window.opening = opening;
  room.windows.push_back(window);
  window.id = "w_east";
  window.wall = WallSide::kEast;
  window.offset = 1.0;
  window.state = WindowState::kClosed;
  room.windows.push_back(window);
  return room;
}

// Where the ray to p_room (from the station) crosses the interior plane of the
// wall it leaves through, and whether that lies inside one of the openings.
bool ThroughAnOpening(const RoomSpec& room, const Eigen::Vector3d& p_room, double margin) {
  const Eigen::Vector3d o = room.stations[0].position;
  const Eigen::Vector3d d = (p_room - o).normalized();
  for (const WindowSpec& window : room.windows) {
    double t = 0.0, u = 0.0;
    switch (window.wall) {
      case WallSide::kSouth:
        t = -o.y() / d.y();
        u = o.x() + t * d.x();
        break;
      case WallSide::kNorth:
        t = (room.size.y() - o.y()) / d.y();
        u = o.x() + t * d.x();
        break;
      case WallSide::kWest:
        t = -o.x() / d.x();
        u = o.y() + t * d.y();
        break;
      case WallSide::kEast:
        t = (room.size.x() - o.x()) / d.x();
        u = o.y() + t * d.y();
        break;
    }
    if (!(t > 0.0)) continue;
    const double v = o.z() + t * d.z();
    if (u > window.offset - margin && u < window.offset + window.width + margin &&
        v > window.sill - margin && v < window.sill + window.height + margin) {
      return true;
    }
  }
  return false;
}

TEST(ScannerTest, OutsidePointsOnlyThroughWindows) {
  for (WindowState state : {WindowState::kClosed, WindowState::kOpen, WindowState::kTilted}) {
    const RoomSpec room = WindowedRoom(state, 0.7);
    const World world(room);
    ScannerSpec spec;
    spec.step_deg = 0.2;
    const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
    const Scan scan = SimulateScan(world, T_world_scanner, spec, 9);
    std::size_t outside = 0, glass = 0;
    for (const ScanPoint& point : scan.points) {
      const Eigen::Vector3d p_room = PointRoom(world, T_world_scanner, point);
      const bool beyond =
          (p_room.array() < -0.05).any() || (p_room.array() > room.size.array() + 0.05).any();
      const SurfaceLabel label = world.surfaces()[point.surface].label;
      glass += label == SurfaceLabel::kGlass;
      if (label == SurfaceLabel::kOutside) {
        ++outside;
        ASSERT_TRUE(ThroughAnOpening(room, p_room, 0.02))
            << ToString(state) << ": outside point not behind a window at " << p_room.transpose();
      }
      if (beyond) {
        // Anything beyond the interior (reveals, frames, glass, the outside,
        // and mixed returns at the opening's edges) is seen through an opening.
        ASSERT_TRUE(ThroughAnOpening(room, p_room, 0.02))
            << ToString(state) << " " << ToString(label) << " at " << p_room.transpose();
      }
    }
    EXPECT_GT(outside, 100u) << ToString(state);
    EXPECT_GT(glass, 100u) << ToString(state);
  }
}

TEST(ScannerTest, FullyOpenWindowPassesRaysFreely) {
  // South window open to 90° about its hinge at u = 1.5: rays crossing the
  // opening at u > 1.6 never meet the sash (it lies in 1.5 ≤ u ≤ 1.57, w ≤ w0) and
  // must return from outside or not at all; the closed window stops most.
  const ScannerSpec spec = [] {
    ScannerSpec s;
    s.step_deg = 0.2;
    return s;
  }();
  RoomSpec open_room = WindowedRoom(WindowState::kOpen, 1.0);
  open_room.yaw_deg = 0.0;
  open_room.stations[0].yaw_deg = 0.0;
  const World open_world(open_room);
  const Eigen::Isometry3d T_world_scanner = open_world.T_world_station(0);
  const ScanGrid grid = MakeScanGrid(spec);
  // Rays (by direction) that stay well inside the opening through the whole
  // wall thickness (interior face, the sash's hinge depth w0 = 0.115 m, exterior face).
  auto in_open_part = [&](const ScanPoint& point) {
    const Eigen::Vector3d d = ScanDirection(grid, point.row, point.col);
    if (d.y() >= 0.0) return false;
    const Eigen::Vector3d o = open_room.stations[0].position;
    for (double w : {0.0, 0.115, 0.3}) {
      const double t = (-w - o.y()) / d.y();
      const double u = o.x() + t * d.x(), v = o.z() + t * d.z();
      if (!(u > 1.6 && u < 2.85 && v > 0.95 && v < 2.15)) return false;
    }
    return true;
  };
  const Scan scan = SimulateScan(open_world, T_world_scanner, spec, 4);
  std::size_t through = 0;
  for (const ScanPoint& point : scan.points) {
    if (!in_open_part(point)) continue;
    ASSERT_EQ(open_world.surfaces()[point.surface].label, SurfaceLabel::kOutside)
        << "row " << point.row << " col " << point.col;
    ++through;
  }
  EXPECT_GT(through, 1000u);

  RoomSpec closed_room = open_room;
  closed_room.windows[0].state = WindowState::kClosed;
  const World closed_world(closed_room);
  const Scan closed = SimulateScan(closed_world, T_world_scanner, spec, 4);
  std::size_t on_glass = 0, behind = 0;
  for (const ScanPoint& point : closed.points) {
    if (!in_open_part(point)) continue;
    const SurfaceLabel label = closed_world.surfaces()[point.surface].label;
    on_glass += label == SurfaceLabel::kGlass;
    behind += label == SurfaceLabel::kOutside;
  }
  EXPECT_GT(on_glass, 0.3 * (on_glass + behind));
  EXPECT_GT(behind, 0.1 * (on_glass + behind));
}

TEST(ScannerTest, GlassReturnsWithProbabilityFallingWithIncidence) {
  RoomSpec room = WindowedRoom(WindowState::kClosed, 0.0);
  room.yaw_deg = 0.0;
  room.stations[0].yaw_deg = 0.0;
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.1;
  spec.noise = false;
  const Eigen::Isometry3d T_world_scanner = world.T_world_station(0);
  const ScanGrid grid = MakeScanGrid(spec);
  ScanOptions options;
  // Expected and observed pane returns among rays that reach the south pane.
  double expected = 0.0, variance = 0.0;
  std::size_t observed = 0;
  const Scan scan = SimulateScan(world, T_world_scanner, spec, 21, options);
  std::vector<char> returned_on_glass(static_cast<std::size_t>(grid.rows) * grid.cols, 0);
  for (const ScanPoint& point : scan.points) {
    if (world.surfaces()[point.surface].glass && world.surfaces()[point.surface].window == 0) {
      returned_on_glass[static_cast<std::size_t>(point.col) * grid.rows + point.row] = 1;
    }
  }
  const Eigen::Vector3f origin = T_world_scanner.translation().cast<float>();
  for (std::uint32_t c = 0; c < grid.cols; ++c) {
    // The pane is on the south wall (−y): only columns looking south can reach it.
    if (ScanDirection(grid, grid.rows / 2, c).y() > -0.2) continue;
    for (std::uint32_t r = 0; r < grid.rows; ++r) {
      const Eigen::Vector3f dir =
          (T_world_scanner.linear() * ScanDirection(grid, r, c)).cast<float>();
      const RayHit hit = world.Intersect(origin, dir, 0.0f, std::numeric_limits<float>::infinity());
      if (!hit.hit || !world.surfaces()[hit.surface].glass ||
          world.surfaces()[hit.surface].window != 0) {
        continue;
      }
      const double cos_theta = std::abs(hit.normal_world.dot(dir));
      const double p = options.glass_return_max * cos_theta * cos_theta;
      expected += p;
      variance += p * (1.0 - p);
      observed += returned_on_glass[static_cast<std::size_t>(c) * grid.rows + r];
    }
  }
  ASSERT_GT(expected, 500.0);
  EXPECT_NEAR(static_cast<double>(observed), expected, 4.0 * std::sqrt(variance));
}

TEST(ScannerTest, NoReturnBelowMinimumOrBeyondMaximumRange) {
  RoomSpec room = ClutteredClosedRoom();
  room.stations[0].position = Eigen::Vector3d(0.8, 1.0, 1.1);  // 0.8 m from the west wall
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.25;
  const Scan scan = SimulateScan(world, world.T_world_station(0), spec, 8);
  const ScanGrid grid = MakeScanGrid(spec);
  std::size_t near_rays = 0;
  for (const ScanPoint& point : scan.points) ASSERT_GE(point.range_m, spec.min_range_m);
  // The test means something: many rays have a true range below 1.5 m.
  const Eigen::Isometry3d T = world.T_world_station(0);
  for (std::uint32_t c = 0; c < grid.cols; c += 4) {
    const Eigen::Vector3f dir = (T.linear() * ScanDirection(grid, grid.rows / 2, c)).cast<float>();
    const RayHit hit = world.Intersect(T.translation().cast<float>(), dir, 0.0f, 1e9f);
    near_rays += hit.hit && hit.distance < 1.4f;
  }
  EXPECT_GT(near_rays, 10u);
  // Maximum range 4 m at 90 % reflectance: sqrt(ρ·cosθ/0.9)·4 m bounds every return.
  spec.max_range_m = 4.0;
  spec.noise = false;
  const Scan short_scan = SimulateScan(world, world.T_world_station(0), spec, 8);
  ASSERT_GT(short_scan.points.size(), 1000u);
  for (const ScanPoint& point : short_scan.points) {
    const Surface& surface = world.surfaces()[point.surface];
    // reflectance = ρ·cosθ exactly with noise off.
    ASSERT_LE(point.range_m, 4.0 * std::sqrt(point.reflectance / 0.9) + 1e-4);
    ASSERT_LE(point.reflectance, surface.reflectance + 1e-6);
  }
  EXPECT_LT(short_scan.points.size(), scan.points.size() / 2);
}

TEST(ScannerTest, MixedPixelsLandBetweenDepthsAtEdges) {
  RoomSpec room = BoxRoom();
  room.yaw_deg = 0.0;
  room.stations[0].yaw_deg = 0.0;
  // A tall box in front of the east wall: its vertical edges are depth edges.
  ObjectSpec box;
  box.center = Eigen::Vector3d(4.5, 2.0, 1.0);
  box.size = Eigen::Vector3d(0.4, 1.0, 2.0);
  room.objects.push_back(box);
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.04;
  ScanOptions options;
  const ScanGrid grid = MakeScanGrid(spec);
  // Only the columns looking at the box (azimuth −20°..+20°).
  options.col_begin = 0;
  options.col_end = static_cast<std::uint32_t>(20.0 / spec.step_deg);
  const Scan scan = SimulateScan(world, world.T_world_station(0), spec, 13, options);
  std::size_t mixed = 0, total = 0;
  for (const ScanPoint& point : scan.points) {
    const Eigen::Vector3d d = ScanDirection(grid, point.row, point.col);
    if (std::abs(d.z()) > 0.2) continue;
    ++total;
    const double to_box = (4.3 - 2.5) / d.x(), to_wall = (6.0 - 2.5) / d.x();
    if (point.range_m > to_box + 0.03 && point.range_m < to_wall - 0.03) {
      ++mixed;
      // Mixed returns sit at the box's edges (y = 1.5 or 2.5), within a few footprints.
      const double y = 2.0 + to_box * d.y();
      ASSERT_LT(std::min(std::abs(y - 1.5), std::abs(y - 2.5)), 0.01) << "y " << y;
    }
  }
  EXPECT_GT(mixed, 5u);
  EXPECT_LT(mixed, total / 100);
}

// A column range is exactly that slice of the full scan: neighbours across
// the range's ends (depth edges, mixed pixels) and every draw are the same
// whatever the range and the chunking.
TEST(ScannerTest, ColumnRangeIsTheSameSliceOfTheFullScan) {
  const RoomSpec room = WindowedRoom(WindowState::kTilted, 0.5);
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.25;
  const Eigen::Isometry3d T = world.T_world_station(0);
  ScanOptions all;
  all.threads = 2;
  const Scan full = SimulateScan(world, T, spec, 5, all);
  for (const auto& [begin, end] :
       {std::pair<std::uint32_t, std::uint32_t>{0, 1}, {37, 301}, {1399, 1440}}) {
    ScanOptions range;
    range.threads = 3;
    range.col_begin = begin;
    range.col_end = end;
    const Scan part = SimulateScan(world, T, spec, 5, range);
    std::vector<ScanPoint> expected;
    for (const ScanPoint& point : full.points) {
      if (point.col >= begin && point.col < end) expected.push_back(point);
    }
    ASSERT_GT(expected.size(), 0u);
    ASSERT_EQ(part.points.size(), expected.size()) << begin << ".." << end;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_EQ(part.points[i].col, expected[i].col);
      ASSERT_EQ(part.points[i].row, expected[i].row);
      ASSERT_EQ(part.points[i].range_m, expected[i].range_m);
      ASSERT_EQ(part.points[i].reflectance, expected[i].reflectance);
      ASSERT_EQ(part.points[i].surface, expected[i].surface);
    }
  }
}

TEST(ScannerTest, SameSeedSameScanWhateverTheThreadCount) {
  const RoomSpec room = WindowedRoom(WindowState::kTilted, 0.5);
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.3;
  ScanOptions one, two, three;
  one.threads = 1;
  two.threads = 2;
  three.threads = 3;
  const Eigen::Isometry3d T = world.T_world_station(0);
  const Scan a = SimulateScan(world, T, spec, 77, one);
  const Scan b = SimulateScan(world, T, spec, 77, two);
  const Scan b3 = SimulateScan(world, T, spec, 77, three);
  ASSERT_EQ(a.points.size(), b3.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].range_m, b3.points[i].range_m);
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.range_bias_m, b.range_bias_m);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].row, b.points[i].row);
    ASSERT_EQ(a.points[i].col, b.points[i].col);
    ASSERT_EQ(a.points[i].range_m, b.points[i].range_m);
    ASSERT_EQ(a.points[i].reflectance, b.points[i].reflectance);
    ASSERT_EQ(a.points[i].surface, b.points[i].surface);
    ASSERT_TRUE(a.points[i].p_scanner == b.points[i].p_scanner);
  }
  // Many more threads than cores: workers run ahead of the output, stage
  // chunks and hand them over out of turn; the scan must not change.
  ScanOptions eight;
  eight.threads = 8;
  const Scan b8 = SimulateScan(world, T, spec, 77, eight);
  ASSERT_EQ(a.points.size(), b8.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].col, b8.points[i].col);
    ASSERT_EQ(a.points[i].row, b8.points[i].row);
    ASSERT_EQ(a.points[i].range_m, b8.points[i].range_m);
  }
  const Scan c = SimulateScan(world, T, spec, 78, two);
  bool differs = c.points.size() != a.points.size();
  for (std::size_t i = 0; !differs && i < a.points.size(); ++i) {
    differs = a.points[i].range_m != c.points[i].range_m;
  }
  EXPECT_TRUE(differs);
  ScanOptions bad;
  bad.col_begin = 5;
  bad.col_end = 3;
  EXPECT_THROW(SimulateScan(world, T, spec, 1, bad), std::invalid_argument);
  Eigen::Isometry3d T_nan = T;
  T_nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SimulateScan(world, T_nan, spec, 1), std::invalid_argument);
  ScanOptions bad_glass;
  bad_glass.glass_return_max = 1.5;
  EXPECT_THROW(SimulateScan(world, T, spec, 1, bad_glass), std::invalid_argument);
}

// Points of two scans are identical, field by field.
void ExpectSameScan(const Scan& a, const Scan& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_EQ(a.range_bias_m, b.range_bias_m);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].row, b.points[i].row) << i;
    ASSERT_EQ(a.points[i].col, b.points[i].col) << i;
    ASSERT_EQ(a.points[i].range_m, b.points[i].range_m) << i;
    ASSERT_EQ(a.points[i].reflectance, b.points[i].reflectance) << i;
    ASSERT_EQ(a.points[i].surface, b.points[i].surface) << i;
    ASSERT_TRUE(a.points[i].p_scanner == b.points[i].p_scanner) << i;
  }
}

// A Scanner run again and again into one Scan (other stations, seeds, steps
// and column ranges in between) writes in place and gives exactly the points
// of a fresh SimulateScan each time; a failed run leaves the Scan empty and
// the Scanner usable.
TEST(ScannerTest, ReusedScannerMatchesFreshScansInPlace) {
  RoomSpec room = WindowedRoom(WindowState::kClosed, 0.0);
  room.stations.push_back({Eigen::Vector3d(3.5, 2.5, 1.2), 30.0});
  const World world(room);
  ScannerSpec fine;
  fine.step_deg = 0.3;
  ScannerSpec coarse;
  coarse.step_deg = 0.6;
  ScanOptions options;
  options.threads = 2;
  Scanner scanner(options);
  Scan scan;
  scanner.Run(world, world.T_world_station(0), fine, 3, &scan);
  ExpectSameScan(scan, SimulateScan(world, world.T_world_station(0), fine, 3, options));
  const ScanPoint* data = scan.points.data();
  const std::size_t capacity = scan.points.capacity();
  scanner.Run(world, world.T_world_station(1), fine, 4, &scan);
  ExpectSameScan(scan, SimulateScan(world, world.T_world_station(1), fine, 4, options));
  EXPECT_EQ(scan.points.data(), data);  // the same memory, not a new buffer
  EXPECT_EQ(scan.points.capacity(), capacity);
  scanner.Run(world, world.T_world_station(1), coarse, 5, &scan);
  ExpectSameScan(scan, SimulateScan(world, world.T_world_station(1), coarse, 5, options));
  EXPECT_EQ(scan.points.data(), data);
  // One thread and eight on the same Scanner type give the same points.
  ScanOptions one = options, eight = options;
  one.threads = 1;
  eight.threads = 8;
  Scanner single(one), many(eight);
  Scan a, b;
  single.Run(world, world.T_world_station(0), fine, 6, &a);
  many.Run(world, world.T_world_station(0), fine, 6, &b);
  many.Run(world, world.T_world_station(0), fine, 6, &b);  // staging reused
  ExpectSameScan(a, b);
  // Bad input: a clear error, an empty Scan, and the next run is fine.
  ScannerSpec bad = fine;
  bad.step_deg = -1.0;
  EXPECT_THROW(scanner.Run(world, world.T_world_station(0), bad, 3, &scan), std::invalid_argument);
  EXPECT_TRUE(scan.points.empty());
  EXPECT_THROW(scanner.Run(world, world.T_world_station(0), fine, 3, nullptr),
               std::invalid_argument);
  scanner.Run(world, world.T_world_station(0), fine, 3, &scan);
  ExpectSameScan(scan, SimulateScan(world, world.T_world_station(0), fine, 3, options));
  ScanOptions bad_options;
  bad_options.max_glass_layers = 0;
  EXPECT_THROW(Scanner{bad_options}, std::invalid_argument);
}

TEST(ScannerTest, RunOverwritesWhateverPointsTheScanHeld) {
  // A Scanner reuses the elements of the Scan it writes into: every point
  // must still be the scan's own, whether the Scan held more points than the
  // scan returns (trimmed) or fewer (grown), and whatever they contained.
  const World world(WindowedRoom(WindowState::kTilted, 0.5));
  ScannerSpec spec;
  spec.step_deg = 0.5;
  for (const int threads : {1, 2}) {
    ScanOptions options;
    options.threads = threads;
    const Scan fresh = SimulateScan(world, world.T_world_station(0), spec, 9, options);
    ASSERT_GT(fresh.points.size(), 1000u);
    ScanPoint junk;
    junk.p_scanner = Eigen::Vector3f(-7.0f, 8.0f, -9.0f);
    junk.range_m = -1.0f;
    junk.reflectance = 2.0f;
    junk.row = junk.col = junk.surface = 123456u;
    for (const std::size_t held : {fresh.points.size() + 5000, fresh.points.size() / 3}) {
      Scan scan;
      scan.points.assign(held, junk);
      scan.points.reserve(2 * fresh.points.size() + 5000);
      Scanner(options).Run(world, world.T_world_station(0), spec, 9, &scan);
      ExpectSameScan(scan, fresh);
    }
  }
}

// The AVX2 build of the inner sweeps (picked where the CPU has it) and the
// forced baseline build give the same scan bit for bit, field by field, on
// a room with every effect in play (glass, clutter, edges, dropouts, noise),
// on 1 and 2 threads; and the row counts are not multiples of the 8-row
// vectors, so the scalar tail runs too.
TEST(ScannerTest, Avx2AndBaselineSweepsGiveTheSameBits) {
  EXPECT_EQ(internal::KernelsFor(true).avx2, internal::CpuHasAvx2());
  EXPECT_FALSE(internal::KernelsFor(false).avx2);
  if (!internal::CpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2: only one build can run";
  RoomSpec room = WindowedRoom(WindowState::kTilted, 0.5);
  for (const ObjectSpec& object : ClutteredClosedRoom().objects) room.objects.push_back(object);
  const World world(room);
  ScannerSpec spec;
  spec.step_deg = 0.15;
  const Eigen::Isometry3d T = world.T_world_station(0);
  ASSERT_NE(MakeScanGrid(spec).rows % 8, 0u);
  for (const int threads : {1, 2}) {
    ScanOptions avx2, baseline;
    avx2.threads = baseline.threads = threads;
    baseline.allow_avx2 = false;
    const Scan a = SimulateScan(world, T, spec, 5, avx2);
    const Scan b = SimulateScan(world, T, spec, 5, baseline);
    ASSERT_GT(a.points.size(), 1000000u);
    ASSERT_EQ(a.points.size(), b.points.size());
    std::size_t glass = 0;
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      ASSERT_EQ(std::memcmp(&a.points[i], &b.points[i], sizeof(ScanPoint)), 0)
          << "point " << i << " (row " << a.points[i].row << ", col " << a.points[i].col << ")";
      glass += world.surfaces()[a.points[i].surface].glass;
    }
    EXPECT_GT(glass, 0u);
  }
}

}  // namespace
}  // namespace thermo::sim
