// The harness's top level: simulation of a room, the pipeline, scoring and
// whole suites run in parallel with a deterministic outcome.
#include "thermo/scenarios/suite_runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "thermo/base/parallel.h"
#include "thermo/hw/dataset.h"
#include "thermo/hw/version.h"
#include "thermo/scenarios/breakdown.h"
#include "thermo/scenarios/dataset_folder.h"
#include "thermo/scenarios/label_model_file.h"
#include "thermo/scenarios/memory_budget.h"
#include "thermo/scenarios/plots.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/sim_cache.h"
#include "thermo/scenarios/window_stats.h"

namespace thermo::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

std::optional<core::Variant> ParseVariant(const std::string& name) {
  if (name == "paper") return core::Variant::kPaper;
  if (name == "paper-literal") return core::Variant::kPaperLiteral;
  if (name == "robust") return core::Variant::kRobust;
  return std::nullopt;
}

const char* ToString(core::Variant variant) {
  switch (variant) {
    case core::Variant::kPaper:
      return "paper";
    case core::Variant::kPaperLiteral:
      return "paper-literal";
    case core::Variant::kRobust:
      break;
  }
  return "robust";
}

namespace {

const char* ToString(core::Labeler labeler) {
  switch (labeler) {
    case core::Labeler::kPaper:
      return "paper";
    case core::Labeler::kPaperFitted:
      return "paper-fitted";
    case core::Labeler::kRobust:
      break;
  }
  return "robust";
}

constexpr const char* kStageNames[] = {"walls",      "wall_filter", "threshold",
                                       "clustering", "window_rect", "labeling"};

}  // namespace

bool ParseStageVariants(const std::string& spec, core::Variant base, core::StageVariants* stages,
                        std::string* error) {
  *stages = core::StageVariants::Of(base);
  core::Variant* detection[] = {&stages->walls, &stages->wall_filter, &stages->threshold,
                                &stages->clustering, &stages->window_rect};
  std::vector<std::string> seen;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, comma - start);
    start = comma + 1;
    const std::size_t eq = item.find('=');
    const std::string stage = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    int index = -1;
    for (int k = 0; k < 6; ++k)
      if (stage == kStageNames[k]) index = k;
    if (eq == std::string::npos || index < 0) {
      *error = "'" + item +
               "': expected STAGE=VARIANT with STAGE one of walls, wall_filter, threshold, "
               "clustering, window_rect, labeling";
      return false;
    }
    if (std::find(seen.begin(), seen.end(), stage) != seen.end()) {
      *error = "'" + item + "': stage " + stage + " is given twice";
      return false;
    }
    seen.push_back(stage);
    if (index == 5) {
      if (value == "paper") {
        stages->labeling = core::Labeler::kPaper;
      } else if (value == "paper-fitted") {
        stages->labeling = core::Labeler::kPaperFitted;
      } else if (value == "robust") {
        stages->labeling = core::Labeler::kRobust;
      } else {
        *error = "'" + item + "': labeling must be paper, paper-fitted or robust";
        return false;
      }
      continue;
    }
    const auto variant = ParseVariant(value);
    if (!variant) {
      *error = "'" + item + "': " + stage + " must be paper, paper-literal or robust";
      return false;
    }
    *detection[index] = *variant;
  }
  return true;
}

std::string ToString(const core::StageVariants& stages) {
  const core::Variant detection[] = {stages.walls, stages.wall_filter, stages.threshold,
                                     stages.clustering, stages.window_rect};
  std::string text;
  for (int k = 0; k < 5; ++k)
    text += std::string(kStageNames[k]) + "=" + ToString(detection[k]) + ",";
  return text + "labeling=" + ToString(stages.labeling);
}

std::string VariantLabel(core::Variant variant, const std::optional<core::StageVariants>& stages) {
  return stages ? "stages:" + ToString(*stages) : ToString(variant);
}

bool ParseVariantLabel(const std::string& label, core::Variant* variant,
                       std::optional<core::StageVariants>* stages) {
  const std::string prefix = "stages:";
  if (label.rfind(prefix, 0) == 0) {
    core::StageVariants parsed;
    std::string error;
    if (!ParseStageVariants(label.substr(prefix.size()), core::Variant::kRobust, &parsed, &error))
      return false;
    *variant = core::Variant::kRobust;
    *stages = parsed;
    return true;
  }
  const auto parsed = ParseVariant(label);
  if (!parsed) return false;
  *variant = *parsed;
  stages->reset();
  return true;
}

namespace {

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

bool ReadVec3(const json& j, Eigen::Vector3d* v) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) return false;
    (*v)[i] = j[i].get<double>();
  }
  return true;
}

}  // namespace

