// Accuracy thresholds: writing them from measured summaries, loading the
// committed file, and checking suite output folders against it with messages
// that say what fell, by how much, in which rooms, and how to rerun one.
#include "thermo/scenarios/thresholds.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "thermo/scenarios/room_record.h"

namespace thermo::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kDigits = 4;               // decimals of the bounds in the file
constexpr std::size_t kRoomsShown = 10;  // rooms listed per failing metric

std::string Fixed(double v, int digits = kDigits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// Rounds a bound outwards (down for min, up for max) to the file's decimals,
// so the written bound is never tighter than the computed one.
double RoundOutwards(double v, Bound bound) {
  const double scale = std::pow(10.0, kDigits);
  return bound == Bound::kMin ? std::floor(v * scale) / scale : std::ceil(v * scale) / scale;
}

// summary["windows"]["recall"] for "windows.recall"; false when absent.
bool MetricValue(const json& summary, const std::string& metric, double* value) {
  const std::size_t dot = metric.find('.');
  if (dot == std::string::npos) return false;
  const std::string group = metric.substr(0, dot), name = metric.substr(dot + 1);
  if (!summary.contains(group) || !summary[group].is_object() || !summary[group].contains(name) ||
      !summary[group][name].is_number()) {
    return false;
  }
  *value = summary[group][name].get<double>();
  return true;
}

const BoundedMetric* FindMetric(const std::string& metric) {
  for (const BoundedMetric& m : BoundedMetrics()) {
    if (metric == m.metric) return &m;
  }
  return nullptr;
}

std::string AllowedMetrics() {
  std::string out;
  for (const BoundedMetric& m : BoundedMetrics())
    out += (out.empty() ? "" : ", ") + std::string(m.metric);
  return out;
}

// How much one room pulls a metric down (0: not at all) and why, in words.
struct Blame {
  double badness = 0.0;
  std::string why;
};

Blame RoomBlame(const std::string& metric, const json& room) {
  const json walls = room.value("walls", json::object());
  const json windows = room.value("windows", json::object());
  const json labels = room.value("labels", json::object());
  const int true_windows = windows.value("true", 0), detected = windows.value("detected", 0),
            matched = windows.value("matched", 0);
  const std::string failed = room.value("failed_stage", "");
  const std::string failure = failed.empty() ? "" : " [failed at " + failed + "]";
  Blame b;
  const std::string group = metric.substr(0, metric.find('.'));
  if (metric == "walls.success_rate") {
    if (!walls.value("success", false)) {
      b.badness = 1.0 + walls.value("offset_error_m", 0.0);
      b.why = walls.value("detected", false)
                  ? "walls off by " + Fixed(walls.value("offset_error_m", 0.0), 3) + " m / " +
                        Fixed(walls.value("angle_error_deg", 0.0), 2) + "°"
                  : "walls not found";
    }
  } else if (metric == "walls.mean_offset_error_m" || metric == "walls.mean_angle_error_deg") {
    const bool offset = metric == "walls.mean_offset_error_m";
    if (walls.value("detected", false)) {
      b.badness = walls.value(offset ? "offset_error_m" : "angle_error_deg", 0.0);
      b.why = (offset ? "offset error " + Fixed(b.badness, 3) + " m"
                      : "angle error " + Fixed(b.badness, 2) + "°");
    }
  } else if (metric == "windows.recall" || metric == "windows.precision" ||
             metric == "windows.f1") {
    const int missed = std::max(0, true_windows - matched);
    const int extra = std::max(0, detected - matched);
    if (metric != "windows.precision" && missed > 0) {
      b.badness += missed;
      b.why =
          "missed " + std::to_string(missed) + " of " + std::to_string(true_windows) + " windows";
    }
    if (metric != "windows.recall" && extra > 0) {
      b.badness += extra;
      b.why += (b.why.empty() ? "" : ", ") + std::to_string(extra) + " false of " +
               std::to_string(detected) + " detections";
    }
  } else if (metric == "windows.mean_iou") {
    if (matched > 0) {
      b.badness = 1.0 - windows.value("mean_iou", 1.0);
      b.why = "mean IoU " + Fixed(windows.value("mean_iou", 0.0), 3);
    }
  } else if (metric == "labels.accuracy" || metric == "labels.log_loss") {
    if (matched > 0) {
      const double accuracy = labels.value("accuracy", 0.0);
      const int wrong = static_cast<int>(std::lround((1.0 - accuracy) * matched));
      b.badness = metric == "labels.accuracy" ? wrong : labels.value("log_loss", 0.0);
      if (b.badness > 0) {
        b.why = std::to_string(wrong) + " of " + std::to_string(matched) +
                " matched windows labelled wrong, log loss " +
                Fixed(labels.value("log_loss", 0.0), 3);
      }
    }
  } else if (group == "mapping") {
    b.badness = room.value("mapping", json::object()).value("median_abs_error_k", 0.0);
    b.why = "median mapping error " + Fixed(b.badness, 3) + " K";
  }
  if (b.badness > 0) b.why += failure;
  return b;
}

}  // namespace

