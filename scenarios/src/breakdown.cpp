// Per-room-feature breakdowns of a suite summary (see breakdown.h).
#include "thermo/scenarios/breakdown.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <sstream>

namespace thermo::scenarios {
using nlohmann::json;

namespace {

const char* const kAxes[4] = {"clutter", "delta_t", "yaw", "stations"};

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

std::string CiText(const json& group, const std::string& key) {
  if (!group.is_object() || !group.contains(key) || !group[key].is_array() ||
      group[key].size() != 2 || !group[key][0].is_number() || !group[key][1].is_number())
    return "";
  return " [" + Fixed(group[key][0].get<double>(), 3) + ", " +
         Fixed(group[key][1].get<double>(), 3) + "]";
}

const std::vector<std::string>& ConditionAxes() {
  static const std::vector<std::string> kAxesInOrder = {
      "state", "glazing_u", "delta_t", "season", "leak_severity", "opening", "wall_thickness"};
  return kAxesInOrder;
}

std::vector<std::string> OrderedConditionBins(const json& axis) {
  std::vector<std::pair<double, std::string>> keyed;
  for (const auto& [bin, value] : axis.items()) {
    double key = 1e300;  // names without a number (states, seasons) keep their order, last
    if (!bin.empty() && bin[0] == '<')
      key = -1e300;
    else if (bin.rfind(">=", 0) == 0)
      key = 1e299;
    else if (!bin.empty() && (std::isdigit(static_cast<unsigned char>(bin[0])) != 0))
      key = std::atof(bin.c_str());
    keyed.emplace_back(key, bin);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& item : keyed) out.push_back(item.second);
  return out;
}

RoomCategories CategorizeRoom(const sim::RoomSpec& spec) {
  RoomCategories c;
  const auto boxes =
      std::count_if(spec.objects.begin(), spec.objects.end(),
                    [](const sim::ObjectSpec& o) { return o.kind == sim::ObjectKind::kBox; });
  c.clutter = boxes == 0 ? "none" : boxes < 4 ? "light" : "heavy";
  const double dt = std::abs(spec.indoor_c - spec.outdoor_c);
  c.delta_t = dt < 10.0 ? "<10K" : dt < 20.0 ? "10-20K" : ">=20K";
  const double yaw_mod = std::fmod(std::abs(spec.yaw_deg), 90.0);
  const double yaw = std::min(yaw_mod, 90.0 - yaw_mod);
  c.yaw = yaw < 0.5 ? "aligned" : yaw < 10.0 ? "<10deg" : ">=10deg";
  c.stations = spec.stations.size() <= 1 ? "1" : spec.stations.size() == 2 ? "2" : "3+";
  return c;
}

json BreakdownByRoomFeature(const std::vector<sim::RoomSpec>& specs,
                            const std::vector<RoomScore>& scores) {
  std::map<std::string, std::map<std::string, std::vector<RoomScore>>> groups;
  for (std::size_t i = 0; i < specs.size() && i < scores.size(); ++i) {
    const RoomCategories c = CategorizeRoom(specs[i]);
    const std::string* values[4] = {&c.clutter, &c.delta_t, &c.yaw, &c.stations};
    for (int a = 0; a < 4; ++a) groups[kAxes[a]][*values[a]].push_back(scores[i]);
  }
  json out = json::object();
  for (const auto& [axis, by_value] : groups) {
    json axis_json = json::object();
    for (const auto& [value, rooms] : by_value) {
      const json s = Summarize("", "", rooms, 0.0);
      axis_json[value] = {{"rooms", s["rooms"]},
                          {"walls_success_rate", s["walls"]["success_rate"]},
                          {"windows_precision", s["windows"]["precision"]},
                          {"windows_recall", s["windows"]["recall"]},
                          {"windows_f1", s["windows"]["f1"]},
                          {"windows_mean_iou", s["windows"]["mean_iou"]},
                          {"labels_accuracy", s["labels"]["accuracy"]},
                          {"labels_matched", s["labels"]["matched"]}};
    }
    out[axis] = axis_json;
  }
  return out;
}

std::string BreakdownMarkdown(const json& summary) {
  std::ostringstream md;
  auto num = [](const json& j, const char* key, int digits) {
    return j.contains(key) && j[key].is_number() ? Fixed(j[key].get<double>(), digits)
                                                 : std::string("–");
  };
  if (summary.contains("by_state") && summary["by_state"].is_object()) {
    md << "## Per true window state\n\n| state | windows | detected | recall | mean IoU | label "
          "accuracy |\n|---|---|---|---|---|---|\n";
    for (const auto& [state, s] : summary["by_state"].items()) {
      md << "| " << state << " | " << s.value("windows", 0) << " | " << s.value("detected", 0)
         << " | " << num(s, "recall", 3) << CiText(s, "recall_ci95") << " | "
         << num(s, "mean_iou", 3) << " | " << num(s, "label_accuracy", 3)
         << CiText(s, "label_accuracy_ci95") << " |\n";
    }
    md << "\n";
  }
  if (summary.contains("by_condition") && summary["by_condition"].is_object()) {
    md << "## Per condition (true windows; fixed bins, scenarios/README.md)\n\n| condition | bin | "
          "windows | recall | matched | label accuracy |\n|---|---|---|---|---|---|\n";
    for (const std::string& axis : ConditionAxes()) {
      if (!summary["by_condition"].contains(axis)) continue;
      const json& bins = summary["by_condition"][axis];
      for (const std::string& bin : OrderedConditionBins(bins)) {
        const json& c = bins[bin];
        md << "| " << axis << " | " << bin << " | " << c.value("windows", 0) << " | "
           << num(c, "recall", 3) << CiText(c, "recall_ci95") << " | " << c.value("matched", 0)
           << " | " << num(c, "label_accuracy", 3) << CiText(c, "label_accuracy_ci95") << " |\n";
      }
    }
    md << "\n";
  }
  if (summary.contains("by_room_feature") && summary["by_room_feature"].is_object()) {
    md << "## Per room feature\n\n| feature | group | rooms | walls success | windows P / R / "
          "f1 | mean IoU | label accuracy (matched) |\n|---|---|---|---|---|---|---|\n";
    for (const char* axis : kAxes) {
      if (!summary["by_room_feature"].contains(axis)) continue;
      for (const auto& [value, g] : summary["by_room_feature"][axis].items()) {
        md << "| " << axis << " | " << value << " | " << g.value("rooms", 0) << " | "
           << num(g, "walls_success_rate", 3) << " | " << num(g, "windows_precision", 3) << " / "
           << num(g, "windows_recall", 3) << " / " << num(g, "windows_f1", 3) << " | "
           << num(g, "windows_mean_iou", 3) << " | " << num(g, "labels_accuracy", 3) << " ("
           << g.value("labels_matched", 0) << ") |\n";
      }
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace thermo::scenarios
