// Wall detection on synthetic floor-plane point sets with known walls: both
// variants, the robust one with clutter, recessed glass and a facade seen
// through a window, Algorithm 1's retry path and its failure, the confidence.
#include "thermo/core/walls.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace thermo::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Rectangle2d {
  double yaw = 0.35;           // rad, rotation of the room
  double x0 = -1.8, x1 = 3.2;  // extents in the room's own axes, origin inside
  double y0 = -1.5, y1 = 2.5;
  Eigen::Vector2d ToData(double x, double y) const {
    return Eigen::Rotation2Dd(yaw) * Eigen::Vector2d(x, y);
  }
  // Inward normal and offset (n·p = offset) of wall k: +x, +y, −x, −y.
  WallLine Wall(int k) const {
    WallLine w;
    const Eigen::Vector2d n_room[4] = {{-1, 0}, {0, -1}, {1, 0}, {0, 1}};
    const double c[4] = {-x1, -y1, x0, y0};
    w.normal = Eigen::Rotation2Dd(yaw) * n_room[k];
    w.offset = c[k];
    return w;
  }
};

// Points every spacing along the four walls with heights in [−1.1, 1.7].
WallInput MakeRoom(const Rectangle2d& room, double spacing, std::uint64_t seed) {
  WallInput input;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.003);
  std::uniform_real_distribution<double> height(-1.1, 1.7);
  const auto add = [&](double x, double y, int wall) {
    const WallLine w = room.Wall(wall);
    input.points_floor.push_back(room.ToData(x, y) + noise(rng) * w.normal);
    input.normals_floor.push_back(w.normal);
    input.heights.push_back(height(rng));
  };
  for (double t = room.y0; t <= room.y1; t += spacing) {
    add(room.x1, t, 0);
    add(room.x0, t, 2);
  }
  for (double t = room.x0; t <= room.x1; t += spacing) {
    add(t, room.y1, 1);
    add(t, room.y0, 3);
  }
  input.has_span = true;
  input.floor_z = -1.1;
  input.ceiling_z = 1.7;
  return input;
}

// The found wall whose normal is closest to truth's.
const WallLine& Matching(const WallResult& result, const WallLine& truth) {
  int best = 0;
  for (int j = 1; j < 4; ++j)
    if (result.walls[j].normal.dot(truth.normal) > result.walls[best].normal.dot(truth.normal))
      best = j;
  return result.walls[best];
}

void ExpectWalls(const WallResult& result, const Rectangle2d& room, double max_offset,
                 double max_angle_deg) {
  ASSERT_TRUE(result.ok) << result.failure;
  // Counter-clockwise: outward azimuths increase.
  for (int k = 1; k < 4; ++k) {
    const auto azimuth = [](const WallLine& w) { return std::atan2(-w.normal.y(), -w.normal.x()); };
    EXPECT_LT(azimuth(result.walls[k - 1]), azimuth(result.walls[k]));
  }
  for (int k = 0; k < 4; ++k) {
    const WallLine truth = room.Wall(k);
    const WallLine& w = Matching(result, truth);
    EXPECT_LT(std::acos(std::min(1.0, w.normal.dot(truth.normal))) * 180 / kPi, max_angle_deg) << k;
    EXPECT_NEAR(w.offset, truth.offset, max_offset) << k;
    EXPECT_LT(w.offset, 0.0);  // the origin is on the inner side
    EXPECT_GT(w.support, 100u);
  }
}

// `input` without the points of the wall whose normal is `normal` (a wall
// completely occluded from the station).
WallInput WithoutWall(const WallInput& input, const Eigen::Vector2d& normal) {
  WallInput out;
  for (std::size_t i = 0; i < input.points_floor.size(); ++i) {
    if (std::abs(input.normals_floor[i].dot(normal) - 1.0) < 1e-9) continue;
    out.points_floor.push_back(input.points_floor[i]);
    out.normals_floor.push_back(input.normals_floor[i]);
    out.heights.push_back(input.heights[i]);
  }
  return out;
}