json PipelineResultToJson(const core::PipelineResult& result) {
  json j;
  j["ok"] = result.ok;
  j["failed_stage"] = result.failed_stage;
  j["failure"] = result.failure;
  j["input_points"] = result.input_points;
  j["wall_points"] = result.wall_points;
  j["candidate_points"] = result.candidate_points;
  if (!result.wall_threshold_c.empty()) j["wall_threshold_c"] = result.wall_threshold_c;
  j["detection_season"] = ToString(result.season);
  json walls = json::array();
  for (const core::WallLine& w : result.walls.walls) {
    walls.push_back({{"normal", {w.normal.x(), w.normal.y()}},
                     {"offset", w.offset},
                     {"support", w.support},
                     {"inferred", w.inferred}});
  }
  j["walls"] = {{"ok", result.walls.ok},
                {"confidence", result.walls.confidence},
                {"iterations", result.walls.iterations},
                {"failure", result.walls.failure},
                {"note", result.walls.note},
                {"lines", walls}};
  json windows = json::array();
  for (const core::DetectedWindow& w : result.windows) {
    json corners = json::array();
    for (const Eigen::Vector3d& c : w.corners_data) corners.push_back(Vec(c));
    json posterior = json::object(), energy = json::object();
    for (int i = 0; i < core::kNumLabels; ++i) {
      const char* name = core::ToString(static_cast<core::WindowLabel>(i));
      posterior[name] = w.posterior[i];
      energy[name] = std::isfinite(w.energy[i]) ? json(w.energy[i]) : json(nullptr);
    }
    windows.push_back({{"wall", w.wall},
                       {"corners", corners},
                       {"cluster_points", w.cluster_points},
                       {"sample_points", w.sample_points.size()},
                       {"label", core::ToString(w.label)},
                       {"posterior", posterior},
                       {"energy", energy},
                       {"p_error", w.p_error},
                       {"labeled", w.labeled}});
  }
  j["windows"] = windows;
  const core::CloudQuality& q = result.quality;
  j["quality"] = {{"cloud",
                   {{"checked", q.checked},
                    {"points", q.points},
                    {"robust_extent", {q.robust_extent[0], q.robust_extent[1], q.robust_extent[2]}},
                    {"units", q.units},
                    {"range_outliers", q.range_outliers},
                    {"outlier_distance_m", q.outlier_distance}}},
                  {"warnings", q.warnings}};
  json timings = json::array();
  for (const core::StageTiming& t : result.timings) {
    timings.push_back({{"stage", t.stage}, {"seconds", t.seconds}});
  }
  j["timings"] = timings;
  return j;
}

bool PipelineResultFromJson(const json& j, core::PipelineResult* result, std::string* error) {
  try {
    core::PipelineResult r;
    r.ok = j.at("ok").get<bool>();
    r.failed_stage = j.at("failed_stage").get<std::string>();
    r.failure = j.at("failure").get<std::string>();
    r.input_points = j.at("input_points").get<std::size_t>();
    r.wall_points = j.at("wall_points").get<std::size_t>();
    r.candidate_points = j.at("candidate_points").get<std::size_t>();
    // Absent when the threshold stage did not run (and in older result files).
    r.wall_threshold_c = j.value("wall_threshold_c", std::vector<double>());
    if (const auto season = ParseSeason(j.value("detection_season", std::string("heating"))))
      r.season = *season;
    const json& walls = j.at("walls");
    r.walls.ok = walls.at("ok").get<bool>();
    r.walls.confidence = walls.at("confidence").get<double>();
    r.walls.iterations = walls.at("iterations").get<int>();
    r.walls.failure = walls.at("failure").get<std::string>();
    r.walls.note = walls.value("note", std::string());  // absent in older result files
    const json& lines = walls.at("lines");
    if (!lines.is_array() || lines.size() != 4) {
      *error = "walls.lines must hold 4 lines";
      return false;
    }
    for (int i = 0; i < 4; ++i) {
      const json& n = lines[i].at("normal");
      r.walls.walls[i].normal = Eigen::Vector2d(n.at(0).get<double>(), n.at(1).get<double>());
      r.walls.walls[i].offset = lines[i].at("offset").get<double>();
      r.walls.walls[i].support = lines[i].at("support").get<std::size_t>();
      r.walls.walls[i].inferred = lines[i].value("inferred", false);
    }
    for (const json& w : j.at("windows")) {
      core::DetectedWindow window;
      window.wall = w.at("wall").get<int>();
      const json& corners = w.at("corners");
      if (!corners.is_array() || corners.size() != 4) {
        *error = "a window must have 4 corners";
        return false;
      }
      for (int i = 0; i < 4; ++i) {
        if (!ReadVec3(corners[i], &window.corners_data[i])) {
          *error = "a window corner must be 3 numbers";
          return false;
        }
      }
      window.cluster_points = w.at("cluster_points").get<std::size_t>();
      const auto label = ParseWindowLabel(w.at("label").get<std::string>());
      if (!label) {
        *error = "unknown window label '" + w.at("label").get<std::string>() +
                 "' (allowed: closed, open, damaged)";
        return false;
      }
      window.label = *label;
      for (int i = 0; i < core::kNumLabels; ++i) {
        const char* name = core::ToString(static_cast<core::WindowLabel>(i));
        window.posterior[i] = w.at("posterior").at(name).get<double>();
        const json& e = w.at("energy").at(name);
        window.energy[i] = e.is_null() ? INFINITY : e.get<double>();
      }
      window.p_error = w.at("p_error").get<double>();
      // A window labeling had no evidence for (DetectedWindow::labeled);
      // scoring keeps it out of the predictions.
      if (!w.contains("labeled") || !w.at("labeled").is_boolean()) {
        *error = "windows[" + std::to_string(r.windows.size()) +
                 "].labeled: missing or not true/false (`thermo run` and `thermo suite` write "
                 "it; rerun to get it)";
        return false;
      }
      window.labeled = w.at("labeled").get<bool>();
      r.windows.push_back(std::move(window));
    }
    for (const json& t : j.at("timings")) {
      r.timings.push_back({t.at("stage").get<std::string>(), t.at("seconds").get<double>()});
    }
    *result = std::move(r);
    return true;
  } catch (const json::exception& e) {
    *error = std::string("malformed result: ") + e.what();
    return false;
  }
}

