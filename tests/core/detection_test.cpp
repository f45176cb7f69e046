// End-to-end tests of DetectWindows on ray-cast synthetic rooms: walls and
// windows against the generator's ground truth, for both variants, and the
// per-stage failure reasons for degenerate inputs.
#include "thermo/core/detection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "synthetic_room.h"
#include "thermo/core/label_model.h"

namespace thermo::core {
namespace {

using testing::MakeRoomCloud;
using testing::MatchWalls;
using testing::RectIoU;
using testing::ReferenceRoom;
using testing::SynthRoom;
using testing::TrueWall;
using testing::TrueWindowCorners;

void ExpectRoomFound(const SynthRoom& room, const DetectionResult& result, double max_offset_m,
                     double max_angle_deg, double min_iou) {
  ASSERT_TRUE(result.ok) << result.failed_stage << ": " << result.failure;
  for (const auto& e : MatchWalls(result.walls, room)) {
    std::printf("  wall error: offset %.4f m, angle %.3f deg\n", e.offset_m, e.angle_deg);
    EXPECT_LT(e.offset_m, max_offset_m);
    EXPECT_LT(e.angle_deg, max_angle_deg);
  }
  ASSERT_EQ(result.windows.size(), room.windows.size());
  for (std::size_t i = 0; i < room.windows.size(); ++i) {
    const auto truth = TrueWindowCorners(room, room.windows[i]);
    double best = 0.0;
    for (const DetectedWindow& w : result.windows)
      best = std::max(best, RectIoU(w.corners_data, truth, TrueWall(room, room.windows[i].wall)));
    std::printf("  window %zu IoU %.3f\n", i, best);
    EXPECT_GT(best, min_iou) << "window " << i;
  }
}

TEST(DetectWindowsTest, ReferenceRoomRobust) {
  const SynthRoom room = ReferenceRoom();
  const ThermalCloud cloud = MakeRoomCloud(room);
  DetectionOptions options;
  options.variant = Variant::kRobust;
  const DetectionResult result = DetectWindows(cloud, options);
  ExpectRoomFound(room, result, 0.02, 0.5, 0.8);
  ASSERT_EQ(result.windows.size(), 1u);
  const DetectedWindow& w = result.windows[0];
  EXPECT_EQ(w.sample_points.size(), 64u);
  EXPECT_EQ(w.sample_temperature_c.size(), 64u);
  EXPECT_GT(w.cluster_points, 1000u);
  // The window sits on the true south wall: the detected wall index must be the
  // one whose normal matches it.
  EXPECT_GT(result.walls.walls[w.wall].normal.dot(TrueWall(room, 0).normal), 0.999);
  // Corners go bottom-left, bottom-right, top-right, top-left from inside.
  const auto truth = TrueWindowCorners(room, room.windows[0]);
  for (int c = 0; c < 4; ++c) EXPECT_LT((w.corners_data[c] - truth[c]).norm(), 0.08) << c;
  EXPECT_DOUBLE_EQ(result.walls.confidence, 1.0);
  // Stage timings are reported in order.
  const std::vector<std::string> stages{"normals",    "floor_ceiling", "projection",
                                        "walls",      "wall_filter",   "threshold",
                                        "clustering", "window_rect"};
  ASSERT_EQ(result.timings.size(), stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) EXPECT_EQ(result.timings[i].stage, stages[i]);
}

TEST(DetectWindowsTest, ReferenceRoomPaper) {
  const SynthRoom room = ReferenceRoom();
  const ThermalCloud cloud = MakeRoomCloud(room);
  DetectionOptions options;
  options.variant = Variant::kPaper;
  const DetectionResult result = DetectWindows(cloud, options);
  // Two-point lines from single farthest points: coarser than the robust fit.
  ExpectRoomFound(room, result, 0.03, 1.5, 0.8);
}

// Glass recessed 0.12, 0.2 and 0.28 m behind the inner face of three walls
// (no reveal: nothing between the wall plane and the pane), and a see-through
// window on the east wall where the +x axis meets it, showing a facade 12 m
// out. The paper variant must find the walls within 5 cm and each recessed
// window: its band beyond the wall plane must reach the glass (a fixed
// ±0.10 m band drops it) and Algorithm 1 must not take the facade.
TEST(DetectWindowsTest, PaperFindsRecessedGlassWithAFacadeBehindTheWindows) {
  SynthRoom room = ReferenceRoom();
  room.yaw_deg = 0.0;
  room.windows[0].recess_m = 0.12;
  testing::SynthWindow north = room.windows[0];
  north.wall = 2;
  north.offset = 2.6;
  north.recess_m = 0.2;
  testing::SynthWindow west = room.windows[0];
  west.wall = 3;
  west.offset = 2.2;
  west.width = 1.0;
  west.recess_m = 0.28;
  testing::SynthWindow east;
  east.wall = 1;
  east.offset = 1.0;
  east.sill = 0.6;
  east.width = 1.2;
  east.height = 1.5;
  east.see_through = true;
  room.windows.push_back(north);
  room.windows.push_back(west);
  DetectionOptions options;
  options.variant = Variant::kPaper;
  SynthRoom with_facade = room;
  with_facade.windows.push_back(east);
  const DetectionResult result = DetectWindows(MakeRoomCloud(with_facade), options);
  ASSERT_TRUE(result.ok) << result.failed_stage << ": " << result.failure;
  for (const auto& e : MatchWalls(result.walls, room)) {
    EXPECT_LT(e.offset_m, 0.05);
    EXPECT_LT(e.angle_deg, 1.5);
  }
  // Every recessed window is found (the see-through one has no glass point).
  for (std::size_t i = 0; i < room.windows.size(); ++i) {
    const auto truth = TrueWindowCorners(room, room.windows[i]);
    double best = 0.0;
    for (const DetectedWindow& w : result.windows)
      best = std::max(best, RectIoU(w.corners_data, truth, TrueWall(room, room.windows[i].wall)));
    std::printf("  recessed window %zu (%.2f m) IoU %.3f\n", i, room.windows[i].recess_m, best);
    EXPECT_GT(best, 0.5) << "window " << i;
  }
}

DetectionResult RunRobust(const SynthRoom& room) {
  DetectionOptions options;
  options.variant = Variant::kRobust;
  return DetectWindows(MakeRoomCloud(room), options);
}

TEST(DetectWindowsTest, AnyYaw) {
  for (const double yaw : {0.0, 45.0, 71.0, -100.0}) {
    SynthRoom room = ReferenceRoom();
    room.yaw_deg = yaw;
    room.step_deg = 0.7;
    SCOPED_TRACE(yaw);
    ExpectRoomFound(room, RunRobust(room), 0.02, 0.5, 0.8);
  }
}

TEST(DetectWindowsTest, StationNearCornerAndMergedStations) {
  SynthRoom room = ReferenceRoom();
  room.stations = {{0.45, 3.5, 1.1}};
  ExpectRoomFound(room, RunRobust(room), 0.02, 0.5, 0.8);
  room.stations = {{1.2, 1.0, 1.1}, {3.8, 3.0, 1.3}};
  room.step_deg = 0.7;
  ExpectRoomFound(room, RunRobust(room), 0.02, 0.5, 0.8);
}

TEST(DetectWindowsTest, ClutterAndFacadeSeenThroughWindows) {
  SynthRoom room = ReferenceRoom();
  // A cabinet against the north wall, a desk, a box in a corner.
  room.boxes.push_back({{1.0, 3.55, 0.0}, {3.2, 4.0, 2.1}, 21.3});
  room.boxes.push_back({{3.0, 1.2, 0.0}, {4.2, 2.0, 0.75}, 21.0});
  room.boxes.push_back({{4.4, 0.0, 0.0}, {5.0, 0.7, 1.2}, 22.0});
  // A large see-through window on the east wall shows a facade 12 m away.
  testing::SynthWindow open;
  open.wall = 1;
  open.offset = 0.8;
  open.sill = 0.5;
  open.width = 2.2;
  open.height = 1.9;
  open.see_through = true;
  room.windows.push_back(open);
  const DetectionResult result = RunRobust(room);
  ASSERT_TRUE(result.ok) << result.failed_stage << ": " << result.failure;
  for (const auto& e : MatchWalls(result.walls, room)) {
    EXPECT_LT(e.offset_m, 0.02);
    EXPECT_LT(e.angle_deg, 0.5);
  }
  // The closed window is still found; nothing is detected on the facade.
  const auto truth = TrueWindowCorners(room, room.windows[0]);
  double best = 0.0;
  for (const DetectedWindow& w : result.windows)
    best = std::max(best, RectIoU(w.corners_data, truth, TrueWall(room, 0)));
  EXPECT_GT(best, 0.8);
}

TEST(DetectWindowsTest, RecessedGlassTwoWindowsNanTemperatures) {
  SynthRoom room = ReferenceRoom();
  room.windows[0].recess_m = 0.15;
  testing::SynthWindow second;
  second.wall = 3;
  second.offset = 1.0;
  second.sill = 1.0;
  second.width = 0.9;
  second.height = 1.1;
  second.temp_c = 17.0;
  room.windows.push_back(second);
  room.nan_fraction = 0.3;
  ExpectRoomFound(room, RunRobust(room), 0.02, 0.5, 0.75);
}

TEST(DetectWindowsTest, CoolingSeasonAndHeaterInHeatingSeason) {
  SynthRoom room = ReferenceRoom();
  room.windows[0].temp_c = 29.0;  // warm glass, air-conditioned room
  DetectionResult result = RunRobust(room);
  ExpectRoomFound(room, result, 0.02, 0.5, 0.8);
  // A heater (smaller than the window) does not flip the automatic season.
  room = ReferenceRoom();
  room.windows[0].width = 1.4;
  room.boxes.push_back({{3.5, 0.0, 0.15}, {4.3, 0.06, 0.75}, 45.0});
  result = RunRobust(room);
  ASSERT_TRUE(result.ok) << result.failure;
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_GT(RectIoU(result.windows[0].corners_data, TrueWindowCorners(room, room.windows[0]),
                    TrueWall(room, 0)),
            0.8);
}

TEST(DetectWindowsTest, HeaterLargerThanTheWindowDoesNotFlipTheSeason) {
  // Two 45 °C panels flat on two other walls (the warm air above heaters),
  // together much larger than the window with recessed glass: the warm tail
  // outnumbers the cold one; the opening's glass shows the windows are cold.
  SynthRoom room = ReferenceRoom();
  room.windows[0].recess_m = 0.05;
  room.boxes.push_back({{1.0, 3.99, 0.3}, {2.5, 4.0, 2.1}, 45.0});
  room.boxes.push_back({{4.99, 1.0, 0.3}, {5.0, 2.5, 2.1}, 45.0});
  const ThermalCloud cloud = MakeRoomCloud(room);
  DetectionOptions options;
  DetectionResult result = DetectWindows(cloud, options);
  ASSERT_TRUE(result.ok) << result.failure;
  ASSERT_EQ(result.windows.size(), 1u);
  EXPECT_GT(RectIoU(result.windows[0].corners_data, TrueWindowCorners(room, room.windows[0]),
                    TrueWall(room, 0)),
            0.8);
  // The tail count alone takes the heater for the windows' side.
  options.season_from_openings = false;
  result = DetectWindows(cloud, options);
  ASSERT_TRUE(result.ok) << result.failure;
  std::printf("  without the vote: %zu windows\n", result.windows.size());
  EXPECT_GE(result.windows.size(), 2u);
}

TEST(DetectWindowsTest, RoomWithoutWindowIsOk) {
  SynthRoom room = ReferenceRoom();
  room.windows.clear();
  const ThermalCloud cloud = MakeRoomCloud(room);
  DetectionOptions options;
  DetectionResult result = DetectWindows(cloud, options);
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_TRUE(result.windows.empty());
  // The paper's μ − σ threshold always selects the cold noise tail (≈16 % of
  // the wall points), so Algorithm 2 finds spurious clusters: still ok.
  options.variant = Variant::kPaper;
  result = DetectWindows(cloud, options);
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_GT(result.candidate_points, result.wall_points / 10);
}

TEST(DetectWindowsTest, DegenerateInputsNameTheFailingStage) {
  DetectionOptions options;
  ThermalCloud empty;
  DetectionResult result = DetectWindows(empty, options);
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.failed_stage, "input");
  EXPECT_NE(result.failure.find("empty"), std::string::npos);