// Exactly one wall of result is inferred: the one matching room wall
// `inferred_k`, at distance `distance` from the origin (within tolerance);
// the other three match the true walls within 1 cm and 0.2°, the note says
// the wall was inferred, and the confidence is at most 0.5.
void ExpectInferredWall(const WallResult& result, const Rectangle2d& room, int inferred_k,
                        double distance, double tolerance) {
  ASSERT_TRUE(result.ok) << result.failure;
  int inferred = 0;
  for (const WallLine& w : result.walls) inferred += w.inferred ? 1 : 0;
  EXPECT_EQ(inferred, 1);
  EXPECT_NE(result.note.find("inferred, not seen"), std::string::npos) << result.note;
  EXPECT_LE(result.confidence, 0.5);
  for (int k = 0; k < 4; ++k) {
    const WallLine truth = room.Wall(k);
    const WallLine& w = Matching(result, truth);
    EXPECT_LT(std::acos(std::min(1.0, w.normal.dot(truth.normal))) * 180 / kPi, 0.2) << k;
    EXPECT_EQ(w.inferred, k == inferred_k) << k;
    if (k == inferred_k)
      EXPECT_NEAR(-w.offset, distance, tolerance) << k;
    else
      EXPECT_NEAR(w.offset, truth.offset, 0.01) << k;
  }
}

TEST(WallsTest, RobustFindsARotatedRectangle) {
  for (const double yaw : {0.0, 0.35, kPi / 4, 1.2, -2.0}) {
    Rectangle2d room;
    room.yaw = yaw;
    const WallInput input = MakeRoom(room, 0.01, 7);
    WallDetectionOptions options;
    const WallResult result = DetectWalls(input, options);
    SCOPED_TRACE(yaw);
    ExpectWalls(result, room, 0.002, 0.05);
    EXPECT_DOUBLE_EQ(result.confidence, 1.0);
  }
}

TEST(WallsTest, PaperAlgorithm1FindsTheRectangle) {
  Rectangle2d room;
  const WallInput input = MakeRoom(room, 0.005, 8);
  WallDetectionOptions options;
  options.variant = Variant::kPaper;
  const WallResult result = DetectWalls(input, options);
  // Two points θ2 = 8° apart define each line: centimetre offsets, ~1° angles.
  ExpectWalls(result, room, 0.03, 1.5);
  EXPECT_LE(result.iterations, options.max_iterations);
  EXPECT_DOUBLE_EQ(result.confidence, 1.0);
  // The literal reading (θ2 = 15°) on the same points.
  options.variant = Variant::kPaperLiteral;
  ExpectWalls(DetectWalls(input, options), room, 0.02, 1.0);
}

TEST(WallsTest, PaperAlgorithm1RotatesPastAPointSeenThroughAWindow) {
  Rectangle2d room;
  room.yaw = 0.0;
  WallInput input = MakeRoom(room, 0.005, 9);
  // A far point straight ahead on +x (outside, through a window).
  input.points_floor.emplace_back(9.0, 0.0);
  input.normals_floor.emplace_back(-1.0, 0.0);
  input.heights.push_back(0.0);
  WallDetectionOptions options;
  // As printed: the far point is taken, the slope test fails, the scan is rotated.
  const WallResult literal = DetectWallsPaperLiteral(input.points_floor, options);
  ExpectWalls(literal, room, 0.02, 1.0);
  EXPECT_GT(literal.iterations, 1);
  // At its best: a lone return is no supported axis point and is never taken.
  ExpectWalls(DetectWallsPaper(input.points_floor, options), room, 0.03, 1.5);
}

// A room turned so that the +x axis, and the axis rotated by θ2 (8° or the
// literal 15°), meet a floor-to-ceiling see-through window in wall 0 whose
// glass returns nothing: the farthest points there lie on a facade 12 m out,
// sampled every 5 cm along the floor plane. The facade line is parallel to
// the wall, so the printed slope test on (+x, +y) and (−x, −y) accepts a
// rectangle 12 m too large; Algorithm 1 with the facade line's missing support
// (between its corners and at them) must rotate away and find the room.
TEST(WallsTest, PaperAlgorithm1RotatesAwayFromAWindowOnTheAxis) {
  Rectangle2d room;
  room.yaw = 0.1;
  const WallInput full = MakeRoom(room, 0.005, 11);
  const double window_lo = -1.45, window_hi = 0.2;  // along wall 0 (room y)
  std::vector<Eigen::Vector2d> points;
  const Eigen::Rotation2Dd to_room(-room.yaw);
  for (const Eigen::Vector2d& p : full.points_floor) {
    const Eigen::Vector2d q = to_room * p;
    if (q.x() > room.x1 - 0.05 && q.y() > window_lo && q.y() < window_hi) continue;
    points.push_back(p);
  }
  const double facade_x = room.x1 + 12.0;
  for (double y = window_lo * facade_x / room.x1; y <= window_hi * facade_x / room.x1; y += 0.05)
    points.push_back(room.ToData(facade_x, y));
  WallDetectionOptions options;
  options.variant = Variant::kPaper;
  const WallResult result = DetectWallsPaper(points, options);
  ASSERT_TRUE(result.ok) << result.failure;
  EXPECT_GT(result.iterations, 1);
  EXPECT_DOUBLE_EQ(result.confidence, 1.0);
  for (int k = 0; k < 4; ++k) {
    const WallLine truth = room.Wall(k);
    const WallLine& w = Matching(result, truth);
    EXPECT_LT(std::acos(std::min(1.0, w.normal.dot(truth.normal))) * 180 / kPi, 1.5) << k;
    EXPECT_NEAR(w.offset, truth.offset, 0.05) << k;
  }
}

