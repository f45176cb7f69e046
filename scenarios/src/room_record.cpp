// Room records of a suite run read back for resuming (see room_record.h).
#include "thermo/scenarios/room_record.h"

#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>

namespace thermo::scenarios {
using nlohmann::json;

namespace {

const char* const kLabelNames[3] = {"closed", "open", "damaged"};

std::optional<sim::WindowState> ParseState(const std::string& name) {
  for (int i = 0; i < 4; ++i) {
    const auto state = static_cast<sim::WindowState>(i);
    if (name == sim::ToString(state)) return state;
  }
  return std::nullopt;
}

}  // namespace

std::optional<core::WindowLabel> ParseWindowLabel(const std::string& name) {
  for (int i = 0; i < core::kNumLabels; ++i) {
    const auto label = static_cast<core::WindowLabel>(i);
    if (name == core::ToString(label)) return label;
  }
  return std::nullopt;
}

bool ReadJsonFile(const std::filesystem::path& file, json* j, std::string* error) {
  std::ifstream in(file);
  if (!in) {
    *error = file.string() + ": cannot open";
    return false;
  }
  try {
    in >> *j;
  } catch (const json::exception& e) {
    *error = file.string() + ": not valid JSON: " + e.what();
    return false;
  }
  return true;
}

std::string HashHex(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof(out), "%016llx", static_cast<unsigned long long>(hash));
  return out;
}

json RoomScoreSums(const RoomScore& score) {
  return {{"iou", score.sum_iou}, {"log_loss", score.sum_log_loss}};
}

bool RoomScoreFromRecord(const json& j, RoomScore* score, std::string* error) {
  try {
    RoomScore s;
    s.room = j.at("room").get<std::string>();
    s.features = j.at("features").get<std::vector<std::string>>();
    s.failed_stage = j.at("failed_stage").get<std::string>();
    s.failure = j.at("failure").get<std::string>();
    const json& walls = j.at("walls");
    s.walls_success = walls.at("success").get<bool>();
    s.walls_detected = walls.at("detected").get<bool>();
    s.wall_offset_error_m = walls.at("offset_error_m").get<double>();
    s.wall_angle_error_deg = walls.at("angle_error_deg").get<double>();
    s.wall_confidence = walls.at("confidence").get<double>();
    s.inferred_walls = walls.at("inferred_walls").get<int>();
    s.inferred_wall_offset_error_m = walls.at("inferred_offset_error_m").get<double>();
    const json& windows = j.at("windows");
    s.true_windows = windows.at("true").get<int>();
    s.detected_windows = windows.at("detected").get<int>();
    s.matched_windows = windows.at("matched").get<int>();
    for (const json& o : windows.at("outcomes")) {
      WindowOutcome outcome;
      outcome.id = o.at("id").get<std::string>();
      const auto state = ParseState(o.at("state").get<std::string>());
      if (!state) {
        *error = "windows.outcomes: unknown state '" + o.at("state").get<std::string>() + "'";
        return false;
      }
      outcome.state = *state;
      outcome.glazing_u = o.at("glazing_u").get<double>();
      outcome.opening = o.at("opening").get<double>();
      outcome.leak_severity = o.at("leak_severity").get<double>();
      if (o.contains("observed_points")) {
        outcome.observed_points = o.at("observed_points").get<long>();
        outcome.scanned_points = o.at("scanned_points").get<long>();
      }
      if (o.at("matched").get<bool>()) {
        outcome.detected = o.at("detected").get<int>();
        outcome.iou = o.at("iou").get<double>();
        const auto label = ParseWindowLabel(o.at("predicted").get<std::string>());
        if (!label) {
          *error = "windows.outcomes: unknown label '" + o.at("predicted").get<std::string>() + "'";
          return false;
        }
        outcome.predicted = *label;
        outcome.log_loss = o.at("log_loss").get<double>();
        // A matched window without labeling evidence.
        outcome.labelled = o.at("labelled").get<bool>();
        outcome.confidence = o.at("confidence").get<double>();
        outcome.posterior = o.at("posterior").get<std::array<double, 3>>();
        if (!outcome.labelled) ++s.unlabelled[TrueLabelIndex(outcome.state)];
      }
      s.window_outcomes.push_back(std::move(outcome));
    }
    if (static_cast<int>(s.window_outcomes.size()) != s.true_windows) {
      *error = "windows.outcomes has " + std::to_string(s.window_outcomes.size()) +
               " entries but windows.true is " + std::to_string(s.true_windows);
      return false;
    }
    const json& confusion = j.at("labels").at("confusion");
    for (int t = 0; t < 3; ++t) {
      for (int p = 0; p < 3; ++p) {
        s.confusion[t][p] = confusion.at(kLabelNames[t]).at(kLabelNames[p]).get<int>();
      }
    }
    const json& sums = j.at("sums");
    s.sum_iou = sums.at("iou").get<double>();
    s.sum_log_loss = sums.at("log_loss").get<double>();
    s.mapping_median_abs_error_k = j.at("mapping").at("median_abs_error_k").get<double>();
    const json& mapping = j.at("mapping");
    s.mapping_points = mapping.at("points").get<std::size_t>();
    // Occlusion and depth-edge counts (absent in records of older scoring).
    s.mapping_edge_points = mapping.value("edge_points", std::size_t{0});
    s.mapping_coloured_points = mapping.value("coloured_points", std::size_t{0});
    s.mapping_occluded_points = mapping.value("occluded_points", std::size_t{0});
    s.mapping_window_median_abs_error_k = mapping.value("window_median_abs_error_k", 0.0);
    s.mapping_window_points = mapping.value("window_points", std::size_t{0});
    s.mapping_occlusion_scored =
        mapping.contains("occlusion_error_rate") && mapping["occlusion_error_rate"].is_number();
    if (s.mapping_occlusion_scored) {
      s.mapping_occlusion_error_rate = mapping["occlusion_error_rate"].get<double>();
    }
    s.runtime_s = j.at("runtime_s").at("total").get<double>();
    const json& conditions = j.at("conditions");
    s.delta_t_k = conditions.at("delta_t_k").is_number() ? conditions.at("delta_t_k").get<double>()
                                                         : std::numeric_limits<double>::quiet_NaN();
    s.wall_thickness_m = conditions.at("wall_thickness_m").is_number()
                             ? conditions.at("wall_thickness_m").get<double>()
                             : std::numeric_limits<double>::quiet_NaN();
    s.detail = j.at("detail");
    *score = std::move(s);
    return true;
  } catch (const json::exception& e) {
    *error = std::string("malformed room record: ") + e.what();
    return false;
  }
}