const std::vector<BoundedMetric>& BoundedMetrics() {
  static const std::vector<BoundedMetric> kMetrics = {{"walls.success_rate", Bound::kMin},
                                                      {"walls.mean_offset_error_m", Bound::kMax},
                                                      {"walls.mean_angle_error_deg", Bound::kMax},
                                                      {"windows.precision", Bound::kMin},
                                                      {"windows.recall", Bound::kMin},
                                                      {"windows.f1", Bound::kMin},
                                                      {"windows.mean_iou", Bound::kMin},
                                                      {"labels.accuracy", Bound::kMin},
                                                      {"labels.log_loss", Bound::kMax},
                                                      {"mapping.median_abs_error_k", Bound::kMax}};
  return kMetrics;
}

bool ThresholdsFromSummaries(const std::vector<json>& summaries, const ThresholdMargins& margins,
                             std::vector<Threshold>* thresholds, std::string* error) {
  if (!(margins.rate >= 0) || !(margins.items >= 0) || !(margins.error >= 0) ||
      !(margins.error_floor >= 0)) {
    *error = "margins must be ≥ 0";
    return false;
  }
  std::vector<Threshold> out;
  for (const json& summary : summaries) {
    const std::string variant = summary.value("variant", "");
    if (variant.empty()) {
      *error = "a summary without \"variant\" (is it a summary.json of `thermo suite`?)";
      return false;
    }
    for (const Threshold& t : out) {
      if (t.variant == variant) {
        *error = "two summaries of variant '" + variant + "'; give one per variant";
        return false;
      }
    }
    for (const BoundedMetric& m : BoundedMetrics()) {
      Threshold t;
      t.variant = variant;
      t.role = summary.value("role", "");
      t.metric = m.metric;
      t.bound = m.bound;
      if (!MetricValue(summary, m.metric, &t.measured)) {
        *error = "summary of variant '" + variant + "' has no number at " + m.metric;
        return false;
      }
      double n = 0.0;  // the count a rate is taken over (0: not a count ratio)
      const std::string metric = m.metric;
      double value = 0.0;
      if (metric == "walls.success_rate") n = summary.value("rooms", 0);
      if (metric == "windows.precision" && MetricValue(summary, "windows.detected", &value))
        n = value;
      if (metric == "windows.recall" && MetricValue(summary, "windows.true", &value)) n = value;
      if (metric == "windows.f1" && MetricValue(summary, "windows.true", &value)) {
        double detected = 0.0;
        n = MetricValue(summary, "windows.detected", &detected) ? std::min(value, detected) : value;
      }
      if (metric == "labels.accuracy" && MetricValue(summary, "labels.matched", &value)) n = value;
      // A lower bound keeps at least half the measured value, so a small rate
      // still has a bound that can fail (never min 0 unless measured 0).
      const double rate_margin = std::min(
          n > 0 ? std::max(margins.rate, margins.items / n) : margins.rate, 0.5 * t.measured);
      const double raw = m.bound == Bound::kMin
                             ? std::max(0.0, t.measured - rate_margin)
                             : t.measured * (1.0 + margins.error) + margins.error_floor;
      t.value = RoundOutwards(raw, m.bound);
      t.unbounded = m.bound == Bound::kMin && !(t.value > 0.0);
      out.push_back(t);
    }
  }
  *thresholds = std::move(out);
  return true;
}

std::string ThresholdsToYaml(const std::string& suite, const std::vector<Threshold>& thresholds,
                             const ThresholdMargins& margins) {
  std::ostringstream y;
  y << "# Accuracy thresholds of the `" << suite << "` suite, checked by the ctest\n"
    << "# accuracy tests (tests/accuracy/CMakeLists.txt) through `thermo check`.\n"
    << "# Each bound is a measured value minus a margin, never loosened silently:\n"
    << "#   min (rates, accuracies): measured - min(max(" << margins.rate << ", " << margins.items
    << " / n), measured / 2), n the count the rate is over\n"
    << "#     (rooms; detected, true or matched windows), so that " << margins.items
    << " flip(s) in a small count do not fail\n"
    << "#   max (errors, log loss):  measured * (1 + " << margins.error << ") + "
    << margins.error_floor << "\n"
    << "# `measured` is the value the bound came from. Regenerate from fresh summaries with\n"
    << "#   thermo thresholds OUT/<variant>/summary.json ... \\\n"
    << "#     --margin " << margins.rate << " --items " << margins.items << " --error-margin "
    << margins.error << " --out tests/accuracy/<this file> --force\n"
    << "# (or `tools/regenerate_results.sh --thresholds` from its fresh reference run).\n"
    << "schema: thermo-thresholds/1\n"
    << "suite: " << suite << "\n"
    << "variants:\n";
  std::string current;
  for (const Threshold& t : thresholds) {
    if (t.variant != current) {
      current = t.variant;
      y << "  " << current << ":  # measured on suite " << suite << ", role "
        << (t.role.empty() ? std::string("unknown") : t.role) << "\n";
    }
    if (t.unbounded) {
      y << "    # " << t.metric << ": no bound (measured " << Fixed(t.measured)
        << ": a bound of 0 could never fail)\n";
      continue;
    }
    y << "    " << t.metric << ": {" << (t.bound == Bound::kMin ? "min" : "max") << ": "
      << Fixed(t.value) << ", measured: " << Fixed(t.measured) << "}\n";
  }
  return y.str();
}

