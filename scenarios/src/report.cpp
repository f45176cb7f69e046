// The HTML report of a suite run (see report.h): tables, the window-statistics
// plot, and per chosen room three OSMesa renders re-created from the room's
// scenario by the suite's own simulate → map → pipeline path, plus its
// interactive 3D view (report_view3d.h). Inline CSS, one inline script that
// counts images that failed to load into the body's data-images-failed
// attribute (read back by the headless-browser test) and, when a room is
// rendered, the embedded three.js viewer script; no external assets, so the
// page opens with no network access.
#include "thermo/scenarios/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "report_assets.h"
#include "report_internal.h"
#include "thermo/base/parallel.h"
#include "thermo/hw/palette.h"
#include "thermo/scenarios/breakdown.h"
#include "thermo/scenarios/label_model_file.h"
#include "thermo/scenarios/plots.h"
#include "thermo/scenarios/report_canvas.h"
#include "thermo/scenarios/report_render.h"
#include "thermo/scenarios/report_view3d.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace internal {

const char* const kImageCountScript =
    "<script>window.addEventListener('load',function(){var n=0,i,m=document.images;"
    "for(i=0;i<m.length;++i){if(!(m[i].complete&&m[i].naturalWidth>0))++n;}"
    "document.body.setAttribute('data-images',String(m.length));"
    "document.body.setAttribute('data-images-failed',String(n));});</script>\n";

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

double NumberOr(const json& object, const char* key, double fallback) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : fallback;
}

std::pair<double, double> RoomQuality(const json& record) {
  const json windows = record.value("windows", json::object());
  const json labels = record.value("labels", json::object());
  const double f1 = record.value("failed_stage", "").empty() ? NumberOr(windows, "f1", 0.0) : 0.0;
  const double accuracy =
      NumberOr(windows, "matched", 0.0) > 0 ? NumberOr(labels, "accuracy", 0.0) : 1.0;
  return {f1, accuracy};
}

bool ReadRoomRecords(const fs::path& dir, std::vector<json>* rooms, std::string* error) {
  std::error_code ec;
  if (!fs::is_directory(dir / "rooms", ec)) return true;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir / "rooms")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    json j;
    if (!ReadJsonFile(f, &j, error)) return false;
    if (!j.is_object() || !j.contains("room") || !j["room"].is_string()) {
      *error = f.string() + ": not a room record (no \"room\" name); delete it or rerun the suite";
      return false;
    }
    rooms->push_back(std::move(j));
  }
  return true;
}

}  // namespace internal

using internal::HtmlEscape;
using internal::NumberOr;
using internal::ReadRoomRecords;
using internal::RoomQuality;