bool WriteSimulatedRoom(const SimulatedRoom& room, const fs::path& dir, bool overwrite,
                        std::string* error) {
  if (!room.mapping.ok) {
    *error = "thermal mapping failed: " + room.mapping.failure;
    return false;
  }
  DatasetManifest manifest;
  manifest.name = room.recording.dataset.name;
  manifest.seed = room.recording.dataset.seed;
  manifest.stations = room.recording.dataset.stations.size();
  for (const auto& station : room.recording.dataset.stations) {
    manifest.scan_points += station.scan.points_scanner.size();
    manifest.thermal_images += station.images.size();
  }
  manifest.mapped_points = room.mapping.cloud.size();
  for (const auto& station : room.recording.truth) manifest.truth_points += station.size();
  const auto write_parts = [&room](const fs::path& staging, std::string* part_error) {
    if (!hw::WriteDataset(room.recording.dataset, staging, true, part_error)) return false;
    std::error_code ec;
    fs::create_directories(staging / "mapped", ec);
    fs::create_directories(staging / "truth", ec);
    if (ec) {
      *part_error = (staging / "truth").string() + ": cannot create folder: " + ec.message();
      return false;
    }
    return hw::WriteMappedCloud(room.mapping.cloud, room.mapping.seen,
                                staging / "mapped" / "cloud.ply", part_error) &&
           WriteGroundTruth(room.truth, staging / "truth" / "ground_truth.json", part_error) &&
           hw::simbackend::WritePointTruth(room.recording.truth, staging / "truth" / "labels.bin",
                                           part_error) &&
           WriteFileAtomic(staging / "mapped" / "quality.json",
                           MappingQualityToJson(room.mapping).dump(2) + "\n", part_error);
  };
  return WriteDatasetAtomically(dir, overwrite, write_parts, std::move(manifest), error);
}

json MappingQualityToJson(const hw::MappingResult& mapping) {
  json dropped = json::array();
  std::map<std::string, std::size_t> counts = {
      {"dead", 0}, {"constant", 0}, {"saturated", 0}, {"disagrees", 0}};
  for (const hw::DroppedFrame& f : mapping.dropped_frames) {
    dropped.push_back(
        {{"station", f.station}, {"image", f.image}, {"reason", f.reason}, {"detail", f.detail}});
    ++counts[f.reason];
  }
  json j = {
      {"checked", mapping.frames_checked}, {"dropped", dropped}, {"warnings", mapping.warnings}};
  for (const auto& [reason, count] : counts) j[reason] = count;
  return j;
}

bool WriteFileAtomic(const fs::path& file, const std::string& text, std::string* error) {
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  const fs::path tmp = TemporaryPath(file);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      *error = tmp.string() + ": cannot write";
      out.close();
      fs::remove(tmp, ec);
      return false;
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    *error = file.string() + ": cannot rename into place: " + ec.message();
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

namespace {

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string Duration(double seconds) {
  const int s = static_cast<int>(std::lround(seconds));
  std::ostringstream out;
  if (s >= 60) out << s / 60 << "m";
  out << std::setw(s >= 60 ? 2 : 1) << std::setfill('0') << s % 60 << "s";
  return out.str();
}

// Progress reporting: a bar redrawn in place on a terminal, one line per room otherwise.
class Progress {
 public:
  Progress(std::size_t total, bool enabled)
      : total_(total),
        tty_(enabled && ::isatty(STDERR_FILENO)),
        start_(std::chrono::steady_clock::now()) {}

  void RoomDone(const std::string& room, bool failed, const std::string& why, bool cached) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (failed) ++failures_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done_ ? elapsed / done_ * (total_ - done_) : 0.0;
    if (tty_) {
      const int width = 30;
      const int filled = static_cast<int>(width * done_ / std::max<std::size_t>(total_, 1));
      std::fprintf(stderr, "\r[%s%s] %zu/%zu rooms  ETA %s  failures %zu   ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   done_, total_, Duration(eta).c_str(), failures_);
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s%s%s\n", done_, total_, room.c_str(),
                   cached ? " (kept from an earlier run)" : "",
                   failed ? (": FAILED " + why).c_str() : "");
    }
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
  std::size_t total_, done_ = 0, failures_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
};

std::string SummaryMarkdown(const json& summary, const std::vector<RoomScore>& scores) {
  std::ostringstream md;
  md << "# Suite `" << summary.value("suite", "") << "` — variant `" << summary.value("variant", "")
     << "` — " << RoleHeadline(summary.value("role", "")) << "\n\n";
  md << "```\n" << SummaryText(summary) << "```\n\n";
  md << BreakdownMarkdown(summary);
  md << "## Rooms\n\n";
  md << "| room | walls ok | offset err (m) | angle err (°) | true win | detected | matched | "
        "mean IoU | labels right | failure |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RoomScore& s : scores) {
    int right = 0;
    for (int i = 0; i < 3; ++i) right += s.confusion[i][i];
    md << "| " << s.room << " | " << (s.walls_success ? "yes" : "no") << " | "
       << Fixed(s.wall_offset_error_m, 3) << " | " << Fixed(s.wall_angle_error_deg, 2) << " | "
       << s.true_windows << " | " << s.detected_windows << " | " << s.matched_windows << " | "
       << (s.matched_windows ? Fixed(s.sum_iou / s.matched_windows, 2) : "–") << " | " << right
       << "/" << s.matched_windows << " | "
       << (s.failed_stage.empty() ? "" : s.failed_stage + ": " + s.failure) << " |\n";
  }
  return md.str();
}

// WindowStatisticsByState (per-state medians) is in window_stats.cpp.

}  // namespace

std::string RoleHeadline(const std::string& role) {
  if (role == "train") return "role: train — fitting (in-sample numbers)";
  if (role == "dev") return "role: dev — selection and thresholds";
  if (role == "test") return "role: test — reporting only";
  if (role == "shifted") return "role: shifted — reporting only (generalization)";
  if (role == "other") return "role: other — runs and timing, no choices";
  return "role: unknown";
}

