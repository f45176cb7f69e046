// Per-room-feature breakdowns of a suite summary: the rooms
// grouped by clutter level, indoor–outdoor ΔT band, room yaw and station
// count, each group scored with the same metrics as the whole suite. Extends
// summary.json with the key "by_room_feature" (docs/metrics.md keys untouched).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thermo/scenarios/scoring.h"
#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

// The group a room falls into along each breakdown axis.
struct RoomCategories {
  std::string clutter;   // boxes in the room: "none" (0), "light" (1–3), "heavy" (≥ 4)
  std::string delta_t;   // |indoor − outdoor|: "<10K", "10-20K", ">=20K"
  std::string yaw;       // room yaw folded to [0°, 45°]: "aligned" (< 0.5°), "<10deg", ">=10deg"
  std::string stations;  // "1", "2", "3+"
};

RoomCategories CategorizeRoom(const sim::RoomSpec& spec);

// {"clutter": {"none": {...}, ...}, "delta_t": {...}, "yaw": {...},
// "stations": {...}}, each group with rooms, walls_success_rate,
// windows_precision, windows_recall, windows_f1, windows_mean_iou,
// labels_accuracy and labels_matched, computed by Summarize over the group's
// rooms. Precondition: specs and scores are parallel (same room order).
nlohmann::json BreakdownByRoomFeature(const std::vector<sim::RoomSpec>& specs,
                                      const std::vector<RoomScore>& scores);

// Markdown tables of summary["by_state"] and summary["by_room_feature"]
// (empty when the summary has neither).
std::string BreakdownMarkdown(const nlohmann::json& summary);

// " [0.921, 0.973]" for group[key] = [lo, hi] (a 95 % Wilson interval of the
// summary), "" when absent.
std::string CiText(const nlohmann::json& group, const std::string& key);
// The axes of the summary's by_condition in print order, and the bins of one
// axis ordered by their lower edge ("<10", "10-15", …, ">=25"; then the rest).
const std::vector<std::string>& ConditionAxes();
std::vector<std::string> OrderedConditionBins(const nlohmann::json& axis);

}  // namespace thermo::scenarios
