// Scoring of one room's pipeline result against its ground truth, and the
// aggregation of many rooms into a suite summary, with the metric names of
// DESIGN.md §9 (a contract).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "thermo/core/pipeline.h"
#include "thermo/scenarios/ground_truth.h"

namespace thermo::scenarios {

struct MappingTruth {
  std::vector<float> mapped_c;  // per mapped point (NaN = unseen)
  std::vector<float> true_c;    // true surface temperature of the same point
};

struct RoomScore {
  std::string room;
  // walls
  bool walls_success = false;
  double wall_offset_error_m = 0.0, wall_angle_error_deg = 0.0, wall_confidence = 0.0;
  // windows (one-to-one matches by IoU on the wall plane, ≥ 0.5)
  int true_windows = 0, detected_windows = 0, matched_windows = 0;
  double sum_iou = 0.0;
  // labels, on matched windows: confusion[true][predicted], true state as
  // closed/open/damaged (tilted counts as open)
  int confusion[3][3] = {{0}};
  double sum_log_loss = 0.0;
  // mapping
  double mapping_median_abs_error_k = 0.0;
  std::size_t mapping_points = 0;
  double runtime_s = 0.0;
  std::string failed_stage, failure;
  nlohmann::json detail;  // per-window matches, timings, …
};

RoomScore ScoreRoom(const std::string& room, const core::PipelineResult& result,
                    const GroundTruth& truth, const MappingTruth& mapping);

nlohmann::json RoomScoreToJson(const RoomScore& score);
// DESIGN.md §9 summary over rooms.
nlohmann::json Summarize(const std::string& suite, const std::string& variant,
                         const std::vector<RoomScore>& rooms, double total_runtime_s);

}  // namespace thermo::scenarios