std::string SummaryText(const json& summary) {
  std::ostringstream out;
  auto has = [](const json& j, const char* a, const char* b) {
    return j.contains(a) && j[a].contains(b) && j[a][b].is_number();
  };
  auto num = [&](const json& j, const char* a, const char* b, int digits) {
    return has(j, a, b) ? Fixed(j[a][b].get<double>(), digits) : std::string("n/a");
  };
  // A proportion with its 95 % Wilson interval: "0.953 [0.921, 0.973]".
  auto rate = [&](const json& j, const char* a, const char* b) {
    return num(j, a, b, 3) + CiText(j.contains(a) ? j[a] : json(), std::string(b) + "_ci95");
  };
  out << "suite " << summary.value("suite", "?") << " · " << summary.value("rooms", 0)
      << " rooms · variant " << summary.value("variant", "?") << " · "
      << RoleHeadline(summary.value("role", "")) << "\n";
  out << "  walls    success_rate " << rate(summary, "walls", "success_rate")
      << "  mean_offset_error_m " << num(summary, "walls", "mean_offset_error_m", 4)
      << "  mean_angle_error_deg " << num(summary, "walls", "mean_angle_error_deg", 3) << "\n";
  if (summary.contains("walls") && summary["walls"].value("inferred_walls", 0) > 0) {
    out << "           inferred (unseen) walls " << summary["walls"].value("inferred_walls", 0)
        << "  their mean_offset_error_m "
        << num(summary, "walls", "mean_inferred_offset_error_m", 3) << "\n";
  }
  out << "  windows  precision " << rate(summary, "windows", "precision") << "  recall "
      << rate(summary, "windows", "recall") << "  f1 " << num(summary, "windows", "f1", 3)
      << "  mean_iou " << num(summary, "windows", "mean_iou", 3);
  if (has(summary, "windows", "recall_observable")) {
    out << "  recall_observable " << num(summary, "windows", "recall_observable", 3) << " ("
        << summary["windows"].value("matched_observable", 0) << " of "
        << summary["windows"].value("observable", 0) << " seen)";
  }
  out << "\n";
  out << "  labels   accuracy " << rate(summary, "labels", "accuracy") << "  log_loss "
      << num(summary, "labels", "log_loss", 3) << "  ece " << num(summary, "labels", "ece", 3)
      << "\n";
  if (summary.contains("labels") && summary["labels"].contains("confusion")) {
    out << "           confusion (true → predicted closed/open/damaged):\n";
    const json& confusion = summary["labels"]["confusion"];
    for (const char* truth : {"closed", "open", "damaged"}) {  // the matrix's order, not the keys'
      if (!confusion.contains(truth)) continue;
      out << "             " << std::setw(8) << std::left << truth << std::right;
      for (const char* p : {"closed", "open", "damaged"})
        out << std::setw(5) << confusion[truth].value(p, 0);
      out << "\n";
    }
  }
  out << "  mapping  median_abs_error_k " << num(summary, "mapping", "median_abs_error_k", 3);
  if (has(summary, "mapping", "window_median_abs_error_k")) {
    out << "  on windows (edges included) "
        << num(summary, "mapping", "window_median_abs_error_k", 3);
  }
  out << "\n";
  if (summary.contains("window_statistics")) {
    out << "  true windows (median variance K² / roughness K of mapped temperatures):\n";
    for (const auto& [state, w] : summary["window_statistics"].items()) {
      if (w.value("windows", 0) == 0) continue;
      out << "             " << std::setw(8) << std::left << state << std::right << std::setw(4)
          << w.value("windows", 0) << "  " << Fixed(w.value("median_variance_k2", 0.0), 3) << " / "
          << Fixed(w.value("median_roughness_k", 0.0), 3) << "\n";
    }
  }
  out << "  runtime  total " << num(summary, "runtime_s", "total", 1) << " s\n";
  return out.str();
}

std::optional<core::Season> ParseSeason(const std::string& name) {
  if (name == "auto") return core::Season::kAuto;
  if (name == "heating") return core::Season::kHeating;
  if (name == "cooling") return core::Season::kCooling;
  return std::nullopt;
}

const char* ToString(core::Season season) {
  switch (season) {
    case core::Season::kHeating:
      return "heating";
    case core::Season::kCooling:
      return "cooling";
    case core::Season::kAuto:
      break;
  }
  return "auto";
}

std::shared_ptr<const core::LogStatModel> SuiteLabelModel(const SuiteOptions& options) {
  if (options.label_model) return options.label_model;
  static const std::shared_ptr<const core::LogStatModel> fallback =
      std::make_shared<const core::LogStatModel>(DefaultLabelModel());
  return fallback;
}

std::string PipelineIdentity(core::Variant variant,
                             const std::optional<core::StageVariants>& stages, core::Season season,
                             const core::LogStatModel& label_model) {
  return "record " + std::to_string(kRoomRecordVersion) + " variant " +
         VariantLabel(variant, stages) + " season " + ToString(season) + " label_model " +
         LabelModelDigest(label_model);
}

std::string RoomInputHash(const sim::RoomSpec& spec, const SuiteOptions& options) {
  return HashHex(
      ScenarioToYaml(spec) + "\n# " +
      PipelineIdentity(options.variant, options.stages, options.season, *SuiteLabelModel(options)) +
      "\n");
}

CachedRoom SimulateOrReuse(const sim::RoomSpec& spec, const fs::path& cache, bool* from_cache) {
  CachedRoom room;
  *from_cache = false;
  const std::string key = cache.empty() ? std::string() : SimCacheKey(spec);
  const fs::path entry = cache.empty() ? fs::path() : SimCacheEntry(cache, spec, key);
  if (!cache.empty()) {
    std::string why;
    if (ReadCachedRoom(entry, key, &room, &why)) {
      *from_cache = true;
      return room;
    }
    if (!why.empty()) {
      std::fprintf(stderr, "simulating %s again: %s\n", spec.name.c_str(), why.c_str());
    }
    room = CachedRoom();
  }
  SimulatedRoom simulated = SimulateRoom(spec);
  room.mapping_truth = MappingTruthOf(simulated);
  room.truth = std::move(simulated.truth);
  room.cloud = std::move(simulated.mapping.cloud);
  room.seen = std::move(simulated.mapping.seen);
  if (!cache.empty() && simulated.mapping.ok) {
    std::string error;
    if (!WriteCachedRoom(entry, key, room, &error)) {
      std::fprintf(stderr, "warning: %s: not cached: %s\n", spec.name.c_str(), error.c_str());
    }
  }
  return room;
}