// Windows along every wall: over each opening the wall above and below the
// window still fills the wall plane, while the pane (0.15 m behind it) and the
// reveal (to the wall's outer face, 0.3 m) add points behind the plane. The far
// end of a corridor's run through an opening lies on the pane or the reveal,
// which tilts the line through it; the run's most populated bin is the wall
// plane. With windows covering about half of every wall, hardly any rotation
// keeps all eight axis points off the openings, so the far-end reading fails
// where the densest-bin reading finds the room.
TEST(WallsTest, PaperAxisPointIsTheWallPlaneNotThePaneOrRevealBehindIt) {
  Rectangle2d room;
  WallInput input = MakeRoom(room, 0.005, 12);
  std::mt19937_64 rng(13);
  std::normal_distribution<double> noise(0.0, 0.003);
  // Wall k's points at (along, depth behind the plane) in room coordinates.
  const auto behind = [&](int k, double along, double depth) {
    const double d = depth + noise(rng);
    switch (k) {
      case 0:
        return room.ToData(room.x1 + d, along);
      case 1:
        return room.ToData(along, room.y1 + d);
      case 2:
        return room.ToData(room.x0 - d, along);
      default:
        return room.ToData(along, room.y0 - d);
    }
  };
  const double lo[4] = {room.y0, room.x0, room.y0, room.x0};
  const double hi[4] = {room.y1, room.x1, room.y1, room.x1};
  for (int k = 0; k < 4; ++k) {
    for (double start = lo[k] + 0.3; start + 0.6 < hi[k]; start += 1.0) {
      const double end = start + 0.6;
      for (double a = start; a <= end; a += 0.015) input.points_floor.push_back(behind(k, a, 0.15));
      for (double depth = 0.0; depth <= 0.3; depth += 0.01) {
        input.points_floor.push_back(behind(k, start, depth));
        input.points_floor.push_back(behind(k, end, depth));
      }
    }
  }
  WallDetectionOptions options;
  options.variant = Variant::kPaper;
  ASSERT_GT(options.hit_mode_bin_m, 0.0);
  const WallResult dense = DetectWallsPaper(input.points_floor, options);
  ExpectWalls(dense, room, 0.02, 1.0);
  options.hit_mode_bin_m = 0.0;  // the run's far end
  const WallResult far_end = DetectWallsPaper(input.points_floor, options);
  bool far_end_right = far_end.ok;
  for (int k = 0; k < 4 && far_end_right; ++k) {
    const WallLine truth = room.Wall(k);
    far_end_right = std::abs(Matching(far_end, truth).offset - truth.offset) < 0.02;
  }
  EXPECT_FALSE(far_end_right) << "the far-end reading also found the room; the test room "
                                 "does not exercise the axis point";
}

TEST(WallsTest, PaperAlgorithm1GivesUpOnATriangle) {
  std::vector<Eigen::Vector2d> triangle;
  const Eigen::Vector2d corners[3] = {{3, -2}, {0, 3}, {-3, -2}};
  for (int e = 0; e < 3; ++e)
    for (double t = 0; t < 1; t += 0.002)
      triangle.push_back((1 - t) * corners[e] + t * corners[(e + 1) % 3]);
  WallDetectionOptions options;
  options.variant = Variant::kPaper;
  const WallResult result = DetectWallsPaper(triangle, options);
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.iterations, options.max_iterations);
  EXPECT_NE(result.failure.find("Algorithm 1 found no rectangle"), std::string::npos);
}

