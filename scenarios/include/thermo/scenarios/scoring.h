// Scoring of one room's pipeline result against its ground truth, and the
// aggregation of many rooms into a suite summary, with the metric names of
// docs/metrics.md (a contract).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thermo/core/pipeline.h"
#include "thermo/scenarios/ground_truth.h"

namespace thermo::scenarios {

struct MappingTruth {
  std::vector<float> mapped_c;  // per mapped point (NaN = unseen)
  std::vector<float> true_c;    // true surface temperature of the same point
  // Each empty = not known (e.g. scoring from files): per mapped
  // point, 1 when an image that coloured it cannot see the point's surface
  // (simulator ray from the true camera centre; hw::simbackend::OcclusionErrors),
  // and 1 when the point lies near a depth edge of its scan
  // (hw::simbackend::NearDepthEdges; such points are left out of the
  // temperature error, which is scored away from depth edges).
  std::vector<std::uint8_t> occluded;
  std::vector<std::uint8_t> near_depth_edge;
  // Empty = not known: the mapped points' positions in D,
  // aligned with mapped_c. With them ScoreRoom counts, per true window, the
  // mapped points on it (WindowOutcome::observed_points), i.e. whether the
  // mapped cloud observes the window at all.
  std::vector<Eigen::Vector3f> points_data;
  // Empty = not known: per mapped point, 1 when its true surface belongs to a
  // window (glass, frame, reveal or sash; sim PointTruth::window >= 0). Window
  // points are scored on their own, depth edges included: nearly every point
  // of a window lies within the depth-edge radius of its reveal or glass, so
  // the room-wide error above leaves most of them out.
  std::vector<std::uint8_t> on_window;
};

// A mapped point lies "on" a true window when its projection onto the
// true wall plane falls inside the window's rectangle (u along the wall, z up)
// and it is at most this far from that plane, on either side (glass, frame,
// reveal and an inward sash; points seen through an open window lie metres
// beyond and do not count). The same distance as the IoU's plane test.
inline constexpr double kObservedPlaneDistanceM = 0.5;
// A true window is observable when at least this many mapped points with a
// finite temperature lie on it.
inline constexpr long kMinObservedPoints = 1;

// What happened to one true window (one per GroundTruth window, in order).
struct WindowOutcome {
  std::string id;
  sim::WindowState state = sim::WindowState::kClosed;
  int detected = -1;  // index into PipelineResult::windows, or -1 when unmatched
  double iou = 0.0;
  core::WindowLabel predicted = core::WindowLabel::kClosed;
  double log_loss = 0.0;  // −log max(posterior[true label], 1e-12), matched only
  // False when the matched window had no labeling evidence
  // (core::DetectedWindow::labeled); `predicted` is then meaningless.
  bool labelled = true;
  // Mapped points on the window (see kObservedPlaneDistanceM), with a
  // finite temperature (observed) and in all (scanned); -1 when not known
  // (MappingTruth::points_data not given or of the wrong length).
  long observed_points = -1, scanned_points = -1;
  // The predicted label's probability (max posterior) and the posterior
  // (closed, open, damaged) of a matched window, for calibration.
  double confidence = 0.0;
  std::array<double, 3> posterior{};
  // The true window's conditions (from the ground truth): glazing U (0 = not
  // known), opening (open/tilted), leak severity (damaged).
  double glazing_u = 0.0, opening = 0.0, leak_severity = 0.0;
  // Known and at least kMinObservedPoints observed points.
  bool ObservabilityKnown() const { return observed_points >= 0; }
  bool Observable() const { return observed_points >= kMinObservedPoints; }
};

// Label index of a true state for the confusion matrix: tilted counts as open.
int TrueLabelIndex(sim::WindowState state);

// IoU of a detected window and a true one as axis-aligned rectangles on the
// true wall plane (u = (p − start)·direction along the wall, z up), both in D.
// Zero when the detected window's centroid is more than 0.5 m off that plane
// (a window on the opposite wall projects onto the same u range).
double WallPlaneIoU(const std::array<Eigen::Vector3d, 4>& detected_corners_data,
                    const TruthWindow& truth, const TruthWall& wall);

struct RoomScore {
  std::string room;
  std::vector<std::string> features;  // GroundTruth::features
  bool walls_detected = false;        // the wall stage returned four walls
  // walls
  bool walls_success = false;
  // Mean errors over the walls the pipeline saw (core::WallLine::inferred false).
  double wall_offset_error_m = 0.0, wall_angle_error_deg = 0.0, wall_confidence = 0.0;
  // Walls the pipeline did not see but inferred (robust walls, one
  // completely occluded wall), and the sum of their offset errors. They count
  // in walls_success; they are kept out of the mean errors above.
  int inferred_walls = 0;
  double inferred_wall_offset_error_m = 0.0;
  // windows (one-to-one matches by IoU on the wall plane, ≥ 0.5)
  int true_windows = 0, detected_windows = 0, matched_windows = 0;
  double sum_iou = 0.0;
  std::vector<WindowOutcome> window_outcomes;  // one per true window
  // labels, on matched windows: confusion[true][predicted], true state as
  // closed/open/damaged (tilted counts as open)
  int confusion[3][3] = {{0}};
  double sum_log_loss = 0.0;
  // Matched windows without labeling evidence, by true
  // label. They are not in `confusion`, count as errors in labels.accuracy
  // (correct / matched) and enter log loss with their uniform posterior.
  int unlabelled[3] = {0};
  // mapping
  double mapping_median_abs_error_k = 0.0;
  std::size_t mapping_points = 0;
  // Points left out as near depth edges; coloured points and those
  // coloured from an image that cannot see them (occlusion_scored: known).
  std::size_t mapping_edge_points = 0;
  bool mapping_occlusion_scored = false;
  std::size_t mapping_coloured_points = 0, mapping_occluded_points = 0;
  double mapping_occlusion_error_rate = 0.0;
  // Median |mapped − true| over the points on true windows (MappingTruth::
  // on_window), depth edges included, and their number (0 = none or unknown).
  double mapping_window_median_abs_error_k = 0.0;
  std::size_t mapping_window_points = 0;
  double runtime_s = 0.0;
  // The room's conditions from the ground truth (NaN = not known): indoor −
  // outdoor air temperature (negative in the cooling season) and wall thickness.
  double delta_t_k = std::numeric_limits<double>::quiet_NaN();
  double wall_thickness_m = std::numeric_limits<double>::quiet_NaN();
  std::string failed_stage, failure;
  nlohmann::json detail;  // per-window matches, timings, …
};

// Scores one room (docs/metrics.md). Walls: the four detected lines are matched
// one-to-one to the true walls by closest normals (the permutation with the
// smallest summed angle); success = four walls, each within 10 cm and 2°.
// Windows: greedy one-to-one matching by best WallPlaneIoU ≥ 0.5. Labels on
// matched windows. Mapping: median |mapped − true| over points where both are
// finite and that are not flagged near_depth_edge (arrays of different lengths
// score no points and say so in detail); occlusion_error_rate = occluded /
// coloured (finite mapped) points when `occluded` is given; the window error
// (mapping_window_*) over the points flagged on_window, edges included, when
// on_window is given with the length of mapped_c. Observability of
// each true window (WindowOutcome::observed_points) when points_data is given
// with the length of mapped_c (O(points · windows)).
// runtime_s is the sum of the result's stage timings.
RoomScore ScoreRoom(const std::string& room, const core::PipelineResult& result,
                    const GroundTruth& truth, const MappingTruth& mapping);

nlohmann::json RoomScoreToJson(const RoomScore& score);

// 95 % Wilson score interval of a proportion successes / n (z = 1.959964);
// [0, 1] when n is 0.
struct Interval {
  double lo = 0.0, hi = 1.0;
};
Interval Wilson95(double successes, double n);

// Calibration of the label posteriors: kCalibrationBins equal-width bins of
// the confidence (the predicted label's probability) over [0, 1] (a
// confidence of 1 falls in the last bin). ECE = Σ_b (n_b / N) |acc_b − conf_b|.
inline constexpr int kCalibrationBins = 10;
struct ReliabilityBin {
  double lo = 0.0, hi = 0.0;  // bin edges
  int count = 0;
  double mean_confidence = 0.0, accuracy = 0.0;  // 0 when the bin is empty
};
// Fills `bins` (kCalibrationBins of them) and returns the ECE (0 when empty).
double ExpectedCalibrationError(const std::vector<double>& confidence,
                                const std::vector<bool>& correct,
                                std::vector<ReliabilityBin>* bins);

// Fixed bin edges of the per-condition breakdown (by_condition). A value v
// falls in bin i when edges[i-1] <= v < edges[i] (the first bin below
// edges[0], the last at or above the last edge). Chosen once from the
// generator's documented ranges and the physics, not tuned on results.
inline constexpr std::array<double, 4> kGlazingUEdges = {1.0, 2.0, 3.0, 4.5};    // W/(m²K)
inline constexpr std::array<double, 4> kDeltaTEdges = {10.0, 15.0, 20.0, 25.0};  // |ΔT|, K
inline constexpr std::array<double, 3> kLeakSeverityEdges = {0.3, 0.5, 0.75};
inline constexpr std::array<double, 2> kOpeningEdges = {0.3, 0.6};
inline constexpr std::array<double, 3> kWallThicknessEdges = {0.25, 0.35, 0.45};  // m
// "<1", "1-2", …, ">=4.5" style label of the bin of `value` for `edges`.
std::string ConditionBin(double value, const double* edges, std::size_t count);
// docs/metrics.md summary over rooms with exactly its keys, plus the extra keys
// documented in scenarios/README.md: walls.rooms_detected, windows.true/
// detected/matched, labels.matched, mapping.rooms, failures, by_state (per true
// window state: windows, detected, recall, mean_iou, label_accuracy) and
// by_feature (per RoomFeatures tag: rooms, walls_success_rate, windows_f1,
// labels_accuracy), windows.observable / windows.recall_observable (matched
// over observable true windows, over the rooms where observability is known;
// null when it is known in none). Precision (recall) is 1 when nothing was detected (true).
// mapping: median_abs_error_k is the median of the rooms' medians;
// occlusion_error_rate pools occluded / coloured points over the rooms that
// score it (with max_room_occlusion_error_rate, occlusion_rooms, edge_points);
// window_median_abs_error_k is the median of the medians of the rooms with
// window points (window_rooms; null when there are none).
nlohmann::json Summarize(const std::string& suite, const std::string& variant,
                         const std::vector<RoomScore>& rooms, double total_runtime_s);

}  // namespace thermo::scenarios