namespace {

// A room record an earlier run left in out/rooms that still belongs to this
// room: complete, same record version, variant and input hash. Fills *score
// and *stats when it does; otherwise *why says why it is recomputed (empty
// when there is no record at all).
bool KeptRecord(const fs::path& file, const std::string& variant, const std::string& input_hash,
                RoomScore* score, std::vector<WindowStats>* stats, std::string* why) {
  why->clear();
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  json record;
  {
    std::ifstream in(file);
    try {
      in >> record;
    } catch (const json::exception&) {
      *why = "its record is not valid JSON";
      return false;
    }
  }
  if (!record.is_object() || record.value("record_version", 0) != kRoomRecordVersion) {
    *why = "its record has another layout version";
    return false;
  }
  if (record.value("variant", "") != variant) {
    *why = "its record is of variant " + record.value("variant", "?");
    return false;
  }
  if (record.value("input_hash", "") != input_hash) {
    *why = "its scenario or options changed";
    return false;
  }
  std::string error;
  if (!RoomScoreFromRecord(record, score, &error) ||
      !WindowStatsFromJson(record.value("window_stats", json::array()), stats, &error)) {
    *why = "its record is incomplete (" + error + ")";
    return false;
  }
  return true;
}

// The shell command line that reproduces room `name` of a suite written to
// `out` alone, from its effective scenario file: thermo simulate into
// out/datasets/NAME, thermo run into out/runs/NAME with `run_flags` (the
// suite's variant or stages, season, model and the room's pipeline seed),
// thermo score.
std::string RerunCommand(const fs::path& scenario, const fs::path& out, const std::string& name,
                         const std::string& run_flags) {
  const std::string dataset = (out / "datasets" / name).string();
  const std::string run = (out / "runs" / name).string();
  return "thermo simulate " + scenario.string() + " --out " + dataset + " && thermo run " +
         dataset + " --out " + run + run_flags + " && thermo score " + dataset + " " + run;
}

// What RunSuite gives every room: the output folder, the options, and how
// the room records name the pipeline.
struct SuiteRoomContext {
  fs::path out;
  const SuiteOptions* options = nullptr;
  std::string variant;    // VariantLabel of the options
  std::string run_flags;  // `thermo run` flags of the rerun command, the seed aside
  std::shared_ptr<const core::LogStatModel> label_model;
  json model_record;  // LabelModelRecord of label_model
};

// Simulates, runs and scores one room of a suite into *score (runtime_s
// from room_start), then writes its effective scenario (suite overrides
// applied; out/scenarios/NAME.yaml, which the rerun command simulates) and,
// last, its record (out/rooms/NAME.json): a record on disk means the room is
// complete. *stats gets the room's true-window statistics; *error names a
// file that could not be written (then no record is written). Throws what
// the simulation throws, with *score as far as it got. *from_cache: whether
// the simulation was read from options.sim_cache.
void RunSuiteRoom(const SuiteRoomContext& context, const sim::RoomSpec& spec,
                  const std::string& input_hash, std::chrono::steady_clock::time_point room_start,
                  RoomScore* score, std::vector<WindowStats>* stats, bool* from_cache,
                  std::string* error) {
  const fs::path& out = context.out;
  const SuiteOptions& options = *context.options;
  // The effective scenario (suite overrides applied) reruns this room alone;
  // written first, so that a room whose simulation throws has it too
  // (`thermo summarize` reads it for the room's features).
  const fs::path scenario = out / "scenarios" / (spec.name + ".yaml");
  std::string write_error;
  if (!WriteFileAtomic(scenario, ScenarioToYaml(spec), &write_error)) {
    *error = write_error;
  }
  const CachedRoom simulated = SimulateOrReuse(spec, options.sim_cache, from_cache);
  core::PipelineOptions pipeline;
  pipeline.variant = options.variant;
  pipeline.stages = options.stages;
  pipeline.season = options.season;
  pipeline.seed = static_cast<unsigned>(spec.seed);
  pipeline.label_model = context.label_model;
  const core::PipelineResult result = RunPipeline(simulated.cloud, pipeline);
  const MappingTruth& mapping_truth = simulated.mapping_truth;
  *score = ScoreRoom(spec.name, result, simulated.truth, mapping_truth);
  score->runtime_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - room_start).count();
  json room_json = RoomScoreToJson(*score);
  room_json["record_version"] = kRoomRecordVersion;
  room_json["input_hash"] = input_hash;
  room_json["sums"] = RoomScoreSums(*score);
  room_json["scenario"] = scenario.string();
  room_json["rerun"] = RerunCommand(scenario, out, spec.name,
                                    context.run_flags + " --seed " + std::to_string(pipeline.seed));
  room_json["variant"] = context.variant;
  room_json["season"] = scenarios::ToString(options.season);
  room_json["label_model"] = context.model_record;
  room_json["result"] = PipelineResultToJson(result);
  *stats = ComputeWindowStats(simulated.cloud, simulated.truth, {}, mapping_truth);
  room_json["window_stats"] = WindowStatsToJson(*stats);
  // Written last: a room record on disk means the room is complete.
  if (error->empty() && !WriteFileAtomic(out / "rooms" / (spec.name + ".json"),
                                         room_json.dump(2) + "\n", &write_error)) {
    *error = write_error;
  }
}