bool LoadThresholds(const fs::path& file, std::string* suite, std::vector<Threshold>* thresholds,
                    std::string* error) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    *error = file.string() + ": " + e.what();
    return false;
  }
  const std::string where = file.string() + ": ";
  try {
    if (!root.IsMap() || !root["schema"] ||
        root["schema"].as<std::string>() != "thermo-thresholds/1") {
      *error = where + "expected `schema: thermo-thresholds/1` at the top";
      return false;
    }
    if (!root["suite"] || !root["variants"] || !root["variants"].IsMap()) {
      *error = where + "needs `suite:` and a `variants:` map (variant → metric → {min|max: v})";
      return false;
    }
    *suite = root["suite"].as<std::string>();
    std::vector<Threshold> out;
    for (const auto& variant : root["variants"]) {
      const std::string name = variant.first.as<std::string>();
      if (name != "robust" && name != "paper") {
        *error = where + "variants." + name + ": unknown variant (allowed: robust, paper)";
        return false;
      }
      if (!variant.second.IsMap()) {
        *error = where + "variants." + name + ": expected a map of metric → {min|max: value}";
        return false;
      }
      for (const auto& entry : variant.second) {
        const std::string metric = entry.first.as<std::string>();
        const std::string key = "variants." + name + "." + metric;
        const BoundedMetric* m = FindMetric(metric);
        if (!m) {
          *error = where + key + ": unknown metric (allowed: " + AllowedMetrics() + ")";
          return false;
        }
        const char* bound = m->bound == Bound::kMin ? "min" : "max";
        if (!entry.second.IsMap() || !entry.second[bound]) {
          *error = where + key + ": expected {" + bound + ": value} (this metric is bounded " +
                   (m->bound == Bound::kMin ? "from below" : "from above") + ")";
          return false;
        }
        Threshold t;
        t.variant = name;
        t.metric = metric;
        t.bound = m->bound;
        t.value = entry.second[bound].as<double>();
        t.measured = entry.second["measured"] ? entry.second["measured"].as<double>() : t.value;
        if (!std::isfinite(t.value)) {
          *error = where + key + ": the bound must be a finite number";
          return false;
        }
        if (t.bound == Bound::kMin && !(t.value > 0.0)) {
          *error = where + key + ": min " + Fixed(t.value) +
                   " can never fail (the metric is >= 0); remove the entry or give a bound > 0";
          return false;
        }
        out.push_back(t);
      }
    }
    if (out.empty()) {
      *error = where + "no thresholds under `variants:`";
      return false;
    }
    *thresholds = std::move(out);
  } catch (const YAML::Exception& e) {
    *error = where + e.what();
    return false;
  }
  return true;
}

