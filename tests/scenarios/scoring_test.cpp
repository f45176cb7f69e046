// Tests of scoring (scenarios/src/scoring.cpp) on hand-made pipeline results
// with analytic answers: a perfect result, a shifted window (IoU (w−s)/(w+s)),
// a swapped label, wall tolerances, one-to-one matching, the mapping median,
// and the exact contract keys of the summary (docs/metrics.md).
#include "thermo/scenarios/scoring.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thermo/scenarios/room_record.h"
#include "three_window_room.h"

namespace thermo::scenarios {
namespace {

constexpr double kPi = 3.14159265358979323846;

GroundTruth Truth() { return fixtures::ThreeWindowTruth("score_room"); }

core::DetectedWindow Detection(const TruthWindow& truth, core::WindowLabel label, double p_label) {
  core::DetectedWindow d;
  d.wall = truth.wall;
  d.corners_data = truth.corners_data;
  d.label = label;
  d.posterior = {0, 0, 0};
  d.posterior[static_cast<int>(label)] = p_label;
  for (int k = 0; k < 3; ++k) {
    if (k != static_cast<int>(label)) d.posterior[k] = (1.0 - p_label) / 2;
  }
  d.p_error = 1 - p_label;
  return d;
}

core::PipelineResult Perfect(const GroundTruth& truth) {
  core::PipelineResult r;
  r.ok = true;
  r.walls.ok = true;
  r.walls.confidence = 0.75;
  for (int i = 0; i < 4; ++i) {
    // Reverse order: the matcher must not rely on the order of the walls.
    r.walls.walls[3 - i].normal = truth.walls[i].normal_data;
    r.walls.walls[3 - i].offset = truth.walls[i].offset;
  }
  const core::WindowLabel labels[3] = {core::WindowLabel::kClosed, core::WindowLabel::kOpen,
                                       core::WindowLabel::kDamaged};
  for (int w = 2; w >= 0; --w) r.windows.push_back(Detection(truth.windows[w], labels[w], 1.0));
  r.timings = {{"walls", 0.5}, {"labels", 0.25}};
  return r;
}

TEST(ScoringTest, PerfectResult) {
  const GroundTruth truth = Truth();
  const RoomScore s = ScoreRoom("score_room", Perfect(truth), truth, {});
  EXPECT_TRUE(s.walls_success);
  EXPECT_NEAR(s.wall_offset_error_m, 0.0, 1e-12);
  EXPECT_NEAR(s.wall_angle_error_deg, 0.0, 1e-6);
  EXPECT_EQ(s.matched_windows, 3);
  EXPECT_NEAR(s.sum_iou, 3.0, 1e-9);
  EXPECT_EQ(s.confusion[0][0] + s.confusion[1][1] + s.confusion[2][2], 3);
  EXPECT_NEAR(s.sum_log_loss, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.runtime_s, 0.75);
  const nlohmann::json j = RoomScoreToJson(s);
  EXPECT_DOUBLE_EQ(j["windows"]["f1"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["windows"]["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["labels"]["accuracy"].get<double>(), 1.0);
  EXPECT_EQ(s.window_outcomes[1].detected, 1);  // truth b ↔ second detection (reversed order)
}

TEST(ScoringTest, ShiftedWindowGivesTheAnalyticIoU) {
  const GroundTruth truth = Truth();
  const TruthWindow& t = truth.windows[0];
  const TruthWall& wall = truth.walls[t.wall];
  const Eigen::Vector3d along(wall.direction_data.x(), wall.direction_data.y(), 0);
  for (double shift : {0.0, 0.1, 0.3, 0.5}) {
    std::array<Eigen::Vector3d, 4> corners = t.corners_data;
    for (auto& c : corners) c += shift * along;
    const double width = 1.5;
    EXPECT_NEAR(WallPlaneIoU(corners, t, wall), (width - shift) / (width + shift), 1e-9) << shift;
  }
  // Shifted up by 0.2 m and 0.3 m along: intersection (1.2)(1.0), union 2·1.8 − 1.2.
  std::array<Eigen::Vector3d, 4> corners = t.corners_data;
  for (auto& c : corners) c += 0.3 * along + Eigen::Vector3d(0, 0, 0.2);
  EXPECT_NEAR(WallPlaneIoU(corners, t, wall), 1.2 * 1.0 / (2 * 1.8 - 1.2), 1e-9);
  // Pushed 10 cm off the wall plane (depth error): still the same rectangle.
  corners = t.corners_data;
  const Eigen::Vector3d n(wall.normal_data.x(), wall.normal_data.y(), 0);
  for (auto& c : corners) c += 0.1 * n;
  EXPECT_NEAR(WallPlaneIoU(corners, t, wall), 1.0, 1e-9);
  // The same u/z range on the opposite wall is no match.
  corners = t.corners_data;
  for (auto& c : corners) c += 4.0 * n;
  EXPECT_EQ(WallPlaneIoU(corners, t, wall), 0.0);

  // A shift below the IoU threshold is not a match: (1.5 − s)/(1.5 + s) < 0.5 for s > 0.5.
  core::PipelineResult r = Perfect(truth);
  for (auto& c : r.windows[2].corners_data) c += 0.6 * along;  // truth a is the last detection
  const RoomScore s = ScoreRoom("score_room", r, truth, {});
  EXPECT_EQ(s.matched_windows, 2);
  EXPECT_EQ(s.window_outcomes[0].detected, -1);
  const nlohmann::json j = RoomScoreToJson(s);
  EXPECT_NEAR(j["windows"]["precision"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(j["windows"]["recall"].get<double>(), 2.0 / 3.0, 1e-12);
}

TEST(ScoringTest, SwappedLabelLandsInTheConfusionMatrix) {
  const GroundTruth truth = Truth();
  core::PipelineResult r = Perfect(truth);
  // Truth a (closed) predicted open with posterior 0.8 → P(closed) = 0.1.
  r.windows[2] = Detection(truth.windows[0], core::WindowLabel::kOpen, 0.8);
  // Truth b (tilted) predicted open: tilted counts as open, so correct.
  const RoomScore s = ScoreRoom("score_room", r, truth, {});
  EXPECT_EQ(s.confusion[0][1], 1);
  EXPECT_EQ(s.confusion[0][0], 0);
  EXPECT_EQ(s.confusion[1][1], 1);
  EXPECT_EQ(s.confusion[2][2], 1);
  EXPECT_NEAR(s.sum_log_loss, -std::log(0.1), 1e-12);
  const nlohmann::json j = RoomScoreToJson(s);
  EXPECT_NEAR(j["labels"]["accuracy"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(j["labels"]["confusion"]["closed"]["open"].get<int>(), 1);
  // A zero posterior on the true label is clamped at 1e-12.
  r.windows[2].posterior = {0.0, 1.0, 0.0};
  EXPECT_NEAR(ScoreRoom("score_room", r, truth, {}).sum_log_loss, -std::log(1e-12), 1e-9);
}

TEST(ScoringTest, UnlabelledWindowIsAnErrorOutsideTheConfusionMatrix) {
  const GroundTruth truth = Truth();
  core::PipelineResult r = Perfect(truth);
  // Truth a (closed) had no labeling evidence: the default label "closed" and a
  // uniform posterior must not count as a correct prediction.
  r.windows[2].posterior = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  r.windows[2].labeled = false;
  const RoomScore s = ScoreRoom("score_room", r, truth, {});
  EXPECT_EQ(s.matched_windows, 3);
  EXPECT_EQ(s.confusion[0][0], 0);
  EXPECT_EQ(s.unlabelled[0], 1);
  EXPECT_FALSE(s.window_outcomes[0].labelled);
  EXPECT_TRUE(s.window_outcomes[1].labelled);
  EXPECT_NEAR(s.sum_log_loss, std::log(3.0), 1e-12);
  const nlohmann::json j = RoomScoreToJson(s);
  EXPECT_NEAR(j["labels"]["accuracy"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(j["labels"]["unlabelled"].get<int>(), 1);
  const nlohmann::json summary = Summarize("unit", "robust", {s, s}, 1.0);
  EXPECT_NEAR(summary["labels"]["accuracy"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(summary["labels"]["unlabelled"].get<int>(), 2);
  EXPECT_EQ(summary["labels"]["unlabelled_by_true"]["closed"].get<int>(), 2);
  EXPECT_EQ(summary["labels"]["unlabelled_by_true"]["open"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(summary["by_state"]["closed"]["label_accuracy"].get<double>(), 0.0);
}

TEST(ScoringTest, WallTolerances) {
  const GroundTruth truth = Truth();
  core::PipelineResult r = Perfect(truth);
  r.walls.walls[0].offset += 0.09;
  RoomScore s = ScoreRoom("r", r, truth, {});
  EXPECT_TRUE(s.walls_success);
  EXPECT_NEAR(s.wall_offset_error_m, 0.09 / 4, 1e-12);
  r.walls.walls[0].offset += 0.02;  // 11 cm
  EXPECT_FALSE(ScoreRoom("r", r, truth, {}).walls_success);
  r = Perfect(truth);
  auto turn = [&r](int i, double deg) {
    r.walls.walls[i].normal = Eigen::Rotation2Dd(deg * kPi / 180) * r.walls.walls[i].normal;
  };
  turn(1, 1.9);
  s = ScoreRoom("r", r, truth, {});
  EXPECT_TRUE(s.walls_success);
  EXPECT_NEAR(s.wall_angle_error_deg, 1.9 / 4, 1e-9);
  turn(1, 0.2);
  EXPECT_FALSE(ScoreRoom("r", r, truth, {}).walls_success);
  r.walls.ok = false;
  s = ScoreRoom("r", r, truth, {});
  EXPECT_FALSE(s.walls_success);
  EXPECT_FALSE(s.walls_detected);
}

TEST(ScoringTest, InferredWallCountsForSuccessButNotInTheMeanErrors) {
  const GroundTruth truth = Truth();
  core::PipelineResult r = Perfect(truth);
  r.walls.walls[0].offset += 0.04;  // a seen wall 4 cm off
  r.walls.walls[2].offset -= 1.5;   // an inferred wall 1.5 m short of the truth
  r.walls.walls[2].inferred = true;
  RoomScore s = ScoreRoom("r", r, truth, {});
  EXPECT_FALSE(s.walls_success);
  EXPECT_TRUE(s.walls_detected);
  EXPECT_NEAR(s.wall_offset_error_m, 0.04 / 3, 1e-12);  // mean over the three seen walls
  EXPECT_EQ(s.inferred_walls, 1);
  EXPECT_NEAR(s.inferred_wall_offset_error_m, 1.5, 1e-12);
  const nlohmann::json summary = Summarize("suite", "robust", {s}, 1.0);
  EXPECT_EQ(summary["walls"]["inferred_walls"].get<int>(), 1);
  EXPECT_NEAR(summary["walls"]["mean_inferred_offset_error_m"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(summary["walls"]["mean_offset_error_m"].get<double>(), 0.04 / 3, 1e-12);
  // An inferred wall that lands within the tolerances is a success.
  r.walls.walls[2].offset += 1.45;
  s = ScoreRoom("r", r, truth, {});
  EXPECT_TRUE(s.walls_success);
  EXPECT_NEAR(s.inferred_wall_offset_error_m, 0.05, 1e-9);
}

TEST(ScoringTest, MatchingIsOneToOne) {
  const GroundTruth truth = Truth();
  core::PipelineResult r;
  r.walls = Perfect(truth).walls;
  // Two detections of window a: the exact one wins, the shifted one is a false positive.
  core::DetectedWindow exact = Detection(truth.windows[0], core::WindowLabel::kClosed, 0.9);
  core::DetectedWindow shifted = exact;
  for (auto& c : shifted.corners_data) c.z() += 0.1;
  r.windows = {shifted, exact};
  const RoomScore s = ScoreRoom("r", r, truth, {});
  EXPECT_EQ(s.matched_windows, 1);
  EXPECT_EQ(s.window_outcomes[0].detected, 1);
  EXPECT_NEAR(s.window_outcomes[0].iou, 1.0, 1e-9);
  const nlohmann::json j = RoomScoreToJson(s);
  EXPECT_NEAR(j["windows"]["precision"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["windows"]["recall"].get<double>(), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(j["windows"]["f1"].get<double>(), 2 * 0.5 / 3 / (0.5 + 1.0 / 3), 1e-12);
}

TEST(ScoringTest, MappingMedianIgnoresUnseenPoints) {
  const GroundTruth truth = Truth();
  const float nan = std::nanf("");
  MappingTruth m;
  m.mapped_c = {20.0f, 21.0f, nan, 25.0f, 18.0f};
  m.true_c = {20.5f, 20.0f, 3.0f, nan, 18.25f};
  RoomScore s = ScoreRoom("r", Perfect(truth), truth, m);
  EXPECT_EQ(s.mapping_points, 3u);
  EXPECT_NEAR(s.mapping_median_abs_error_k, 0.5, 1e-6);  // errors 0.5, 1, 0.25
  m.mapped_c.push_back(1.0f);
  m.true_c.push_back(2.0f);
  s = ScoreRoom("r", Perfect(truth), truth, m);
  EXPECT_NEAR(s.mapping_median_abs_error_k, 0.75, 1e-6);  // even count: mean of the middle two
  m.true_c.pop_back();
  s = ScoreRoom("r", Perfect(truth), truth, m);
  EXPECT_EQ(s.mapping_points, 0u);
  EXPECT_TRUE(s.detail.contains("mapping_error"));
}

TEST(ScoringTest, WindowMappingErrorKeepsDepthEdgePoints) {
  const GroundTruth truth = Truth();
  const float nan = std::nanf("");
  MappingTruth m;
  // errors 0.5 (wall), 1 (window, edge), 2 (window), 4 (window, edge), unseen window point
  m.mapped_c = {20.5f, 19.0f, 16.0f, 22.0f, nan};
  m.true_c = {20.0f, 18.0f, 18.0f, 18.0f, 18.0f};
  m.near_depth_edge = {0, 1, 0, 1, 0};
  m.on_window = {0, 1, 1, 1, 1};
  RoomScore s = ScoreRoom("r", Perfect(truth), truth, m);
  EXPECT_EQ(s.mapping_points, 2u);  // the edge points are out of the room-wide error
  EXPECT_NEAR(s.mapping_median_abs_error_k, 1.25, 1e-6);
  EXPECT_EQ(s.mapping_window_points, 3u);
  EXPECT_NEAR(s.mapping_window_median_abs_error_k, 2.0, 1e-6);
  const nlohmann::json j = RoomScoreToJson(s);
  EXPECT_EQ(j["mapping"]["window_points"], 3);
  EXPECT_NEAR(j["mapping"]["window_median_abs_error_k"].get<double>(), 2.0, 1e-6);

  // Summary: median over the rooms with window points; null when none has any.
  m.mapped_c[2] = 18.0f;  // window errors 1, 0, 4 → median 1
  const RoomScore other = ScoreRoom("r2", Perfect(truth), truth, m);
  const RoomScore unknown = ScoreRoom("r3", Perfect(truth), truth, {});
  EXPECT_EQ(unknown.mapping_window_points, 0u);
  const nlohmann::json summary = Summarize("unit", "robust", {s, other, unknown}, 1.0);
  EXPECT_NEAR(summary["mapping"]["window_median_abs_error_k"].get<double>(), 1.5, 1e-6);
  EXPECT_EQ(summary["mapping"]["window_rooms"], 2);
  EXPECT_TRUE(Summarize("unit", "robust", {unknown}, 1.0)["mapping"]["window_median_abs_error_k"]
                  .is_null());

  // Flags of the wrong length are not used, and the score says so.
  m.on_window.pop_back();
  const RoomScore wrong = ScoreRoom("r4", Perfect(truth), truth, m);
  EXPECT_EQ(wrong.mapping_window_points, 0u);
  EXPECT_TRUE(wrong.detail.contains("mapping_error"));
}

// A point at window w's centre, `inward` metres off its wall plane into the room.
Eigen::Vector3f OnWindow(const GroundTruth& truth, int w, double inward) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : truth.windows[w].corners_data) centre += c / 4.0;
  const Eigen::Vector2d n = truth.walls[truth.windows[w].wall].normal_data;
  return (centre + inward * Eigen::Vector3d(n.x(), n.y(), 0.0)).cast<float>();
}

TEST(ScoringTest, ObservableWindowsHaveMappedPointsWithATemperature) {
  const GroundTruth truth = Truth();
  const float nan = std::nanf("");
  MappingTruth m;
  // a: one coloured point on the glass 0.1 m inside, one seen through the
  // window 3 m beyond (not on it); b: one point without a temperature; c: none.
  m.points_data = {OnWindow(truth, 0, 0.1), OnWindow(truth, 0, -3.0), OnWindow(truth, 1, -0.2)};
  m.mapped_c = {18.0f, 2.0f, nan};
  m.true_c = m.mapped_c;
  RoomScore s = ScoreRoom("r", Perfect(truth), truth, m);
  ASSERT_EQ(s.window_outcomes.size(), 3u);
  EXPECT_EQ(s.window_outcomes[0].observed_points, 1);
  EXPECT_EQ(s.window_outcomes[0].scanned_points, 1);
  EXPECT_EQ(s.window_outcomes[1].observed_points, 0);
  EXPECT_EQ(s.window_outcomes[1].scanned_points, 1);
  EXPECT_EQ(s.window_outcomes[2].scanned_points, 0);
  EXPECT_TRUE(s.window_outcomes[0].Observable());
  EXPECT_FALSE(s.window_outcomes[1].Observable());
  nlohmann::json j = RoomScoreToJson(s);
  EXPECT_EQ(j["windows"]["observable"], 1);
  EXPECT_DOUBLE_EQ(j["windows"]["recall_observable"].get<double>(), 1.0);
  EXPECT_EQ(j["windows"]["outcomes"][0]["observable"], true);
  EXPECT_EQ(j["windows"]["outcomes"][1]["observable"], false);
  EXPECT_EQ(j["windows"]["outcomes"][1]["scanned_points"], 1);

  // Window a not detected: recall over observable windows 0 in this room,
  // 1/2 pooled with the perfect room; f1 stays over all true windows.
  core::PipelineResult missing_a = Perfect(truth);
  missing_a.windows.pop_back();  // Perfect() adds a last
  const RoomScore missed = ScoreRoom("r2", missing_a, truth, m);
  EXPECT_EQ(missed.window_outcomes[0].detected, -1);
  EXPECT_DOUBLE_EQ(RoomScoreToJson(missed)["windows"]["recall_observable"].get<double>(), 0.0);
  const nlohmann::json summary = Summarize("unit", "robust", {s, missed}, 1.0);
  EXPECT_EQ(summary["windows"]["observable"], 2);
  EXPECT_EQ(summary["windows"]["matched_observable"], 1);
  EXPECT_DOUBLE_EQ(summary["windows"]["recall_observable"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(summary["windows"]["recall"].get<double>(), 5.0 / 6.0);

  // Unknown without positions (or with positions of the wrong length).
  const RoomScore unknown = ScoreRoom("r3", Perfect(truth), truth, {});
  EXPECT_FALSE(unknown.window_outcomes[0].ObservabilityKnown());
  j = RoomScoreToJson(unknown);
  EXPECT_FALSE(j["windows"]["outcomes"][0].contains("observable"));
  EXPECT_TRUE(j["windows"]["recall_observable"].is_null());
  EXPECT_TRUE(
      Summarize("unit", "robust", {unknown}, 1.0)["windows"]["recall_observable"].is_null());
  m.points_data.pop_back();
  const RoomScore wrong = ScoreRoom("r4", Perfect(truth), truth, m);
  EXPECT_FALSE(wrong.window_outcomes[0].ObservabilityKnown());
  EXPECT_TRUE(wrong.detail.contains("observability_error"));
}

TEST(ScoringTest, SummaryHasTheContractKeysAndAggregates) {
  const GroundTruth truth = Truth();
  std::vector<RoomScore> rooms;
  rooms.push_back(ScoreRoom("a", Perfect(truth), truth, {}));
  core::PipelineResult failed;
  failed.failed_stage = "walls";
  failed.failure = "too few points";
  rooms.push_back(ScoreRoom("b", failed, truth, {}));
  const nlohmann::json j = Summarize("unit", "robust", rooms, 12.5);
  EXPECT_EQ(j["suite"], "unit");
  EXPECT_EQ(j["rooms"], 2);
  EXPECT_EQ(j["variant"], "robust");
  for (const char* key :
       {"success_rate", "mean_offset_error_m", "mean_angle_error_deg", "confidence"})
    EXPECT_TRUE(j["walls"].contains(key)) << key;
  for (const char* key : {"precision", "recall", "f1", "mean_iou"})
    EXPECT_TRUE(j["windows"].contains(key)) << key;
  for (const char* t : {"closed", "open", "damaged"})
    for (const char* p : {"closed", "open", "damaged"})
      EXPECT_TRUE(j["labels"]["confusion"][t].contains(p)) << t << p;
  EXPECT_TRUE(j["labels"].contains("accuracy"));
  EXPECT_TRUE(j["labels"].contains("log_loss"));
  EXPECT_TRUE(j["mapping"].contains("median_abs_error_k"));
  EXPECT_DOUBLE_EQ(j["runtime_s"]["total"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j["walls"]["success_rate"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["windows"]["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["windows"]["recall"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["labels"]["accuracy"].get<double>(), 1.0);
  EXPECT_EQ(j["by_state"]["tilted"]["windows"], 2);
  EXPECT_EQ(j["by_state"]["tilted"]["detected"], 1);
  EXPECT_EQ(j["failures"].size(), 1u);
  EXPECT_EQ(j["by_feature"]["rotated"]["rooms"], 2);
}

// Newcombe (1998), Table I, method 3 (Wilson score interval without
// continuity correction), to the published four decimals.
TEST(ScoringTest, WilsonIntervalMatchesPublishedValues) {
  const struct {
    double x, n, lo, hi;
  } cases[] = {{81, 263, 0.2553, 0.3662},
               {15, 148, 0.0624, 0.1605},
               {0, 20, 0.0, 0.1611},
               {1, 29, 0.0061, 0.1718}};
  for (const auto& c : cases) {
    const Interval ci = Wilson95(c.x, c.n);
    EXPECT_NEAR(ci.lo, c.lo, 5e-5) << c.x << "/" << c.n;
    EXPECT_NEAR(ci.hi, c.hi, 5e-5) << c.x << "/" << c.n;
  }
  // Symmetric about one half, all successes reach 1, nothing counted is [0, 1].
  const Interval all = Wilson95(20, 20);
  EXPECT_NEAR(all.lo, 1.0 - 0.1611, 5e-5);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  const Interval none = Wilson95(0, 0);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_DOUBLE_EQ(none.hi, 1.0);
}

TEST(ScoringTest, ExpectedCalibrationErrorOfAHandMadeSet) {
  // Bin 9: conf 0.95 twice, one right (|0.5 − 0.95| = 0.45); bin 5: 0.55 four
  // times, two right (0.05); bin 3: 0.35 once, wrong (0.35).
  // ECE = (2 · 0.45 + 4 · 0.05 + 1 · 0.35) / 7 = 1.45 / 7.
  const std::vector<double> confidence = {0.95, 0.95, 0.55, 0.55, 0.55, 0.55, 0.35};
  const std::vector<bool> correct = {true, false, true, true, false, false, false};
  std::vector<ReliabilityBin> bins;
  EXPECT_NEAR(ExpectedCalibrationError(confidence, correct, &bins), 1.45 / 7.0, 1e-12);
  ASSERT_EQ(bins.size(), 10u);
  EXPECT_EQ(bins[9].count, 2);
  EXPECT_NEAR(bins[9].mean_confidence, 0.95, 1e-12);
  EXPECT_NEAR(bins[9].accuracy, 0.5, 1e-12);
  EXPECT_EQ(bins[5].count, 4);
  EXPECT_EQ(bins[3].count, 1);
  EXPECT_EQ(bins[0].count + bins[1].count + bins[2].count + bins[4].count + bins[6].count +
                bins[7].count + bins[8].count,
            0);
  EXPECT_NEAR(bins[3].lo, 0.3, 1e-12);
  EXPECT_NEAR(bins[3].hi, 0.4, 1e-12);
  // A confidence of exactly 1 falls in the last bin; perfect calibration is 0.
  EXPECT_NEAR(ExpectedCalibrationError({1.0, 1.0}, {true, true}, &bins), 0.0, 1e-12);
  EXPECT_EQ(bins[9].count, 2);
  EXPECT_DOUBLE_EQ(ExpectedCalibrationError({}, {}, &bins), 0.0);
}

TEST(ScoringTest, ConditionBinsUseTheFixedEdges) {
  EXPECT_EQ(ConditionBin(0.9, kGlazingUEdges.data(), kGlazingUEdges.size()), "<1");
  EXPECT_EQ(ConditionBin(1.0, kGlazingUEdges.data(), kGlazingUEdges.size()), "1-2");
  EXPECT_EQ(ConditionBin(2.99, kGlazingUEdges.data(), kGlazingUEdges.size()), "2-3");
  EXPECT_EQ(ConditionBin(4.5, kGlazingUEdges.data(), kGlazingUEdges.size()), ">=4.5");
  EXPECT_EQ(ConditionBin(12.0, kDeltaTEdges.data(), kDeltaTEdges.size()), "10-15");
  EXPECT_EQ(ConditionBin(0.3, kWallThicknessEdges.data(), kWallThicknessEdges.size()), "0.25-0.35");
  EXPECT_EQ(ConditionBin(std::nan(""), kDeltaTEdges.data(), kDeltaTEdges.size()), "unknown");
}

// Windows a (closed, right, p 0.9), b (tilted, labelled closed, p 0.7) and c
// (damaged, right, p 0.7) in a cooling-season room with known conditions.
TEST(ScoringTest, CalibrationAndConditionBreakdownInTheSummary) {
  GroundTruth truth = Truth();
  truth.indoor_c = 24.0;
  truth.outdoor_c = 36.0;  // cooling, |ΔT| 12 K
  truth.wall_thickness_m = 0.3;
  truth.windows[0].glazing_u = 0.9;
  truth.windows[1].glazing_u = 2.5;
  truth.windows[2].glazing_u = 5.0;
  core::PipelineResult r = Perfect(truth);
  r.windows.clear();
  r.windows.push_back(Detection(truth.windows[0], core::WindowLabel::kClosed, 0.9));
  r.windows.push_back(Detection(truth.windows[1], core::WindowLabel::kClosed, 0.7));
  r.windows.push_back(Detection(truth.windows[2], core::WindowLabel::kDamaged, 0.7));
  const RoomScore s = ScoreRoom("cond", r, truth, {});
  EXPECT_NEAR(s.window_outcomes[1].confidence, 0.7, 1e-12);
  EXPECT_NEAR(s.window_outcomes[1].posterior[1], 0.15, 1e-12);
  EXPECT_NEAR(s.delta_t_k, -12.0, 1e-12);
  const nlohmann::json j = Summarize("unit", "robust", {s}, 1.0);
  // Bin 7: 0.7 twice, one right (|0.5 − 0.7|); bin 9: 0.9 once, right (0.1).
  EXPECT_NEAR(j["labels"]["ece"].get<double>(), (2 * 0.2 + 0.1) / 3, 1e-9);
  EXPECT_EQ(j["labels"]["calibration_windows"], 3);
  EXPECT_EQ(j["labels"]["reliability"][7]["count"], 2);
  EXPECT_NEAR(j["labels"]["reliability"][7]["accuracy"].get<double>(), 0.5, 1e-12);
  const Interval accuracy = Wilson95(2, 3);
  EXPECT_NEAR(j["labels"]["accuracy_ci95"][0].get<double>(), accuracy.lo, 1e-12);
  EXPECT_NEAR(j["labels"]["accuracy_ci95"][1].get<double>(), accuracy.hi, 1e-12);
  EXPECT_TRUE(j["walls"].contains("success_rate_ci95"));
  EXPECT_TRUE(j["windows"].contains("precision_ci95"));
  EXPECT_TRUE(j["windows"].contains("recall_ci95"));
  EXPECT_TRUE(j["by_state"]["closed"].contains("label_accuracy_ci95"));
  const nlohmann::json& c = j["by_condition"];
  EXPECT_EQ(c["glazing_u"]["<1"]["windows"], 1);
  EXPECT_EQ(c["glazing_u"]["2-3"]["windows"], 1);
  EXPECT_DOUBLE_EQ(c["glazing_u"]["2-3"]["label_accuracy"].get<double>(), 0.0);
  EXPECT_EQ(c["glazing_u"][">=4.5"]["windows"], 1);
  EXPECT_EQ(c["season"]["cooling"]["windows"], 3);
  EXPECT_FALSE(c["season"].contains("heating"));
  EXPECT_EQ(c["delta_t"]["10-15"]["windows"], 3);
  EXPECT_NEAR(c["delta_t"]["10-15"]["label_accuracy"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(c["wall_thickness"]["0.25-0.35"]["windows"], 3);
  EXPECT_EQ(c["opening"]["0.3-0.6"]["windows"], 1);  // b, opening 0.4; only open/tilted
  EXPECT_EQ(c["opening"].size(), 1u);
  EXPECT_EQ(c["leak_severity"]["0.5-0.75"]["windows"], 1);  // c, 0.5; only damaged
  EXPECT_EQ(c["leak_severity"].size(), 1u);
  EXPECT_EQ(c["state"]["tilted"]["matched"], 1);
  EXPECT_DOUBLE_EQ(c["state"]["tilted"]["recall"].get<double>(), 1.0);

  // The room record carries what the summary needs: read back, same summary.
  nlohmann::json record = RoomScoreToJson(s);
  record["sums"] = RoomScoreSums(s);
  RoomScore back;
  std::string error;
  ASSERT_TRUE(RoomScoreFromRecord(record, &back, &error)) << error;
  const nlohmann::json again = Summarize("unit", "robust", {back}, 1.0);
  EXPECT_EQ(again["labels"], j["labels"]);
  EXPECT_EQ(again["by_condition"], j["by_condition"]);
}

}  // namespace
}  // namespace thermo::scenarios