// Takes the lock of `shard` (unset: 0/1) in out/shards; false with *error,
// *busy when another run holds it (then *error says which run, where and who).
bool LockShard(const fs::path& out, const std::optional<ShardSpec>& shard,
               const std::string& suite_name, FileLock* lock, bool* busy, std::string* error) {
  const ShardSpec spec = shard.value_or(ShardSpec{});
  const fs::path lock_file = out / "shards" / (ShardStem(spec) + ".lock");
  if (lock->Acquire(lock_file, busy, error)) return true;
  if (*busy) {
    *error = (shard ? "shard " + ToString(spec) : std::string("an unsharded run")) + " of suite '" +
             suite_name + "' is already running into " + out.string() + ": " + *error +
             "; wait for it to end, or give another --out";
  }
  return false;
}

// Writes text to file atomically unless the file holds these bytes already:
// with many shards of a large suite, each reads suite.json instead of
// writing it again.
bool WriteFileIfChanged(const fs::path& file, const std::string& text, std::string* error) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream current;
  if (in) current << in.rdbuf();
  return current.str() == text || WriteFileAtomic(file, text, error);
}

// out/suite.json (thermo-suite-rooms/1): the suite, its options as records
// name them, and every room's name, input hash and cost, in suite order. The
// same bytes from every shard of this suite and these options; the shard
// manifests name it by its digest.
json SuiteRoomList(const SuiteSpec& suite, const fs::path& suite_file, const std::string& variant,
                   const json& model_record, const std::vector<std::string>& names,
                   const std::vector<std::string>& hashes,
                   const std::vector<std::uint64_t>& costs) {
  json room_list = json::array();
  for (std::size_t i = 0; i < names.size(); ++i)
    room_list.push_back({{"room", names[i]}, {"input_hash", hashes[i]}, {"cost", costs[i]}});
  return {{"schema", "thermo-suite-rooms/1"},
          {"suite", suite.name},
          {"suite_file", suite_file.string()},
          {"role", ToString(suite.role)},
          {"variant", variant},
          {"label_model", model_record},
          {"software", hw::SoftwareVersion()},
          {"rooms", room_list}};
}

// Of the rooms `mine` (indices into rooms), those to compute: all with
// `force`, else those without a kept record (KeptRecord); a kept room's
// score and statistics go to (*scores)[i], (*stats)[i] and its name to *kept
// (listed on stderr, as is why any other record is recomputed).
std::vector<std::size_t> RoomsToCompute(const std::vector<SuiteRoom>& rooms,
                                        const std::vector<std::size_t>& mine, const fs::path& out,
                                        bool force, const std::string& variant,
                                        const std::vector<std::string>& hashes,
                                        std::vector<RoomScore>* scores,
                                        std::vector<std::vector<WindowStats>>* stats,
                                        std::vector<std::string>* kept) {
  std::vector<std::size_t> todo;
  for (const std::size_t i : mine) {
    const sim::RoomSpec& spec = rooms[i].spec;
    std::string why;
    const fs::path scenario = out / "scenarios" / (spec.name + ".yaml");
    std::error_code ec;
    if (!force && fs::exists(scenario, ec) &&
        KeptRecord(out / "rooms" / (spec.name + ".json"), variant, hashes[i], &(*scores)[i],
                   &(*stats)[i], &why)) {
      kept->push_back(spec.name);
      continue;
    }
    if (!why.empty()) {
      std::fprintf(stderr, "recomputing %s: %s\n", spec.name.c_str(), why.c_str());
    }
    todo.push_back(i);
  }
  if (!kept->empty()) {
    std::string kept_names;
    for (const std::string& name : *kept) kept_names += (kept_names.empty() ? "" : ", ") + name;
    std::fprintf(stderr,
                 "kept %zu of %zu rooms already scored in %s (pass --force to recompute): %s\n",
                 kept->size(), mine.size(), (out / "rooms").string().c_str(), kept_names.c_str());
  }
  return todo;
}

// The suite file's rooms, expanded (generated ones written to
// out/generated), with options.seed applied; false with *error (the input's
// fault) when the suite cannot be read or has no rooms.
bool LoadSuiteRooms(const fs::path& suite_file, const fs::path& out, const SuiteOptions& options,
                    SuiteSpec* suite, std::vector<SuiteRoom>* rooms, std::string* error) {
  if (!LoadSuite(suite_file, suite, error)) return false;
  if (!ExpandSuite(*suite, out / "generated", rooms, error)) return false;
  if (rooms->empty()) {
    *error = suite_file.string() + ": the suite has no rooms (add `rooms:` or `generate:`)";
    return false;
  }
  for (SuiteRoom& room : *rooms) {
    if (options.seed) room.spec.seed = *options.seed;
  }
  return true;
}

// The `thermo run` options that give every room the suite's pipeline (the
// seed is each room's own).
std::string SuiteRunFlags(const SuiteOptions& options, const std::string& variant,
                          const std::string& model_name) {
  return (options.stages ? " --stage " + scenarios::ToString(*options.stages)
                         : " --variant " + variant) +
         (options.season == core::Season::kAuto
              ? ""
              : std::string(" --season ") + scenarios::ToString(options.season)) +
         (model_name == "default" ? "" : " --model " + model_name);
}

// Per room of a suite, in suite order: its input hash, its cost (the rays
// it casts, all stations together) and its name.
struct SuiteRoomKeys {
  std::vector<std::string> hashes;
  std::vector<std::uint64_t> costs;
  std::vector<std::string> names;
};