namespace {

// The summary and room records of one variant's suite folder.
struct VariantRun {
  fs::path dir;
  json summary;
  std::vector<json> rooms;
};

// DIR/summary.json and DIR/rooms/*.json (file name order) into *run; false
// with *error when one cannot be read or the run is of another suite than
// `suite` (bounds measured on one suite say nothing about another's run).
bool ReadVariantRun(const fs::path& dir, const std::string& suite, VariantRun* run,
                    std::string* error) {
  run->dir = dir;
  if (!ReadJsonFile(dir / "summary.json", &run->summary, error)) return false;
  const std::string run_suite = run->summary.value("suite", "");
  if (run_suite != suite) {
    *error = dir.string() + ": a run of suite '" + run_suite +
             "', but the thresholds hold bounds of suite '" + suite +
             "'; give the thresholds file of that suite";
    return false;
  }
  std::vector<fs::path> files;
  std::error_code ec;
  if (fs::is_directory(dir / "rooms", ec)) {
    for (const auto& entry : fs::directory_iterator(dir / "rooms", ec)) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    json room;
    if (!ReadJsonFile(f, &room, error)) return false;
    run->rooms.push_back(std::move(room));
  }
  return true;
}

// Each folder's run by its variant; false with *error when one cannot be
// read or two are of the same variant.
bool ReadVariantRuns(const std::vector<fs::path>& suite_dirs, const std::string& suite,
                     std::map<std::string, VariantRun>* runs, std::string* error) {
  for (const fs::path& dir : suite_dirs) {
    VariantRun run;
    if (!ReadVariantRun(dir, suite, &run, error)) return false;
    const std::string variant = run.summary.value("variant", "");
    if (runs->count(variant)) {
      *error = "two folders of variant '" + variant + "': " + (*runs)[variant].dir.string() +
               " and " + dir.string();
      return false;
    }
    (*runs)[variant] = std::move(run);
  }
  return true;
}

// The report lines of a failed threshold: by how much, the rooms that pull
// the metric (worst first, at most kRoomsShown) and the worst one's rerun
// command.
void ReportFailure(std::ostringstream& report, const Threshold& t, const VariantRun& run,
                   double measured) {
  const double by = std::abs(measured - t.value);
  report << "FAIL  " << t.variant << " " << t.metric << " = " << Fixed(measured) << ", threshold "
         << (t.bound == Bound::kMin ? "min " : "max ") << Fixed(t.value) << ": "
         << (t.bound == Bound::kMin ? "fell " : "rose ") << Fixed(by)
         << (t.bound == Bound::kMin ? " below" : " above") << " it (reference measurement "
         << Fixed(t.measured) << ", " << Fixed(measured - t.measured, kDigits) << " from it)\n";
  struct Blamed {
    const json* room;
    Blame blame;
  };
  std::vector<Blamed> blamed;
  for (const json& room : run.rooms) {
    Blame b = RoomBlame(t.metric, room);
    if (b.badness > 0) blamed.push_back({&room, std::move(b)});
  }
  std::stable_sort(blamed.begin(), blamed.end(), [](const Blamed& a, const Blamed& b) {
    return a.blame.badness > b.blame.badness;
  });
  if (blamed.empty()) {
    report << "      no single room stands out (" << run.rooms.size() << " room records in "
           << (run.dir / "rooms").string() << ")\n";
    return;
  }
  report << "      rooms that pull it down (" << blamed.size() << " of " << run.rooms.size()
         << ", worst first):\n";
  for (std::size_t i = 0; i < blamed.size() && i < kRoomsShown; ++i) {
    report << "        " << blamed[i].room->value("room", "?") << ": " << blamed[i].blame.why
           << "\n";
  }
  if (blamed.size() > kRoomsShown) {
    report << "        … and " << blamed.size() - kRoomsShown << " more\n";
  }
  report << "      rerun the worst one alone:\n        "
         << blamed.front().room->value("rerun", "(no rerun command in its record)") << "\n";
}

}  // namespace

bool CheckThresholds(const std::vector<Threshold>& thresholds, const std::string& suite,
                     const std::vector<fs::path>& suite_dirs, ThresholdCheck* check,
                     std::string* error) {
  std::map<std::string, VariantRun> runs;
  if (!ReadVariantRuns(suite_dirs, suite, &runs, error)) return false;

  ThresholdCheck result;
  std::ostringstream report;
  for (const Threshold& t : thresholds) {
    if (t.unbounded) continue;
    const auto it = runs.find(t.variant);
    if (it == runs.end()) {
      *error = "no suite folder of variant '" + t.variant +
               "' among the folders given (run `thermo suite ... --variant " + t.variant + "`)";
      return false;
    }
    const VariantRun& run = it->second;
    double measured = 0.0;
    if (!MetricValue(run.summary, t.metric, &measured)) {
      *error = (run.dir / "summary.json").string() + ": no number at " + t.metric;
      return false;
    }
    ++result.checked;
    const bool ok = std::isfinite(measured) &&
                    (t.bound == Bound::kMin ? measured >= t.value : measured <= t.value);
    const char* op = t.bound == Bound::kMin ? ">=" : "<=";
    if (ok) {
      report << "ok    " << t.variant << " " << t.metric << " = " << Fixed(measured) << " " << op
             << " " << Fixed(t.value) << "\n";
      continue;
    }
    ++result.failed;
    ReportFailure(report, t, run, measured);
  }
  result.passed = result.failed == 0;
  report << (result.passed ? "all " + std::to_string(result.checked) + " thresholds met\n"
                           : std::to_string(result.failed) + " of " +
                                 std::to_string(result.checked) + " thresholds failed\n");
  result.report = report.str();
  *check = std::move(result);
  return true;
}

}  // namespace thermo::scenarios