namespace {

std::string Number(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string Cell(const json& v) {
  if (v.is_number_float()) return Number(v.get<double>());
  if (v.is_string()) return HtmlEscape(v.get<std::string>());
  return HtmlEscape(v.dump());
}

// A table of the scalar members of each object in `group` (e.g. walls, windows).
void GroupTable(std::ostringstream& html, const json& summary) {
  html << "<table><tr><th>group</th><th>metric</th><th>value</th></tr>\n";
  for (const auto& [group, value] : summary.items()) {
    if (!value.is_object()) continue;
    for (const auto& [metric, v] : value.items()) {
      if (v.is_object() || (v.is_array() && !v.empty() && v[0].is_object())) continue;
      html << "<tr><td>" << HtmlEscape(group) << "</td><td>" << HtmlEscape(metric) << "</td><td>"
           << Cell(v) << "</td></tr>\n";
    }
  }
  html << "</table>\n";
}

// The per-condition breakdown (summary by_condition): recall and label
// accuracy with their 95 % Wilson intervals, per fixed bin.
void ConditionTable(std::ostringstream& html, const json& summary) {
  if (!summary.contains("by_condition") || !summary["by_condition"].is_object()) return;
  html << "<h2>Per condition</h2>\n<table><tr><th>condition</th><th>bin</th><th>windows</th>"
          "<th>recall [95 % CI]</th><th>matched</th><th>label accuracy [95 % CI]</th></tr>\n";
  auto rate = [](const json& c, const char* key) {
    const auto it = c.find(key);
    return (it != c.end() && it->is_number() ? Number(it->get<double>()) : std::string("–")) +
           CiText(c, std::string(key) + "_ci95");
  };
  for (const std::string& axis : ConditionAxes()) {
    if (!summary["by_condition"].contains(axis)) continue;
    const json& bins = summary["by_condition"][axis];
    for (const std::string& bin : OrderedConditionBins(bins)) {
      const json& c = bins[bin];
      html << "<tr><td>" << HtmlEscape(axis) << "</td><td>" << HtmlEscape(bin) << "</td><td>"
           << c.value("windows", 0) << "</td><td>" << rate(c, "recall") << "</td><td>"
           << c.value("matched", 0) << "</td><td>" << rate(c, "label_accuracy") << "</td></tr>\n";
    }
  }
  html << "</table>\n";
}

// A coloured square for legends.
std::string Swatch(Rgb colour) {
  return "<span class=\"sw\" style=\"background:" + CssColour(colour) + "\"></span>";
}

// Everything a rendered room needs, re-created from its scenario.
struct Replay {
  bool ok = false;
  std::string error;       // why the room could not be re-created
  std::string difference;  // where the re-run detection differs from the record ("" = same)
  bool hash_matches = true;
  core::ThermalCloud cloud;
  GroundTruth truth;
  double seconds = 0.0;
};

Replay ReplayRoom(const fs::path& dir, const json& record) {
  Replay replay;
  const auto start = std::chrono::steady_clock::now();
  const std::string room = record.value("room", "");
  const fs::path scenario = dir / "scenarios" / (room + ".yaml");
  sim::RoomSpec spec;
  std::string error;
  if (!LoadScenario(scenario, &spec, &error)) {
    replay.error = "cannot re-create the room: " + error;
    return replay;
  }
  core::Variant variant = core::Variant::kRobust;
  std::optional<core::StageVariants> stages;
  const auto season = ParseSeason(record.value("season", "auto"));
  if (!ParseVariantLabel(record.value("variant", "robust"), &variant, &stages) || !season) {
    replay.error = "the record names an unknown variant or season";
    return replay;
  }
  SuiteOptions suite_options;
  suite_options.variant = variant;
  suite_options.stages = stages;
  suite_options.season = *season;
  // The model the suite ran with (its record's label_model.file).
  const std::string model_file =
      record.value("label_model", json::object()).value("file", std::string("default"));
  if (model_file != "default") {
    core::LogStatModel model;
    if (!LoadLabelModel(model_file, &model, &error)) {
      replay.error = "cannot re-create the room's labeling: " + error;
      return replay;
    }
    suite_options.label_model = std::make_shared<const core::LogStatModel>(std::move(model));
    suite_options.label_model_file = model_file;
  }
  replay.hash_matches = RoomInputHash(spec, suite_options) == record.value("input_hash", "");
  try {
    SimulatedRoom simulated = SimulateRoom(spec);
    // The suite's own pipeline call (suite_runner.cpp, RunSuite).
    core::PipelineOptions pipeline;
    pipeline.variant = variant;
    pipeline.stages = stages;
    pipeline.season = *season;
    pipeline.seed = static_cast<unsigned>(spec.seed);
    pipeline.label_model = SuiteLabelModel(suite_options);
    const core::PipelineResult result = RunPipeline(simulated.mapping.cloud, pipeline);
    replay.difference = JsonDifference(record.value("result", json::object()),
                                       PipelineResultToJson(result), {"timings"}, "result");
    replay.cloud = std::move(simulated.mapping.cloud);
    replay.truth = std::move(simulated.truth);
    replay.ok = true;
  } catch (const std::exception& e) {
    replay.error = std::string("the simulator failed while re-creating the room: ") + e.what();
  }
  replay.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return replay;
}

core::WallLine ToWallLine(const TruthWall& wall) {
  core::WallLine line;
  line.normal = wall.normal_data;
  line.offset = wall.offset;
  return line;
}

// The room's heading and its record's figures (walls, windows, f1, labels,
// failure).
void RoomHeading(std::ostringstream& html, const std::string& room, const json& record,
                 const json& windows_json) {
  html << "<section id=\"room-" << HtmlEscape(room) << "\"><h3>" << HtmlEscape(room) << "</h3>\n";
  html << "<p>walls ok: " << Cell(record.value("walls", json::object()).value("success", json()))
       << " · windows true / detected / matched: " << Cell(windows_json.value("true", json()))
       << " / " << Cell(windows_json.value("detected", json())) << " / "
       << Cell(windows_json.value("matched", json())) << " · f1 "
       << Cell(windows_json.value("f1", json())) << " · label accuracy "
       << Cell(record.value("labels", json::object()).value("accuracy", json()));
  if (!record.value("failed_stage", "").empty()) {
    html << " · <b>failed stage " << HtmlEscape(record.value("failed_stage", ""))
         << "</b>: " << HtmlEscape(record.value("failure", ""));
  }
  html << "</p>\n";
}

// The note on how the room was re-created and whether the re-run matches
// the record.
void ReplayNote(std::ostringstream& html, const std::string& room, const Replay& replay) {
  html << "<p class=\"note\">Thermal cloud re-created from <code>scenarios/" << HtmlEscape(room)
       << ".yaml</code> in " << Number(replay.seconds, 3) << " s. ";
  if (!replay.hash_matches) {
    html << "<span class=\"warn\">The scenario file or options differ from the ones the record "
            "was computed from (input hash).</span> ";
  }
  if (replay.difference.empty()) {
    html << "The re-run detection equals the record's (walls, windows, labels, posteriors).";
  } else {
    html << "<span class=\"warn\">The re-run detection differs from the record (the pipeline or "
            "simulator changed since the suite ran?): "
         << HtmlEscape(replay.difference)
         << ". The figures show the recorded detection over the re-created cloud.</span>";
  }
  html << "</p>\n";
}

// The recorded detection against the truth: the true window of each
// detection (-1 for a false one) and the outlines to draw (missed true
// windows first, in the record's outcome order, then every detection).
struct WindowOutcomes {
  std::vector<int> true_of_detected;
  std::vector<Outline> outlines;
  int missed = 0, matched = 0, false_detections = 0;
};

WindowOutcomes OutcomesOf(const json& windows_json, const GroundTruth& truth,
                          const core::PipelineResult& recorded) {
  WindowOutcomes result;
  result.true_of_detected.assign(recorded.windows.size(), -1);
  const json outcomes = windows_json.value("outcomes", json::array());
  for (const json& outcome : outcomes) {
    const int detected = outcome.value("detected", -1);
    const bool matched = outcome.value("matched", false);
    const std::string id = outcome.value("id", "");
    int truth_index = -1;
    for (std::size_t k = 0; k < truth.windows.size(); ++k) {
      if (truth.windows[k].id == id) truth_index = static_cast<int>(k);
    }
    if (matched && detected >= 0 && static_cast<std::size_t>(detected) < recorded.windows.size()) {
      result.true_of_detected[static_cast<std::size_t>(detected)] = truth_index;
    } else if (truth_index >= 0) {
      result.outlines.push_back(
          {truth.windows[static_cast<std::size_t>(truth_index)].corners_data, kMissedColour});
      ++result.missed;
    }
  }
  for (std::size_t k = 0; k < recorded.windows.size(); ++k) {
    const bool matched = result.true_of_detected[k] >= 0;
    result.outlines.push_back(
        {recorded.windows[k].corners_data, matched ? kMatchedColour : kFalseColour});
    (matched ? result.matched : result.false_detections)++;
  }
  return result;
}

// Figure (a), the overhead false-colour view with window outlines (paper
// Fig. 7), written to folder/<room>_view.png, and the room's 3D view (or the
// note why it has none); false with *error when the PNG cannot be written.
bool ThermalViewFigure(GlCanvas& canvas, const fs::path& folder, const std::string& room,
                       const Replay& replay, const core::PipelineResult& recorded,
                       const WindowOutcomes& outcomes, int size, bool with_view3d,
                       std::ostringstream& html, std::string* error) {
  const std::string view_file = room + "_view.png";
  const std::vector<std::size_t> shown = ThermalViewPoints(replay.cloud, replay.truth);
  std::vector<float> shown_c;
  shown_c.reserve(shown.size());
  for (std::size_t i : shown) shown_c.push_back(replay.cloud.temperature_c[i]);
  const std::array<double, 2> range = hw::DisplayRange(shown_c);
  const ViewCamera camera = OverheadCamera(replay.truth, size, size);
  DrawThermalView(canvas, camera, replay.cloud, shown, range, outcomes.outlines, 2.0f);
  if (!canvas.WritePng(folder / view_file, error)) return false;

  // Legend: the ironbow ramp as a CSS gradient of the same palette.
  std::string ramp;
  for (int k = 0; k <= 8; ++k) {
    const auto c = hw::Ironbow(k / 8.0);
    ramp += (k ? "," : "") + CssColour(Rgb{c[0], c[1], c[2]});
  }
  html << "<div class=\"figs\"><figure><img src=\"report/" << HtmlEscape(view_file) << "\" width=\""
       << size << "\" height=\"" << size << "\" alt=\"thermal point cloud of " << HtmlEscape(room)
       << "\"><figcaption>"
       << "<b>(a) Thermal point cloud</b> seen from above (ceiling left out, D's +y up), "
       << shown.size() << " points. Ironbow "
       << "<span class=\"ramp\" style=\"background:linear-gradient(to right," << ramp
       << ")\"></span> " << Number(range[0], 3) << " … " << Number(range[1], 3)
       << " °C (1st–99th percentile); " << Swatch(kUnseenColour) << " no thermal image.<br>"
       << Swatch(kMatchedColour) << " detected, matched (" << outcomes.matched << ") · "
       << Swatch(kFalseColour) << " false detection (" << outcomes.false_detections << ") · "
       << Swatch(kMissedColour) << " missed true window (" << outcomes.missed
       << ")</figcaption></figure>\n";
  // The same cloud and windows in the interactive 3D view.
  if (with_view3d) {
    html << View3dFigure(room,
                         View3dPayload(replay.cloud, shown, range, replay.truth, recorded,
                                       outcomes.true_of_detected),
                         size);
  } else {
    html << "<p class=\"note\">No 3D view: the page has the " << kView3dMaxViews
         << " allowed (a browser keeps at most 16 WebGL contexts per page).</p>\n";
  }
  return true;
}

// Figure (b), the floor-plane projection with true and detected walls (paper
// Fig. 3), written to folder/<room>_plan.png; false with *error when the PNG
// cannot be written.
bool FloorPlanFigure(GlCanvas& canvas, const fs::path& folder, const std::string& room,
                     const Replay& replay, const core::PipelineResult& recorded, int size,
                     std::ostringstream& html, std::string* error) {
  const std::string plan_file = room + "_plan.png";
  const PlanExtent extent = PlanExtentOf(replay.truth, size, size);
  std::vector<core::WallLine> true_walls, detected_walls;
  for (const TruthWall& wall : replay.truth.walls) true_walls.push_back(ToWallLine(wall));
  if (recorded.walls.ok) {
    detected_walls.assign(recorded.walls.walls.begin(), recorded.walls.walls.end());
  }
  DrawFloorPlan(canvas, extent, replay.cloud.points_data, replay.truth.floor_z_data,
                replay.truth.ceiling_z_data, true_walls, detected_walls);
  if (!canvas.WritePng(folder / plan_file, error)) return false;
  html << "<figure><img src=\"report/" << HtmlEscape(plan_file) << "\" width=\"" << size
       << "\" height=\"" << size << "\" alt=\"floor-plane projection of " << HtmlEscape(room)
       << "\"><figcaption><b>(b) Projection onto the floor plane</b> of the points between "
          "floor + 0.15 m and ceiling − 0.15 m (frame D, x right "
       << Number(extent.x0, 3) << " … " << Number(extent.x1, 3) << " m, y up "
       << Number(extent.y0, 3) << " … " << Number(extent.y1, 3) << " m).<br>"
       << Swatch(kTrueWallColour) << " true walls · " << Swatch(kDetectedWallColour)
       << " detected walls" << (recorded.walls.ok ? "" : " (none: the wall stage failed)")
       << "</figcaption></figure>\n";
  return true;
}

// One histogram panel per detected window: its points' temperatures, its
// predicted label's colour and its true state's (kFalseColour for a false
// detection).
std::vector<HistogramPanel> HistogramPanels(const Replay& replay,
                                            const core::PipelineResult& recorded,
                                            const std::vector<int>& true_of_detected) {
  std::vector<HistogramPanel> panels;
  for (std::size_t k = 0; k < recorded.windows.size(); ++k) {
    HistogramPanel panel;
    panel.temperature_c = WindowPointTemperatures(replay.cloud, recorded.windows[k].corners_data);
    panel.bar_colour = LabelColour(recorded.windows[k].label);
    const int t = true_of_detected[k];
    panel.strip_colour = t >= 0 ? LabelColour(static_cast<core::WindowLabel>(TrueLabelIndex(
                                      replay.truth.windows[static_cast<std::size_t>(t)].state)))
                                : kFalseColour;
    panels.push_back(std::move(panel));
  }
  return panels;
}

// The histograms' common x range: the panels' lowest to highest temperature
// (at least 0.1 K wide); the display range of none when no panel has a point.
std::array<double, 2> HistogramRange(const std::vector<HistogramPanel>& panels) {
  std::vector<float> all_c;
  for (const HistogramPanel& panel : panels) {
    all_c.insert(all_c.end(), panel.temperature_c.begin(), panel.temperature_c.end());
  }
  std::array<double, 2> hist_range = hw::DisplayRange(all_c);
  if (!all_c.empty()) {
    hist_range[0] = *std::min_element(all_c.begin(), all_c.end());
    hist_range[1] =
        std::max<double>(*std::max_element(all_c.begin(), all_c.end()), hist_range[0] + 0.1);
  }
  return hist_range;
}

// The table under figure (c): per panel the predicted label, P(error), the
// true window, the point count and the highest bin.
void HistogramTable(std::ostringstream& html, const Replay& replay,
                    const core::PipelineResult& recorded, const std::vector<int>& true_of_detected,
                    const std::vector<HistogramPanel>& panels, const std::vector<int>& highest) {
  html << "<table><tr><th>panel</th><th>predicted</th><th>P(error)</th><th>true window</th>"
          "<th>points</th><th>highest bin</th></tr>\n";
  for (std::size_t k = 0; k < recorded.windows.size(); ++k) {
    const int t = true_of_detected[k];
    std::string truth_text = "false detection";
    if (t >= 0) {
      const TruthWindow& w = replay.truth.windows[static_cast<std::size_t>(t)];
      truth_text = w.id + " (" + sim::ToString(w.state) + ")";
    }
    html << "<tr><td>" << k + 1 << "</td><td>" << Swatch(panels[k].bar_colour) << " "
         << core::ToString(recorded.windows[k].label) << "</td><td>"
         << Number(recorded.windows[k].p_error, 3) << "</td><td>" << Swatch(panels[k].strip_colour)
         << " " << HtmlEscape(truth_text) << "</td><td>" << panels[k].temperature_c.size()
         << "</td><td>" << highest[k] << "</td></tr>\n";
  }
}

// Figure (c), the temperature histograms of the detected windows' points
// (paper Fig. 5), written to folder/<room>_hist.png, with its table; closes
// the figures and the room's section. False with *error when the PNG cannot
// be written.
bool HistogramFigure(const fs::path& folder, const std::string& room, const Replay& replay,
                     const core::PipelineResult& recorded, const std::vector<int>& true_of_detected,
                     std::ostringstream& html, std::string* error) {
  if (recorded.windows.empty()) {
    html << "<figure><figcaption><b>(c) Window histograms</b>: no window was detected."
         << "</figcaption></figure></div>\n</section>\n";
    return true;
  }
  const std::string hist_file = room + "_hist.png";
  const std::vector<HistogramPanel> panels = HistogramPanels(replay, recorded, true_of_detected);
  const std::array<double, 2> hist_range = HistogramRange(panels);
  HistogramLayout layout;
  GlCanvas hist_canvas(layout.panel_width * static_cast<int>(panels.size()), layout.height);
  const std::vector<int> highest =
      DrawHistograms(hist_canvas, panels, hist_range[0], hist_range[1], layout);
  if (!hist_canvas.WritePng(folder / hist_file, error)) return false;
  html << "<figure class=\"wide\"><img src=\"report/" << HtmlEscape(hist_file) << "\" width=\""
       << hist_canvas.width() << "\" height=\"" << hist_canvas.height()
       << "\" alt=\"window temperature histograms of " << HtmlEscape(room) << "\"><figcaption>"
       << "<b>(c) Temperature histograms</b> of each detected window's points (within its "
          "rectangle, ≤ 0.3 m off its plane), left to right, x "
       << Number(hist_range[0], 3) << " … " << Number(hist_range[1], 3) << " °C in " << layout.bins
       << " bins, bars scaled to each panel's highest bin. Bars: predicted "
       << Swatch(LabelColour(core::WindowLabel::kClosed)) << " closed "
       << Swatch(LabelColour(core::WindowLabel::kOpen)) << " open "
       << Swatch(LabelColour(core::WindowLabel::kDamaged))
       << " damaged; top strip: true state in the same colours (tilted = open), "
       << Swatch(kFalseColour) << " false detection.</figcaption>\n";
  HistogramTable(html, replay, recorded, true_of_detected, panels, highest);
  html << "</table></figure></div>\n</section>\n";
  return true;
}

// The HTML of one rendered room: writes its three PNGs into DIR/report/.
bool RenderRoom(const fs::path& dir, const json& record, const Replay& replay,
                const ReportOptions& options, bool with_view3d, std::ostringstream& html,
                std::string* error) {
  const std::string room = record.value("room", "");
  const json windows_json = record.value("windows", json::object());
  RoomHeading(html, room, record, windows_json);
  if (!replay.ok) {
    html << "<p class=\"warn\">No renders: " << HtmlEscape(replay.error) << "</p></section>\n";
    return true;
  }
  ReplayNote(html, room, replay);

  core::PipelineResult recorded;
  std::string parse_error;
  if (!PipelineResultFromJson(record.value("result", json::object()), &recorded, &parse_error)) {
    *error = (dir / "rooms" / (room + ".json")).string() + ": " + parse_error;
    return false;
  }
  const WindowOutcomes outcomes = OutcomesOf(windows_json, replay.truth, recorded);
  const int size = options.image_size;
  GlCanvas canvas(size, size);
  const fs::path folder = dir / "report";
  return ThermalViewFigure(canvas, folder, room, replay, recorded, outcomes, size, with_view3d,
                           html, error) &&
         FloorPlanFigure(canvas, folder, room, replay, recorded, size, html, error) &&
         HistogramFigure(folder, room, replay, recorded, outcomes.true_of_detected, html, error);
}

bool IsNumber(const std::string& text) {
  return !text.empty() && text.size() < 7 &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

std::string JsonDifference(const json& a, const json& b, const std::vector<std::string>& ignore,
                           const std::string& path) {
  const std::string where = path.empty() ? "(top)" : path;
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (x == y || std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y))) return "";
    return where + ": " + a.dump() + " vs " + b.dump();
  }
  if (a.type() != b.type()) return where + ": " + a.dump() + " vs " + b.dump();
  if (a.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (std::find(ignore.begin(), ignore.end(), key) != ignore.end()) continue;
      if (!b.contains(key)) return path + "." + key + ": missing in the re-run";
      const std::string d = JsonDifference(value, b.at(key), ignore, path + "." + key);
      if (!d.empty()) return d;
    }
    for (const auto& [key, value] : b.items()) {
      if (std::find(ignore.begin(), ignore.end(), key) != ignore.end()) continue;
      if (!a.contains(key)) return path + "." + key + ": missing in the record";
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) {
      return where + ": " + std::to_string(a.size()) + " entries vs " + std::to_string(b.size());
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d =
          JsonDifference(a[i], b[i], ignore, path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : where + ": " + a.dump() + " vs " + b.dump();
}

bool SelectRenderedRooms(const std::vector<json>& records, const std::string& renders,
                         std::vector<std::size_t>* chosen, std::string* error) {
  chosen->clear();
  const std::size_t n = records.size();
  std::size_t worst = 0;
  if (renders == "none") return true;
  if (renders == "all" || (renders == "auto" && n <= 12)) {
    for (std::size_t i = 0; i < n; ++i) chosen->push_back(i);
    return true;
  }
  if (renders == "auto") {
    worst = 8;
  } else if (IsNumber(renders)) {
    worst = static_cast<std::size_t>(std::stoul(renders));
  } else {
    // A comma-separated list of room names.
    std::stringstream list(renders);
    std::string name;
    while (std::getline(list, name, ',')) {
      if (name.empty()) continue;
      std::size_t found = n;
      for (std::size_t i = 0; i < n; ++i) {
        if (records[i].value("room", "") == name) found = i;
      }
      if (found == n) {
        *error = "--renders: no room named '" + name +
                 "' in this suite output (give all, none, auto, a number or room names)";
        return false;
      }
      if (std::find(chosen->begin(), chosen->end(), found) == chosen->end()) {
        chosen->push_back(found);
      }
    }
    if (chosen->empty()) {
      *error = "--renders: empty value (give all, none, auto, a number or room names)";
      return false;
    }
    return true;
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  // Worst first (ties keep the records' name order).
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return RoomQuality(records[a]) < RoomQuality(records[b]);
  });
  for (std::size_t k = 0; k < std::min(worst, n); ++k) chosen->push_back(order[k]);
  // Plus the two best not chosen yet, most true windows first among equals.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto qa = RoomQuality(records[a]), qb = RoomQuality(records[b]);
    if (qa != qb) return qa > qb;
    return NumberOr(records[a].value("windows", json::object()), "true", 0) >
           NumberOr(records[b].value("windows", json::object()), "true", 0);
  });
  std::size_t good = 0;
  for (std::size_t k = 0; k < n && good < 2; ++k) {
    if (std::find(chosen->begin(), chosen->end(), order[k]) != chosen->end()) continue;
    chosen->push_back(order[k]);
    ++good;
  }
  return true;
}