  SynthRoom room = ReferenceRoom();
  room.step_deg = 0.8;
  ThermalCloud cloud = MakeRoomCloud(room);

  ThermalCloud few = cloud;
  few.points_data.resize(100);
  few.temperature_c.resize(100);
  few.reflectance.resize(100);
  result = DetectWindows(few, options);
  EXPECT_EQ(result.failed_stage, "input");
  EXPECT_NE(result.failure.find("too few"), std::string::npos);

  ThermalCloud ragged = cloud;
  ragged.temperature_c.pop_back();
  EXPECT_EQ(DetectWindows(ragged, options).failed_stage, "input");

  ThermalCloud bad_point = cloud;
  bad_point.points_data[7].x() = std::numeric_limits<float>::quiet_NaN();
  result = DetectWindows(bad_point, options);
  EXPECT_EQ(result.failed_stage, "input");
  EXPECT_NE(result.failure.find("point 7"), std::string::npos);

  DetectionOptions bad_options;
  bad_options.samples_per_window = 0;
  EXPECT_EQ(DetectWindows(cloud, bad_options).failed_stage, "options");

  for (const Variant variant : {Variant::kRobust, Variant::kPaper}) {
    SCOPED_TRACE(variant == Variant::kRobust ? "robust" : "paper");
    options.variant = variant;
    ThermalCloud no_temperature = cloud;
    for (float& t : no_temperature.temperature_c) t = std::numeric_limits<float>::quiet_NaN();
    result = DetectWindows(no_temperature, options);
    EXPECT_FALSE(result.ok);
    EXPECT_EQ(result.failed_stage, "threshold");
    EXPECT_TRUE(result.walls.ok);

    // The first station 1.5 m outside the east wall: shift the cloud.
    ThermalCloud outside = cloud;
    const WallLine east = TrueWall(room, 1);
    const Eigen::Vector2d shift = (east.offset - 1.5) * east.normal;  // a point beyond the wall
    for (Eigen::Vector3f& p : outside.points_data) {
      p.x() -= static_cast<float>(shift.x());
      p.y() -= static_cast<float>(shift.y());
    }
    result = DetectWindows(outside, options);
    EXPECT_FALSE(result.ok);
    EXPECT_EQ(result.failed_stage, "walls") << result.failure;

    // The east wall completely occluded (no point within 0.3 m of it).
    ThermalCloud occluded;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3f& p = cloud.points_data[i];
      if (east.normal.dot(Eigen::Vector2d(p.x(), p.y())) - east.offset < 0.3) continue;
      occluded.points_data.push_back(p);
      occluded.temperature_c.push_back(cloud.temperature_c[i]);
      occluded.reflectance.push_back(cloud.reflectance[i]);
    }
    result = DetectWindows(occluded, options);
    if (variant == Variant::kPaper) {
      // Algorithm 1 has no occluded-wall rule: the ray towards the missing
      // wall finds no supported point in any of its rotations, so the wall
      // stage fails and says so.
      EXPECT_FALSE(result.ok);
      EXPECT_EQ(result.failed_stage, "walls") << result.failure;
      EXPECT_NE(result.failure.find("no supported point"), std::string::npos) << result.failure;
      continue;
    }
    // robust: the east wall is inferred at the room's observed extent (the
    // cut, 0.3 m before it), flagged in the result, and detection goes on.
    ASSERT_TRUE(result.ok) << result.failed_stage << ": " << result.failure;
    EXPECT_NE(result.walls.note.find("inferred, not seen"), std::string::npos) << result.walls.note;
    EXPECT_LE(result.walls.confidence, 0.5);
    int inferred = 0;
    for (const WallLine& w : result.walls.walls) inferred += w.inferred ? 1 : 0;
    EXPECT_EQ(inferred, 1);
    const auto errors = testing::MatchWalls(result.walls, room);
    EXPECT_NEAR(errors[1].offset_m, 0.3, 0.1);
    for (const int k : {0, 2, 3}) EXPECT_LT(errors[k].offset_m, 0.02) << k;
    // Without the inference the wall stage fails and says why.
    DetectionOptions strict = options;
    strict.walls.infer_occluded_wall = false;
    result = DetectWindows(occluded, strict);
    EXPECT_FALSE(result.ok);
    EXPECT_EQ(result.failed_stage, "walls") << result.failure;
    EXPECT_NE(result.failure.find("occluded"), std::string::npos);
  }
}