SuiteRoomKeys KeysOf(const std::vector<SuiteRoom>& rooms, const SuiteOptions& options) {
  SuiteRoomKeys keys;
  keys.hashes.resize(rooms.size());
  keys.costs.resize(rooms.size());
  keys.names.resize(rooms.size());
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    keys.hashes[i] = RoomInputHash(rooms[i].spec, options);
    const MemoryEstimate estimate = EstimateRoomMemory(rooms[i].spec);
    keys.costs[i] = estimate.rays_per_station * estimate.stations;
    keys.names[i] = rooms[i].spec.name;
  }
  return keys;
}

// The manifest of a shard that is running: the suite, its digest (of
// suite_text, out/suite.json), the shard and no rooms yet.
json RunningManifest(const SuiteSpec& suite, const std::string& variant,
                     const std::string& suite_text, const ShardSpec& shard) {
  return {{"schema", "thermo-suite-shard/1"},
          {"suite", suite.name},
          {"variant", variant},
          {"suite_digest", HashHex(suite_text)},
          {"shard", ToString(shard)},
          {"index", shard.index},
          {"count", shard.count},
          {"status", "running"},
          {"host", TemporaryTag()},
          {"rooms", json::array()},
          {"failed", json::array()}};
}

// Whether every room of `todo` fits the memory budget (options.max_memory_bytes,
// 0: DefaultMemoryBudget); false with *error naming the first that does not.
bool CheckRoomsMemory(const SuiteSpec& suite, const std::vector<SuiteRoom>& rooms,
                      const std::vector<std::size_t>& todo, const SuiteOptions& options,
                      std::string* error) {
  const std::uint64_t budget =
      options.max_memory_bytes ? options.max_memory_bytes : DefaultMemoryBudget();
  for (const std::size_t i : todo) {
    const SuiteRoom& room = rooms[i];
    if (!CheckRoomMemory(room.spec, budget, options.max_memory_from,
                         "suite '" + suite.name + "', room '" + room.spec.name + "' (" +
                             room.scenario_file.string() + ")",
                         error)) {
      return false;
    }
  }
  return true;
}

// Computes the rooms `todo` (RunSuiteRoom, one room per chunk, taken in
// suite order by options.threads threads) into (*scores)[i], (*stats)[i] and
// (*errors)[i]; a room whose simulation throws gets failed_stage
// "simulation". Reports progress and the sim-cache reads on stderr.
void ComputeRooms(const SuiteRoomContext& context, const std::vector<SuiteRoom>& rooms,
                  const std::vector<std::size_t>& todo, const std::vector<std::string>& hashes,
                  std::vector<RoomScore>* scores, std::vector<std::vector<WindowStats>>* stats,
                  std::vector<std::string>* errors) {
  const SuiteOptions& options = *context.options;
  Progress progress(todo.size(), options.progress);
  std::atomic<std::size_t> cache_reads{0};
  auto work = [&](std::size_t first, std::size_t last) {
    for (std::size_t k = first; k < last; ++k) {
      const std::size_t i = todo[k];
      const sim::RoomSpec& spec = rooms[i].spec;
      const auto room_start = std::chrono::steady_clock::now();
      RoomScore score;
      bool from_cache = false;
      try {
        RunSuiteRoom(context, spec, hashes[i], room_start, &score, &(*stats)[i], &from_cache,
                     &(*errors)[i]);
        if (from_cache) ++cache_reads;
      } catch (const std::exception& e) {
        score.room = spec.name;
        score.failed_stage = "simulation";
        score.failure = e.what();
      }
      progress.RoomDone(spec.name, !score.failed_stage.empty(),
                        score.failed_stage + ": " + score.failure, false);
      (*scores)[i] = std::move(score);
    }
  };
  base::ParallelFor(todo.size(), 1, static_cast<int>(options.threads), work);
  if (!options.sim_cache.empty()) {
    std::fprintf(stderr, "sim-cache %s: %zu of %zu computed rooms read, the others simulated\n",
                 options.sim_cache.string().c_str(), cache_reads.load(), todo.size());
  }
}

// The indices of the rooms that `assignment` gives to shard `index`, in
// suite order; their names are appended to (*manifest)["rooms"].
std::vector<std::size_t> ShardRooms(const std::vector<int>& assignment, int index,
                                    const std::vector<std::string>& names, json* manifest) {
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < assignment.size(); ++i) {
    if (assignment[i] != index) continue;
    mine.push_back(i);
    (*manifest)["rooms"].push_back(names[i]);
  }
  return mine;
}

// False with *error the first of the rooms' errors when one has any.
bool NoRoomError(const std::vector<std::string>& errors, std::string* error) {
  for (const std::string& e : errors) {
    if (!e.empty()) {
      *error = e;
      return false;
    }
  }
  return true;
}

// What the summary of a whole run is computed from: the suite, its options
// as records name them, and every room's spec, score and statistics.
SuiteSummaryInput RunSummaryInput(const SuiteSpec& suite, const fs::path& suite_file,
                                  const std::string& variant, const json& model_record,
                                  const std::vector<SuiteRoom>& rooms,
                                  std::vector<RoomScore> scores,
                                  std::vector<std::vector<WindowStats>> window_stats,
                                  double total_runtime_s) {
  SuiteSummaryInput input;
  input.suite = suite.name;
  input.suite_file = suite_file.string();
  input.role = ToString(suite.role);
  input.variant = variant;
  input.software = hw::SoftwareVersion();
  input.label_model = model_record;
  input.scores = std::move(scores);
  input.window_stats = std::move(window_stats);
  for (const SuiteRoom& room : rooms) input.specs.push_back(room.spec);
  input.total_runtime_s = total_runtime_s;
  return input;
}