bool WriteReport(const fs::path& dir, fs::path* page, std::string* error) {
  return WriteReport(dir, ReportOptions{}, page, error);
}

namespace {

// DIR/summary.json into *summary; false with *error naming the file.
bool ReadSummary(const fs::path& dir, json* summary, std::string* error) {
  std::ifstream in(dir / "summary.json");
  if (!in) {
    *error = (dir / "summary.json").string() + ": not found (run `thermo suite ... --out " +
             dir.string() + "` first)";
    return false;
  }
  try {
    in >> *summary;
  } catch (const json::exception& e) {
    *error = (dir / "summary.json").string() + ": not valid JSON: " + e.what();
    return false;
  }
  return true;
}

// Variance vs roughness of the true windows with points, one series per
// state (paper Eq. 5's features).
std::vector<ScatterSeries> WindowStatsSeries(const std::vector<json>& rooms) {
  std::vector<ScatterSeries> series = {{"closed", {}, {}, 40, 110, 220},
                                       {"open", {}, {}, 230, 130, 20},
                                       {"tilted", {}, {}, 150, 60, 200},
                                       {"damaged", {}, {}, 200, 30, 30}};
  for (const json& r : rooms) {
    for (const json& w : r.value("window_stats", json::array())) {
      if (w.value("points", 0) == 0) continue;
      for (ScatterSeries& s : series) {
        if (s.name == w.value("state", "")) {
          s.x.push_back(w.value("variance_k2", 0.0));
          s.y.push_back(w.value("roughness_k", 0.0));
        }
      }
    }
  }
  return series;
}

// Whether the summary has a reliability diagram's data.
bool HasReliability(const json& summary) {
  return summary.contains("labels") && summary["labels"].contains("reliability") &&
         summary["labels"].contains("ece");
}

// DIR/plots/reliability.png (the one `thermo suite` wrote; drawn here from the
// summary when the folder lacks it) and DIR/plots/window_stats.png; false
// with *error when one cannot be written.
bool WriteReportPlots(const fs::path& dir, const json& summary, const std::vector<json>& rooms,
                      std::string* error) {
  const fs::path reliability_plot = dir / "plots" / "reliability.png";
  if (HasReliability(summary) && !fs::exists(reliability_plot) &&
      !WriteReliabilityDiagram(summary["labels"]["reliability"],
                               summary["labels"]["ece"].get<double>(), reliability_plot, error)) {
    return false;
  }
  const fs::path plot = dir / "plots" / "window_stats.png";
  return WriteLogLogScatter(WindowStatsSeries(rooms),
                            "True windows: variance vs roughness of mapped temperatures",
                            "variance (K^2)", "roughness d(x,K) (K)", plot, error);
}

// The chosen rooms' sections into *renders: re-creates them `threads` at a
// time (each from its own scenario, so the order does not change any pixel)
// and renders in this thread; false with *error from RenderRoom.
bool RenderChosenRooms(const fs::path& dir, const std::vector<json>& rooms,
                       const std::vector<std::size_t>& chosen, const ReportOptions& options,
                       std::ostringstream& renders, std::string* error) {
  const std::size_t threads =
      static_cast<std::size_t>(base::ResolveThreads(static_cast<int>(options.threads)));
  for (std::size_t begin = 0; begin < chosen.size(); begin += threads) {
    const std::size_t end = std::min(chosen.size(), begin + threads);
    std::vector<Replay> replays(end - begin);
    base::ParallelFor(end - begin, 1, static_cast<int>(threads),
                      [&](std::size_t first, std::size_t last) {
                        for (std::size_t k = first; k < last; ++k)
                          replays[k] = ReplayRoom(dir, rooms[chosen[begin + k]]);
                      });
    for (std::size_t k = begin; k < end; ++k) {
      const json& record = rooms[chosen[k]];
      if (!RenderRoom(dir, record, replays[k - begin], options, k < kView3dMaxViews, renders,
                      error)) {
        return false;
      }
      if (options.progress) {
        std::fprintf(stderr, "report: rendered %zu/%zu %s%s\n", k + 1, chosen.size(),
                     record.value("room", "").c_str(),
                     replays[k - begin].ok ? "" : " (could not re-create it)");
      }
    }
  }
  return true;
}

// The page's head (title, inline CSS, the image-failure counting script) and
// its <h1>.
void PageHead(std::ostringstream& html, const json& summary, const ReportOptions& options) {
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<title>thermo report: " << HtmlEscape(summary.value("suite", "")) << "</title>\n"
       << "<style>body{font-family:sans-serif;margin:2em;max-width:90em}"
       << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
       << "padding:2px 8px;text-align:left}th{background:#eee}pre{background:#f6f6f6;"
       << "padding:1em}.figs{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0;max-width:"
       << options.image_size << "px}figure.wide{max-width:none}figure img{display:block;"
       << "max-width:100%;height:auto;border:1px solid #999}.sw{display:inline-block;"
       << "width:.9em;height:.9em;border:1px solid #444;vertical-align:middle}.ramp{"
       << "display:inline-block;width:8em;height:.9em;vertical-align:middle}.warn{color:#b00}"
       << ".note{color:#555}.v3{display:flex;flex-wrap:wrap;gap:1em}.v3 canvas{border:1px "
       << "solid #999;cursor:grab}.v3-side{max-width:20em}.v3-info{margin-top:1em}</style>\n"
       << internal::kImageCountScript << "</head><body>\n";
  html << "<h1>Suite " << HtmlEscape(summary.value("suite", "")) << " — variant "
       << HtmlEscape(summary.value("variant", "")) << " — "
       << HtmlEscape(RoleHeadline(summary.value("role", ""))) << "</h1>\n";
}

// The summary's text, metrics, per-condition table, label calibration (when
// the summary has it) and window statistics sections.
void SummarySections(std::ostringstream& html, const json& summary) {
  html << "<pre>" << HtmlEscape(SummaryText(summary)) << "</pre>\n<h2>Metrics</h2>\n";
  GroupTable(html, summary);
  ConditionTable(html, summary);
  if (HasReliability(summary)) {
    html << "<h2>Label calibration</h2>\n<p>Matched, labelled windows binned by the predicted "
            "label's probability (10 equal-width bins): bar = accuracy of the bin, dot = its "
            "mean confidence, diagonal = perfect calibration; ECE = Σ (n_b / N) |acc_b − "
            "conf_b|.</p>\n"
         << "<img src=\"plots/reliability.png\" width=\"560\" height=\"560\" "
            "alt=\"reliability diagram of the label posteriors\">\n";
  }
  html << "<h2>Window temperature statistics</h2>\n<p>Each true window's mapped temperatures: "
          "variance and roughness (mean |t_j − t_k| over the 4 nearest neighbours), the two "
          "features the paper's energies (Eq. 5) rely on.</p>\n"
       << "<img src=\"plots/window_stats.png\" width=\"720\" height=\"520\" "
          "alt=\"variance vs roughness per state\">\n";
}

// The table of every room's figures; rendered rooms link to their section.
void RoomsTable(std::ostringstream& html, const std::vector<json>& rooms,
                const std::vector<std::size_t>& chosen) {
  html << "<h2>Rooms</h2>\n<table><tr><th>room</th><th>walls ok</th><th>windows (true / "
          "detected / matched)</th><th>f1</th><th>label accuracy</th><th>failure</th>"
          "<th>rerun</th></tr>\n";
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    const json& r = rooms[i];
    const json& walls = r.value("walls", json::object());
    const json& windows = r.value("windows", json::object());
    const std::string name = r.value("room", "");
    const bool rendered = std::find(chosen.begin(), chosen.end(), i) != chosen.end();
    html << "<tr><td>"
         << (rendered ? "<a href=\"#room-" + HtmlEscape(name) + "\">" + HtmlEscape(name) + "</a>"
                      : HtmlEscape(name))
         << "</td><td>" << Cell(walls.value("success", json(nullptr))) << "</td><td>"
         << Cell(windows.value("true", json(nullptr))) << " / "
         << Cell(windows.value("detected", json(nullptr))) << " / "
         << Cell(windows.value("matched", json(nullptr))) << "</td><td>"
         << Cell(windows.value("f1", json(nullptr))) << "</td><td>"
         << Cell(r.value("labels", json::object()).value("accuracy", json(nullptr))) << "</td><td>"
         << HtmlEscape(r.value("failed_stage", "")) << "</td><td><code>"
         << HtmlEscape(r.value("rerun", "")) << "</code></td></tr>\n";
  }
  html << "</table>\n";
}