TEST(WallsTest, RobustIgnoresClutterRecessedGlassAndFacade) {
  Rectangle2d room;
  WallInput input = MakeRoom(room, 0.01, 10);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto add = [&](const Eigen::Vector2d& p_room, int wall, double z) {
    input.points_floor.push_back(room.ToData(p_room.x(), p_room.y()));
    input.normals_floor.push_back(room.Wall(wall).normal);
    input.heights.push_back(z);
  };
  // A cabinet face 0.45 m in front of the +y wall, 2 m long, very dense.
  for (int i = 0; i < 2000; ++i)
    add({-1.0 + 2.0 * uniform(rng), room.y1 - 0.45}, 1, -1.1 + 2.0 * uniform(rng));
  // Recessed glass 0.15 m beyond the −y wall, 1.2 m wide.
  for (int i = 0; i < 1500; ++i)
    add({0.5 + 1.2 * uniform(rng), room.y0 - 0.15}, 3, -0.2 + 1.2 * uniform(rng));
  // A facade 12 m beyond the +x wall, seen through a window: wide and tall.
  for (int i = 0; i < 1500; ++i)
    add({room.x1 + 12.0, -6.0 + 12.0 * uniform(rng)}, 0, -5.0 + 13.0 * uniform(rng));
  const WallResult result = DetectWalls(input, WallDetectionOptions());
  ExpectWalls(result, room, 0.003, 0.1);
}

// Glass recessed 0.15 m beyond the −y wall along 70 % of its length (a wall of
// windows), sampled more densely than the wall, whose points are missing where
// the glass is: the glass is the farthest plane spanning most of the wall's
// length, but it covers little of its area, so the wall wins.
TEST(WallsTest, RobustPrefersTheWallOverGlassAlongMostOfItsLength) {
  Rectangle2d room;
  const WallInput full = MakeRoom(room, 0.002, 15);
  WallInput input;
  const WallLine south = room.Wall(3);
  const Eigen::Vector2d along(-south.normal.y(), south.normal.x());
  const auto in_glass = [&](const Eigen::Vector2d& p, double z) {
    const double u = std::abs(along.dot(p) - along.dot(room.ToData(0.6, room.y0)));
    return u < 0.35 * (room.x1 - room.x0) && z > -0.2 && z < 1.0;
  };
  for (std::size_t i = 0; i < full.points_floor.size(); ++i) {
    const bool on_south = std::abs(south.normal.dot(full.points_floor[i]) - south.offset) < 0.02 &&
                          full.normals_floor[i].dot(south.normal) > 0.99;
    if (on_south && in_glass(full.points_floor[i], full.heights[i])) continue;
    input.points_floor.push_back(full.points_floor[i]);
    input.normals_floor.push_back(full.normals_floor[i]);
    input.heights.push_back(full.heights[i]);
  }
  input.has_span = true;
  input.floor_z = full.floor_z;
  input.ceiling_z = full.ceiling_z;
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < 6000; ++i) {
    const Eigen::Vector2d p =
        room.ToData(0.6 + (uniform(rng) - 0.5) * 0.7 * (room.x1 - room.x0), room.y0 - 0.15);
    input.points_floor.push_back(p);
    input.normals_floor.push_back(south.normal);
    input.heights.push_back(-0.2 + 1.2 * uniform(rng));
  }
  const WallResult result = DetectWalls(input, WallDetectionOptions());
  ExpectWalls(result, room, 0.004, 0.1);
}