// The whole pipeline (detection and labeling) names the failing stage for
// degenerate inputs and never throws; options are validated by the detection
// and labeling options they are turned into.
TEST(RunPipelineTest, DegenerateInputsAndOptions) {
  PipelineOptions options;
  std::string error;
  // The robust labeler needs a model; any valid one does for these checks.
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("label_model"), std::string::npos) << error;
  LogStatModel model;
  model.provenance = "test: equal parameters for every label";
  options.label_model = std::make_shared<const LogStatModel>(model);
  EXPECT_TRUE(options.IsValid(&error)) << error;
  PipelineOptions bad = options;
  bad.samples_per_window = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("samples_per_window"), std::string::npos) << error;
  bad = options;
  bad.k_neighbours = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("k_neighbours"), std::string::npos) << error;
  bad.variant = static_cast<Variant>(7);
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("variant"), std::string::npos) << error;

  SynthRoom room = ReferenceRoom();
  room.step_deg = 0.8;
  const ThermalCloud cloud = MakeRoomCloud(room);
  PipelineResult result = RunPipeline(cloud, bad);
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.failed_stage, "options");

  result = RunPipeline(ThermalCloud(), options);
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.failed_stage, "input");
  EXPECT_NE(result.failure.find("empty"), std::string::npos);

  ThermalCloud no_temperature = cloud;
  for (float& t : no_temperature.temperature_c) t = std::numeric_limits<float>::quiet_NaN();
  result = RunPipeline(no_temperature, options);
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.failed_stage, "threshold");
  EXPECT_NE(result.failure.find("finite temperature"), std::string::npos) << result.failure;

  // The first station 1.5 m outside the east wall.
  ThermalCloud outside = cloud;
  const WallLine east = TrueWall(room, 1);
  const Eigen::Vector2d shift = (east.offset - 1.5) * east.normal;
  for (Eigen::Vector3f& p : outside.points_data) {
    p.x() -= static_cast<float>(shift.x());
    p.y() -= static_cast<float>(shift.y());
  }
  result = RunPipeline(outside, options);
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.failed_stage, "walls");
  EXPECT_FALSE(result.failure.empty());

  // A room without a window: ok, no window, labeling has nothing to do.
  SynthRoom plain = room;
  plain.windows.clear();
  result = RunPipeline(MakeRoomCloud(plain), options);
  ASSERT_TRUE(result.ok) << result.failed_stage << ": " << result.failure;
  EXPECT_TRUE(result.windows.empty());
  EXPECT_TRUE(result.walls.ok);

  // The reference room itself: labelled windows and a labeling timing.
  result = RunPipeline(cloud, options);
  ASSERT_TRUE(result.ok) << result.failed_stage << ": " << result.failure;
  ASSERT_EQ(result.windows.size(), room.windows.size());
  EXPECT_EQ(result.timings.back().stage, "labeling");
  for (const DetectedWindow& window : result.windows) {
    double total = 0.0;
    for (const double p : window.posterior) total += p;
    EXPECT_NEAR(total, 1.0, 1e-9);
  }
}

}  // namespace
}  // namespace thermo::core