// The shard's manifest, complete: which of its rooms `mine` have no record
// and why, the rooms kept from an earlier run and the runtime.
void CompleteManifest(const std::vector<std::size_t>& mine, const std::vector<RoomScore>& scores,
                      const std::vector<std::string>& names, const std::vector<std::string>& kept,
                      double runtime_s, json* manifest) {
  for (const std::size_t i : mine) {
    if (scores[i].failed_stage == "simulation" && scores[i].room == names[i]) {
      (*manifest)["failed"].push_back(
          {{"room", names[i]}, {"stage", "simulation"}, {"failure", scores[i].failure}});
    }
  }
  (*manifest)["status"] = "complete";
  (*manifest)["kept"] = kept;
  (*manifest)["runtime_s"] = runtime_s;
}

}  // namespace

bool WriteSuiteSummary(const SuiteSummaryInput& input, const fs::path& out, const json& extra,
                       json* summary, std::string* error) {
  *summary = Summarize(input.suite, input.variant, input.scores, input.total_runtime_s);
  (*summary)["role"] = input.role;
  (*summary)["software"] = input.software;
  (*summary)["window_statistics"] = WindowStatisticsByState(input.window_stats);
  (*summary)["by_room_feature"] = BreakdownByRoomFeature(input.specs, input.scores);
  (*summary)["suite_file"] = input.suite_file;
  (*summary)["label_model"] = input.label_model;
  for (const auto& [key, value] : extra.items()) (*summary)[key] = value;
  if (!WriteReliabilityDiagram((*summary)["labels"]["reliability"],
                               (*summary)["labels"]["ece"].get<double>(),
                               out / "plots" / "reliability.png", error))
    return false;
  std::string markdown = SummaryMarkdown(*summary, input.scores);
  if (extra.contains("missing_rooms")) {
    markdown += "\n**Partial summary**: " + std::to_string(extra["missing_rooms"].size()) +
                " room(s) of the suite have no record and are not counted:";
    for (const json& name : extra["missing_rooms"]) markdown += " " + name.get<std::string>();
    markdown += "\n";
  }
  return WriteFileAtomic(out / "summary.json", summary->dump(2) + "\n", error) &&
         WriteFileAtomic(out / "summary.md", markdown, error);
}

bool RunSuite(const fs::path& suite_file, const fs::path& out, const SuiteOptions& options,
              json* summary, std::string* error, bool* bad_input) {
  const auto start = std::chrono::steady_clock::now();
  if (bad_input) *bad_input = true;
  SuiteSpec suite;
  std::vector<SuiteRoom> rooms;
  if (!LoadSuiteRooms(suite_file, out, options, &suite, &rooms, error)) return false;
  const ShardSpec shard = options.shard.value_or(ShardSpec{});
  // One run per shard and output folder: a second one would race the first
  // over the same rooms. Other shards of the suite run beside it.
  FileLock lock;
  bool busy = false;
  if (!LockShard(out, options.shard, suite.name, &lock, &busy, error)) {
    if (!busy && bad_input) *bad_input = false;
    return false;
  }
  // From here on every failure is a room's or a file's, not the input's.
  if (bad_input) *bad_input = false;

  const std::string variant = VariantLabel(options.variant, options.stages);
  const std::shared_ptr<const core::LogStatModel> label_model = SuiteLabelModel(options);
  const std::string model_name = options.label_model ? options.label_model_file : "default";
  const json model_record = LabelModelRecord(*label_model, model_name);
  const SuiteRoomContext context{out,         &options,
                                 variant,     SuiteRunFlags(options, variant, model_name),
                                 label_model, model_record};
  std::vector<RoomScore> scores(rooms.size());
  std::vector<std::string> errors(rooms.size());
  std::vector<std::vector<WindowStats>> window_stats(rooms.size());
  const SuiteRoomKeys keys = KeysOf(rooms, options);
  const std::vector<int> assignment = AssignShards(keys.costs, keys.names, shard.count);

  const std::string suite_text =
      SuiteRoomList(suite, suite_file, variant, model_record, keys.names, keys.hashes, keys.costs)
          .dump(2) +
      "\n";
  // Temporaries of a killed run; never those of a run still writing here.
  for (const char* sub : {"rooms", "scenarios", "shards", "plots", "generated", ""})
    RemoveStaleTemporaries(out / sub);
  if (!WriteFileIfChanged(out / "suite.json", suite_text, error)) return false;
  const fs::path manifest_file = out / "shards" / (ShardStem(shard) + ".json");
  json manifest = RunningManifest(suite, variant, suite_text, shard);
  const std::vector<std::size_t> mine = ShardRooms(assignment, shard.index, keys.names, &manifest);
  if (!WriteFileAtomic(manifest_file, manifest.dump(2) + "\n", error)) return false;

  // Resume: keep the rooms an earlier run already scored (same inputs).
  std::vector<std::string> kept;
  const std::vector<std::size_t> todo = RoomsToCompute(rooms, mine, out, options.force, variant,
                                                       keys.hashes, &scores, &window_stats, &kept);
  // Every room still to compute must fit the memory budget; checked before
  // any room runs (kept rooms need no memory). A room over it is bad input.
  if (!CheckRoomsMemory(suite, rooms, todo, options, error)) {
    if (bad_input) *bad_input = true;
    return false;
  }
  ComputeRooms(context, rooms, todo, keys.hashes, &scores, &window_stats, &errors);
  if (!NoRoomError(errors, error)) return false;

  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CompleteManifest(mine, scores, keys.names, kept, total, &manifest);
  if (!WriteFileAtomic(manifest_file, manifest.dump(2) + "\n", error)) return false;
  if (options.shard) {
    *summary = manifest;
    return true;
  }

  const SuiteSummaryInput input =
      RunSummaryInput(suite, suite_file, variant, model_record, rooms, std::move(scores),
                      std::move(window_stats), total);
  return WriteSuiteSummary(input, out, json::object(), summary, error);
}

}  // namespace thermo::scenarios