// A far +x wall (5 m) sampled as a scanner does (point density ∝ 1/r²) and a
// box face 1 m in front of the origin that hides all of that wall but a 1 m
// strip at the +y corner. The box face is sampled 25 times more densely and
// covers more of the wall's area than the strip, but the +y wall visibly runs
// on to x = 5 m, so the box face cannot be the wall; the surface-area weights
// keep the strip (~130 points against ~3000) a candidate.
TEST(WallsTest, RobustFindsAFarWallBehindANearBoxFace) {
  Rectangle2d room;
  room.yaw = 0.2;
  room.x1 = 5.0;
  const WallInput full = MakeRoom(room, 0.0003, 17);
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double box_x = 1.0, box_y0 = -1.2, box_y1 = 0.3;
  WallInput input;
  const auto add = [&](const Eigen::Vector2d& p_data, const Eigen::Vector2d& normal, double z) {
    const double r2 = p_data.squaredNorm() + z * z;
    if (uniform(rng) > std::min(1.0, 1.0 / r2)) return;  // scanner density ∝ 1/r²
    const double cosine = std::abs(normal.dot(p_data)) / std::sqrt(r2);
    input.points_floor.push_back(p_data);
    input.normals_floor.push_back(normal);
    input.heights.push_back(z);
    input.weights.push_back(static_cast<float>(r2 / std::max(cosine, 0.25)));
  };
  const Eigen::Rotation2Dd to_room(-room.yaw);
  for (std::size_t i = 0; i < full.points_floor.size(); ++i) {
    const Eigen::Vector2d p_room = to_room * full.points_floor[i];
    // Hidden behind the box: the ray crosses x = box_x between box_y0 and box_y1.
    if (p_room.x() > box_x) {
      const double y_at_box = p_room.y() * box_x / p_room.x();
      if (y_at_box > box_y0 && y_at_box < box_y1) continue;
    }
    add(full.points_floor[i], full.normals_floor[i], full.heights[i]);
  }
  for (int i = 0; i < 3000; ++i)
    add(room.ToData(box_x, box_y0 + (box_y1 - box_y0) * uniform(rng)), room.Wall(0).normal,
        -1.1 + 2.8 * uniform(rng));
  input.has_span = true;
  input.floor_z = full.floor_z;
  input.ceiling_z = full.ceiling_z;
  const WallResult result = DetectWalls(input, WallDetectionOptions());
  ExpectWalls(result, room, 0.01, 0.2);

  // Cut at 2 m (the +x wall and the side walls beyond are hidden): the side
  // walls still run past the box face, so it is not taken for the wall, and
  // the wall is reported as occluded.
  WallInput hidden;
  for (std::size_t i = 0; i < input.points_floor.size(); ++i) {
    const Eigen::Vector2d p_room = to_room * input.points_floor[i];
    if (p_room.x() > 2.0) continue;
    hidden.points_floor.push_back(input.points_floor[i]);
    hidden.normals_floor.push_back(input.normals_floor[i]);
    hidden.heights.push_back(input.heights[i]);
    hidden.weights.push_back(input.weights[i]);
  }
  hidden.has_span = true;
  hidden.floor_z = full.floor_z;
  hidden.ceiling_z = full.ceiling_z;
  // The +x wall is then inferred at the room's observed extent (2 m, where
  // the side walls end), flagged, with the confidence halved; the others are
  // the true walls. Without the inference the stage fails naming the cause.
  const WallResult occluded = DetectWalls(hidden, WallDetectionOptions());
  ExpectInferredWall(occluded, room, 0, 2.0, 0.11);
  WallDetectionOptions no_inference;
  no_inference.infer_occluded_wall = false;
  const WallResult failed = DetectWalls(hidden, no_inference);
  EXPECT_FALSE(failed.ok);
  EXPECT_NE(failed.failure.find("occluded"), std::string::npos) << failed.failure;
}

TEST(WallsTest, RobustFailsWhenTheOriginIsOutsideOrAWallIsMissing) {
  Rectangle2d room;
  room.x0 = 0.5;  // the origin lies 0.5 m outside the −x wall
  const WallInput outside = MakeRoom(room, 0.01, 12);
  WallResult result = DetectWalls(outside, WallDetectionOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("outside the room"), std::string::npos) << result.failure;

  Rectangle2d inside;
  WallInput missing = MakeRoom(inside, 0.01, 13);
  WallInput without = WithoutWall(missing, inside.Wall(1).normal);
  // The side walls run up to the missing +y wall's corners: it is inferred
  // there, i.e. at the true wall (within the 0.1 m cells of the extent).
  result = DetectWalls(without, WallDetectionOptions());
  ExpectInferredWall(result, inside, 1, -inside.Wall(1).offset, 0.11);
  WallDetectionOptions no_inference;
  no_inference.infer_occluded_wall = false;
  result = DetectWalls(without, no_inference);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("occluded"), std::string::npos);
  // Two walls missing: only one may be inferred, the stage fails.
  const WallInput two_missing = WithoutWall(without, inside.Wall(2).normal);
  result = DetectWalls(two_missing, WallDetectionOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("occluded"), std::string::npos) << result.failure;

  without.normals_floor.clear();
  result = DetectWalls(without, WallDetectionOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("normal"), std::string::npos);
  WallDetectionOptions bad;
  bad.theta1 = 0.0;
  EXPECT_FALSE(DetectWalls(missing, bad).ok);
}

TEST(WallsTest, ConfidenceCountsSupportedCorners) {
  Rectangle2d room;
  WallInput input = MakeRoom(room, 0.01, 14);
  std::array<WallLine, 4> walls;
  for (int k = 0; k < 4; ++k) walls[k] = room.Wall(k);
  EXPECT_DOUBLE_EQ(CornerConfidence(input.points_floor, walls, 0.15, 10), 1.0);
  // Clear the neighbourhood of the (+x, +y) corner: 3 of 4 corners remain.
  const Eigen::Vector2d corner = room.ToData(room.x1, room.y1);
  std::vector<Eigen::Vector2d> cleared;
  for (const Eigen::Vector2d& p : input.points_floor)
    if ((p - corner).norm() > 0.3) cleared.push_back(p);
  EXPECT_DOUBLE_EQ(CornerConfidence(cleared, walls, 0.15, 10), 0.75);
}

}  // namespace
}  // namespace thermo::core