// The heading and introduction of the renders section.
void RendersIntro(std::ostringstream& html, const std::vector<json>& rooms,
                  const std::vector<std::size_t>& chosen, const ReportOptions& options) {
  html << "<h2 id=\"renders\">Renders</h2>\n";
  if (chosen.empty()) {
    html << "<p>No room was rendered (<code>--renders none</code>).</p>\n";
    return;
  }
  html << "<p>" << chosen.size() << " of " << rooms.size()
       << " rooms rendered with OpenGL (OSMesa, off-screen)"
       << (options.renders == "auto" && rooms.size() > 12
               ? ": the 8 worst by windows f1 then label accuracy, then the 2 best"
               : "")
       << " (<code>thermo report DIR --renders all|none|auto|N|ROOM,…</code>). Each room's "
          "thermal cloud is re-created from its scenario by the suite's simulate → map → "
          "pipeline path; the figures show the recorded detection.</p>\n";
}

}  // namespace

bool WriteReport(const fs::path& dir, const ReportOptions& options, fs::path* page,
                 std::string* error) {
  if (IsSweepFolder(dir)) return WriteSweepReport(dir, page, error);
  if (options.image_size < 64 || options.image_size > 2048) {
    *error = "report image size must be in 64..2048, got " + std::to_string(options.image_size);
    return false;
  }
  json summary;
  if (!ReadSummary(dir, &summary, error)) return false;
  std::vector<json> rooms;
  if (!ReadRoomRecords(dir, &rooms, error)) return false;
  std::vector<std::size_t> chosen;
  if (!SelectRenderedRooms(rooms, options.renders, &chosen, error)) return false;
  if (!WriteReportPlots(dir, summary, rooms, error)) return false;
  std::ostringstream renders;
  if (!RenderChosenRooms(dir, rooms, chosen, options, renders, error)) return false;

  std::ostringstream html;
  PageHead(html, summary, options);
  SummarySections(html, summary);
  RoomsTable(html, rooms, chosen);
  RendersIntro(html, rooms, chosen, options);
  html << renders.str();
  if (renders.str().find("<figure class=\"view3d") != std::string::npos) {
    if (!WriteFileAtomic(dir / "report" / "three.LICENSE", ThreeLicence(), error)) return false;
    html << View3dScriptElement();
  }
  html << "</body></html>\n";
  *page = dir / "index.html";
  return WriteFileAtomic(*page, html.str(), error);
}

}  // namespace thermo::scenarios