bool WindowStatsFromJson(const json& j, std::vector<WindowStats>* stats, std::string* error) {
  try {
    std::vector<WindowStats> out;
    for (const json& w : j) {
      WindowStats s;
      s.id = w.at("id").get<std::string>();
      s.state = w.at("state").get<std::string>();
      s.points = w.at("points").get<int>();
      s.mean_c = w.at("mean_c").get<double>();
      s.variance_k2 = w.at("variance_k2").get<double>();
      s.roughness_k = w.at("roughness_k").get<double>();
      // Absent in records of older window statistics.
      s.full_points = w.value("full_points", 0);
      s.roughness_full_k = w.value("roughness_full_k", 0.0);
      s.roughness_detrended_k = w.value("roughness_detrended_k", 0.0);
      s.variance_detrended_k2 = w.value("variance_detrended_k2", 0.0);
      s.has_field = w.contains("roughness_field_k");
      s.variance_field_k2 = w.value("variance_field_k2", 0.0);
      s.roughness_field_k = w.value("roughness_field_k", 0.0);
      s.roughness_full_field_k = w.value("roughness_full_field_k", 0.0);
      s.occluded_points = w.value("occluded_points", 0);
      s.roughness_occlusion_fixed_k = w.value("roughness_occlusion_fixed_k", 0.0);
      s.roughness_error_k = w.value("roughness_error_k", 0.0);
      out.push_back(std::move(s));
    }
    *stats = std::move(out);
    return true;
  } catch (const json::exception& e) {
    *error = std::string("malformed window_stats: ") + e.what();
    return false;
  }
}

}  // namespace thermo::scenarios
