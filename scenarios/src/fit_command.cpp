// `thermo fit`: extract labelled windows from a training and a test suite, fit
// the labeling parameters on the first, evaluate every configuration on the
// second, write OUT/fit.json and OUT/fit.md (see fit_command.h).
#include "thermo/scenarios/fit_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "thermo/core/label_context.h"
#include "thermo/scenarios/label_model_file.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
int Fail(int code, const std::string& message) {
  std::cerr << "thermo: error: " << message << "\n";
  return code;
}

json ParamsJson(const core::FittedLabelParams& fitted) {
  json params = json::object();
  for (int label = 0; label < core::kNumLabels; ++label) {
    const core::EnergyParams& p = fitted.params[label];
    params[core::ToString(static_cast<core::WindowLabel>(label))] = {
        {"a_var", p.a_var},
        {"a_smooth", p.a_smooth},
        {"a_rough", p.a_rough},
        {"temperature", p.temperature}};
  }
  return {{"energy", params},
          {"box_width_k", fitted.box_width},
          {"damaged_energy", core::ToString(fitted.damaged_energy)}};
}

json EvaluationJson(const core::LabelEvaluation& evaluation) {
  json confusion = json::array();
  for (const auto& row : evaluation.confusion) confusion.push_back(row);
  return {{"windows", evaluation.windows},   {"failed", evaluation.failed},
          {"accuracy", evaluation.accuracy}, {"log_loss", evaluation.log_loss},
          {"ece", evaluation.ece},           {"confusion", confusion}};
}

json SetJson(const TrainingSet& set) {
  std::array<int, core::kNumLabels> per_label{};
  for (const core::LabelTrainingWindow& window : set.windows) {
    ++per_label[static_cast<int>(window.label)];
  }
  int true_windows = 0;
  int detected = 0;
  int failed_rooms = 0;
  json failures = json::array();
  for (const TrainingRoom& room : set.rooms) {
    true_windows += room.true_windows;
    detected += room.detected_windows;
    if (!room.failure.empty()) {
      ++failed_rooms;
      failures.push_back({{"room", room.room}, {"failure", room.failure}});
    }
  }
  return {{"rooms", set.rooms.size()},
          {"true_windows", true_windows},
          {"detected_windows", detected},
          {"matched_windows", set.windows.size()},
          {"matched_per_label",
           {{"closed", per_label[0]}, {"open", per_label[1]}, {"damaged", per_label[2]}}},
          {"failed_rooms", failed_rooms},
          {"failures", failures}};
}

// Per-window statistics for diagnosis: n, mean, variance S2/n and mean
// neighbour difference R/n (K = 4), the quantities every energy depends on.
json WindowsJson(const TrainingSet& set) {
  json windows = json::array();
  for (std::size_t i = 0; i < set.windows.size(); ++i) {
    const core::LabelTrainingWindow& window = set.windows[i];
    std::vector<Eigen::Vector3f> points;
    std::vector<double> t;
    for (std::size_t j = 0; j < window.points.size() && j < window.temperature_c.size(); ++j) {
      if (std::isfinite(window.temperature_c[j]) && window.points[j].allFinite()) {
        points.push_back(window.points[j]);
        t.push_back(window.temperature_c[j]);
      }
    }
    json entry = {{"id", i < set.window_ids.size() ? set.window_ids[i] : std::string()},
                  {"label", core::ToString(window.label)},
                  {"n", t.size()}};
    if (t.size() >= 5) {
      const core::NeighbourGraph graph = core::BuildNeighbourGraph(points, 4);
      const core::EnergyTerms terms = core::ComputeEnergyTerms(graph, t.data());
      double mean = 0.0;
      for (double v : t) mean += v / static_cast<double>(t.size());
      entry["mean_c"] = mean;
      entry["variance_k2"] = terms.variance_sum / static_cast<double>(t.size());
      entry["mean_neighbour_diff_k"] = terms.roughness_sum / static_cast<double>(t.size());
      const core::LogStatFeatures features =
          core::ComputeLogStatFeatures(terms, static_cast<int>(t.size()), DefaultLabelModel());
      entry["log_variance"] = features.log_variance;
      entry["log_ratio"] = features.log_ratio;
    }
    windows.push_back(entry);
  }
  return windows;
}

}  // namespace

json TrainingSetJson(const TrainingSet& set, const std::string& suite_text,
                     const std::string& pipeline) {
  json windows = json::array();
  for (std::size_t i = 0; i < set.windows.size(); ++i) {
    const core::LabelTrainingWindow& window = set.windows[i];
    json points = json::array();
    for (const Eigen::Vector3f& p : window.points) points.push_back({p.x(), p.y(), p.z()});
    json t = json::array();
    for (float value : window.temperature_c) {
      if (std::isfinite(value)) {
        t.push_back(value);
      } else {
        t.push_back(nullptr);
      }
    }
    json context = json::array();
    for (double value : window.context) {
      if (std::isfinite(value)) {
        context.push_back(value);
      } else {
        context.push_back(nullptr);
      }
    }
    windows.push_back({{"id", i < set.window_ids.size() ? set.window_ids[i] : std::string()},
                       {"label", core::ToString(window.label)},
                       {"points", points},
                       {"t", t},
                       {"context", context},
                       {"frame", {window.frame.sign, window.frame.scale_k}}});
  }
  json rooms = json::array();
  for (const TrainingRoom& room : set.rooms) {
    rooms.push_back({{"room", room.room},
                     {"true_windows", room.true_windows},
                     {"detected_windows", room.detected_windows},
                     {"matched_windows", room.matched_windows},
                     {"failure", room.failure}});
  }
  return {{"schema", "thermo-labelwindows/4"},
          {"suite_text", suite_text},
          {"pipeline", pipeline},
          {"rooms", rooms},
          {"windows", windows}};
}

bool LoadTrainingSet(const fs::path& file, const std::string& suite_text,
                     const std::string& pipeline, TrainingSet* set) {
  std::ifstream in(file);
  if (!in) return false;
  try {
    const json j = json::parse(in);
    if (j.value("schema", "") != "thermo-labelwindows/4" ||
        j.value("suite_text", "") != suite_text || j.value("pipeline", "") != pipeline) {
      return false;
    }
    TrainingSet loaded;
    for (const json& room : j.at("rooms")) {
      TrainingRoom info;
      info.room = room.at("room").get<std::string>();
      info.true_windows = room.at("true_windows").get<int>();
      info.detected_windows = room.at("detected_windows").get<int>();
      info.matched_windows = room.at("matched_windows").get<int>();
      info.failure = room.at("failure").get<std::string>();
      loaded.rooms.push_back(info);
    }
    for (const json& w : j.at("windows")) {
      core::LabelTrainingWindow window;
      const std::string label = w.at("label").get<std::string>();
      window.label = label == "closed" ? core::WindowLabel::kClosed
                     : label == "open" ? core::WindowLabel::kOpen
                                       : core::WindowLabel::kDamaged;
      for (const json& p : w.at("points")) {
        window.points.emplace_back(p.at(0).get<float>(), p.at(1).get<float>(),
                                   p.at(2).get<float>());
      }
      for (const json& t : w.at("t")) {
        window.temperature_c.push_back(t.is_null() ? std::nanf("") : t.get<float>());
      }
      const json& context = w.at("context");
      if (!context.is_array() || context.size() != window.context.size()) return false;
      for (std::size_t k = 0; k < window.context.size(); ++k) {
        window.context[k] = context[k].is_null() ? std::nan("") : context[k].get<double>();
      }
      window.frame.sign = w.at("frame").at(0).get<double>();
      window.frame.scale_k = w.at("frame").at(1).get<double>();
      loaded.windows.push_back(std::move(window));
      loaded.window_ids.push_back(w.at("id").get<std::string>());
    }
    *set = std::move(loaded);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

namespace {

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

json StatModelJson(const core::LogStatModel& model) {
  json labels = json::object();
  for (int label = 0; label < core::kNumLabels; ++label) {
    const core::LogStatParams& p = model.labels[label];
    labels[core::ToString(static_cast<core::WindowLabel>(label))] = {
        {"var_mean", p.var_mean},
        {"var_width", p.var_width},
        {"ratio_mean", p.ratio_mean},
        {"ratio_width", p.ratio_width}};
    json context = json::object();
    for (int k = 0; k < core::kNumContextFeatures; ++k) {
      context[core::ToString(static_cast<core::ContextFeature>(k))] = {
          {"mean", model.context[label][k].mean}, {"width", model.context[label][k].width}};
    }
    labels[core::ToString(static_cast<core::WindowLabel>(label))]["context"] = context;
  }
  json second = json::object();
  for (int k = 0; k < core::kNumContextFeatures; ++k) {
    second[core::ToString(static_cast<core::ContextFeature>(k))] = {
        {"mean", model.open_second[k].mean}, {"width", model.open_second[k].width}};
  }
  return {{"labels", labels},
          {"use_context", model.use_context},
          {"open_mixture", model.open_mixture},
          {"open_second", second},
          {"open_second_weight", model.open_second_weight},
          {"context_mask", model.context_mask},
          {"box_width_k", model.box_width},
          {"variance_floor_k2", model.variance_floor_k2},
          {"roughness_floor_k", model.roughness_floor_k},
          {"provenance", model.provenance}};
}

// Table III of the paper for a few test windows (up to `per_label` per true
// label, in suite order): posteriors and p_error of every configuration.
json TableThreeJson(
    const TrainingSet& set,
    const std::vector<std::pair<std::string, core::LabelingOptions>>& configurations,
    int per_label) {
  json rows = json::array();
  std::array<int, core::kNumLabels> taken{};
  for (std::size_t i = 0; i < set.windows.size(); ++i) {
    const core::LabelTrainingWindow& window = set.windows[i];
    const int truth = static_cast<int>(window.label);
    if (taken[truth] >= per_label) continue;
    ++taken[truth];
    json row = {{"id", i < set.window_ids.size() ? set.window_ids[i] : std::string()},
                {"true", core::ToString(window.label)}};
    for (const auto& [name, labeling] : configurations) {
      const core::LabelingResult result =
          core::LabelWindow(window.points, window.temperature_c, window.context, labeling);
      if (!result.ok) {
        row[name] = {{"failure", result.failure}};
        continue;
      }
      row[name] = {{"label", core::ToString(result.label)},
                   {"posterior", result.posterior},
                   {"p_error", result.p_error}};
    }
    rows.push_back(row);
  }
  return rows;
}

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string Short(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

}  // namespace

json FitReportJson(
    const TrainingSet& train, const TrainingSet& test,
    const std::vector<std::pair<std::string, core::LabelFitResult>>& fits,
    const std::vector<std::pair<std::string, core::LabelEvaluation>>& test_evaluations,
    const std::vector<std::pair<std::string, core::LabelEvaluation>>& train_evaluations) {
  json report;
  report["schema"] = "thermo-labelfit/1";
  report["train"] = SetJson(train);
  report["test"] = SetJson(test);
  report["train_windows"] = WindowsJson(train);
  report["test_windows"] = WindowsJson(test);
  json fit_json = json::object();
  for (const auto& [name, fit] : fits) {
    fit_json[name] = {{"ok", fit.ok},
                      {"failure", fit.failure},
                      {"params", ParamsJson(fit.fitted)},
                      {"initial_train_log_loss", fit.initial_log_loss},
                      {"final_train_log_loss", fit.final_log_loss},
                      {"iterations", fit.iterations},
                      {"windows_used", fit.windows_used},
                      {"windows_skipped", fit.windows_skipped},
                      {"solver", fit.solver_report}};
  }
  report["fits"] = fit_json;
  json test_json = json::object();
  for (const auto& [name, evaluation] : test_evaluations)
    test_json[name] = EvaluationJson(evaluation);
  report["test_evaluation"] = test_json;
  json train_json = json::object();
  for (const auto& [name, evaluation] : train_evaluations) {
    train_json[name] = EvaluationJson(evaluation);
  }
  report["train_evaluation"] = train_json;
  return report;
}

namespace {

// "- NAME: rooms, windows, matched per label, failed rooms" of a training
// set's SetJson.
void SetLine(std::ostringstream& md, const std::string& name, const json& set) {
  md << "- " << name << ": " << set["rooms"].get<int>() << " rooms, "
     << set["true_windows"].get<int>() << " true windows, " << set["detected_windows"].get<int>()
     << " detected, " << set["matched_windows"].get<int>() << " matched (closed "
     << set["matched_per_label"]["closed"].get<int>() << ", open "
     << set["matched_per_label"]["open"].get<int>() << ", damaged "
     << set["matched_per_label"]["damaged"].get<int>() << "), " << set["failed_rooms"].get<int>()
     << " rooms failed\n";
}

// A section with one row per configuration of `evaluations` (EvaluationJson
// by name): windows, accuracy, log loss, ECE and the confusion rows.
void EvaluationTable(std::ostringstream& md, const std::string& title, const json& evaluations) {
  md << "\n## " << title << "\n\n"
     << "| configuration | windows | accuracy | log loss | ECE | closed → (C, O, D) | open → | "
        "damaged → |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, e] : evaluations.items()) {
    md << "| " << name << " | " << e["windows"].get<int>() - e["failed"].get<int>();
    if (e["failed"].get<int>() > 0) md << " (+" << e["failed"].get<int>() << " failed)";
    md << " | " << Fixed(e["accuracy"].get<double>(), 3) << " | "
       << Fixed(e["log_loss"].get<double>(), 3) << " | " << Fixed(e.value("ece", 0.0), 3);
    for (int t = 0; t < core::kNumLabels; ++t) {
      md << " | " << e["confusion"][t][0].get<int>() << ", " << e["confusion"][t][1].get<int>()
         << ", " << e["confusion"][t][2].get<int>();
    }
    md << " |\n";
  }
}

// The section of the energy fits' parameters, one row per fit.
void FittedParametersTable(std::ostringstream& md, const json& fits) {
  md << "\n## Fitted parameters (T_L = 1: only α/T is identifiable)\n\n"
     << "| fit | closed a_var | closed a_smooth | open a_var | open a_smooth | damaged a_rough | "
        "damaged a_var | damaged a_smooth | Δ (K) | train log loss start → end | iterations "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, fit] : fits.items()) {
    const json& e = fit["params"]["energy"];
    md << "| " << name << " | " << Short(e["closed"]["a_var"].get<double>()) << " | "
       << Short(e["closed"]["a_smooth"].get<double>()) << " | "
       << Short(e["open"]["a_var"].get<double>()) << " | "
       << Short(e["open"]["a_smooth"].get<double>()) << " | "
       << Short(e["damaged"]["a_rough"].get<double>()) << " | "
       << Short(e["damaged"]["a_var"].get<double>()) << " | "
       << Short(e["damaged"]["a_smooth"].get<double>()) << " | "
       << Short(fit["params"]["box_width_k"].get<double>()) << " | "
       << Fixed(fit["initial_train_log_loss"].get<double>(), 3) << " → "
       << Fixed(fit["final_train_log_loss"].get<double>(), 3) << " | "
       << fit["iterations"].get<int>() << (fit["ok"].get<bool>() ? "" : " (failed)") << " |\n";
  }
}

// One table row of a label's context features: " centre ± width |" each.
void ContextRow(std::ostringstream& md, const json& context) {
  for (int k = 0; k < core::kNumContextFeatures; ++k) {
    const json& c = context[core::ToString(static_cast<core::ContextFeature>(k))];
    md << " " << Short(c["mean"].get<double>()) << " ± " << Short(c["width"].get<double>()) << " |";
  }
}

// The context features' table of a fitted normalised-statistics model (per
// label, the open mixture's second component when it has one) and the
// features its mask uses.
void ContextTable(std::ostringstream& md, const json& model) {
  md << "\nContext features (core/label_context.h), Student-t centre ± width per label:\n\n"
     << "| label |";
  for (int k = 0; k < core::kNumContextFeatures; ++k) {
    md << " " << core::ToString(static_cast<core::ContextFeature>(k)) << " |";
  }
  md << "\n|---|";
  for (int k = 0; k < core::kNumContextFeatures; ++k) md << "---|";
  md << "\n";
  for (const auto& [label, p] : model["labels"].items()) {
    md << "| " << label << " |";
    ContextRow(md, p["context"]);
    md << "\n";
  }
  if (model.value("open_mixture", false)) {
    md << "| open, second component (π = " << Fixed(model["open_second_weight"].get<double>(), 3)
       << ") |";
    ContextRow(md, model["open_second"]);
    md << "\n";
  }
  md << "\nUsed features (mask " << model["context_mask"].get<unsigned>() << "):";
  for (int k = 0; k < core::kNumContextFeatures; ++k) {
    if ((model["context_mask"].get<unsigned>() >> k) & 1u) {
      md << " " << core::ToString(static_cast<core::ContextFeature>(k));
    }
  }
  md << ".\n";
}

// The section of the fitted normalised-statistics model (report log_stat_fit).
void LogStatSection(std::ostringstream& md, const json& fit) {
  md << "\n## Normalised-statistics model (core/label_model.h), fitted\n\n"
     << "| label | m (log var) | s | c (log ratio) | w |\n|---|---|---|---|---|\n";
  for (const auto& [label, p] : fit["model"]["labels"].items()) {
    md << "| " << label << " | " << Short(p["var_mean"].get<double>()) << " | "
       << Short(p["var_width"].get<double>()) << " | " << Short(p["ratio_mean"].get<double>())
       << " | " << Short(p["ratio_width"].get<double>()) << " |\n";
  }
  if (fit["model"].value("use_context", false)) ContextTable(md, fit["model"]);
  md << "\nΔ = " << Short(fit["model"]["box_width_k"].get<double>()) << " K; train log loss "
     << Fixed(fit["initial_train_log_loss"].get<double>(), 3) << " (moment start) → "
     << Fixed(fit["final_train_log_loss"].get<double>(), 3) << " in "
     << fit["iterations"].get<int>() << " iterations.\n";
}

// The section of the label forest (report forest_fit).
void ForestSection(std::ostringstream& md, const json& f) {
  md << "\n## Label forest (core/label_forest.h), the written model\n\n"
     << f["trees"].get<int>() << " trees, " << f["nodes"].get<int>() << " nodes, on "
     << f["windows_used"].get<int>() << " training windows (" << f["windows_skipped"].get<int>()
     << " skipped); out-of-bag (" << f["out_of_bag_windows"].get<int>() << " windows): accuracy "
     << Fixed(f["out_of_bag_accuracy"].get<double>(), 3) << ", log loss "
     << Fixed(f["out_of_bag_log_loss_before"].get<double>(), 3) << " → "
     << Fixed(f["out_of_bag_log_loss_after"].get<double>(), 3) << " and ECE "
     << Fixed(f["out_of_bag_ece_before"].get<double>(), 3) << " → "
     << Fixed(f["out_of_bag_ece_after"].get<double>(), 3)
     << " at τ = " << Fixed(f["posterior_temperature"].get<double>(), 3) << ".\n";
}

// The Table III analog (report table3): per test window each
// configuration's posterior, label and p_error.
void Table3Section(std::ostringstream& md, const json& rows) {
  md << "\n## Table III analog (test windows): P(closed), P(open), P(damaged) → label, "
        "p_error\n\n";
  for (const json& row : rows) {
    md << "- " << row["id"].get<std::string>() << " (true " << row["true"].get<std::string>()
       << "):";
    for (const auto& [name, value] : row.items()) {
      if (name == "id" || name == "true" || !value.contains("posterior")) continue;
      const json& p = value["posterior"];
      md << " " << name << " " << Fixed(p[0].get<double>(), 3) << "/"
         << Fixed(p[1].get<double>(), 3) << "/" << Fixed(p[2].get<double>(), 3) << " → "
         << value["label"].get<std::string>() << " (" << Fixed(value["p_error"].get<double>(), 3)
         << ");";
    }
    md << "\n";
  }
}

}  // namespace

std::string FitReportMarkdown(const json& report) {
  std::ostringstream md;
  md << "# Label fit\n\n";
  SetLine(md, "train", report["train"]);
  SetLine(md, "evaluation (role " + report.value("test_role", std::string("unknown")) + ")",
          report["test"]);
  const std::string eval_role = report.value("test_role", "unknown");
  const std::string eval_title =
      "Held-out evaluation suite (role: " + eval_role +
      (eval_role == "test" || eval_role == "shifted" ? " — reporting only)" : ")");
  EvaluationTable(md, eval_title, report["test_evaluation"]);
  EvaluationTable(md, "In-sample (train suite, role: train)", report["train_evaluation"]);
  FittedParametersTable(md, report["fits"]);
  if (report.contains("log_stat_fit")) LogStatSection(md, report["log_stat_fit"]);
  if (report.contains("forest_fit")) ForestSection(md, report["forest_fit"]);
  if (report.contains("table3")) Table3Section(md, report["table3"]);
  return md.str();
}

// Out-of-fold calibration of the default model on the training windows.
struct Calibration {
  bool ok = false;
  std::string failure;
  double temperature = 1.0;
  int windows = 0;
  double accuracy = 0.0;
  double log_loss_before = 0.0, log_loss_after = 0.0, ece_before = 0.0, ece_after = 0.0;
};

// Folds by room (room r in fold r mod folds): each fold's windows are labelled
// by the model fitted on the other folds, and τ minimises the log loss of
// those out-of-fold posteriors.
Calibration CalibrateByRoom(const TrainingSet& train, const core::LogStatFitOptions& fit_options,
                            int folds, unsigned threads, bool verbose) {
  Calibration c;
  std::vector<int> fold_of(train.windows.size(), 0);
  std::vector<std::string> rooms;
  for (std::size_t i = 0; i < train.windows.size(); ++i) {
    const std::string id = i < train.window_ids.size() ? train.window_ids[i] : std::string();
    const std::string room = id.substr(0, id.find('/'));
    auto it = std::find(rooms.begin(), rooms.end(), room);
    if (it == rooms.end()) it = rooms.insert(rooms.end(), room);
    fold_of[i] = static_cast<int>(it - rooms.begin()) % std::max(folds, 1);
  }
  std::vector<std::array<double, core::kNumLabels>> posteriors;
  std::vector<int> labels;
  for (int f = 0; f < folds; ++f) {
    std::vector<core::LabelTrainingWindow> fit_part, held_part;
    for (std::size_t i = 0; i < train.windows.size(); ++i) {
      (fold_of[i] == f ? held_part : fit_part).push_back(train.windows[i]);
    }
    if (verbose) std::cerr << "thermo fit: calibration fold " << f + 1 << "/" << folds << "\n";
    const core::LogStatFitResult fit = core::FitLogStatModel(fit_part, fit_options);
    if (!fit.ok) {
      c.failure = "calibration fit failed: " + fit.failure;
      return c;
    }
    core::LabelingOptions labeling;
    labeling.model = fit.model;
    labeling.threads = static_cast<int>(threads);
    const core::LabelEvaluation e = core::EvaluateLabeling(held_part, labeling);
    posteriors.insert(posteriors.end(), e.posteriors.begin(), e.posteriors.end());
    labels.insert(labels.end(), e.labels.begin(), e.labels.end());
  }
  c.ok = true;
  if (folds < 2 || posteriors.empty()) return c;
  c.temperature = core::FitPosteriorTemperature(posteriors, labels);
  c.windows = static_cast<int>(posteriors.size());
  int correct = 0;
  for (std::size_t i = 0; i < posteriors.size(); ++i) {
    const auto& p = posteriors[i];
    correct += (std::max_element(p.begin(), p.end()) - p.begin()) == labels[i] ? 1 : 0;
  }
  c.accuracy = static_cast<double>(correct) / c.windows;
  c.log_loss_before = core::MeanLogLoss(posteriors, labels, 1.0);
  c.log_loss_after = core::MeanLogLoss(posteriors, labels, c.temperature);
  c.ece_before = core::ExpectedCalibrationError(posteriors, labels);
  std::vector<std::array<double, core::kNumLabels>> tempered;
  for (const auto& p : posteriors) tempered.push_back(core::TemperedPosterior(p, c.temperature));
  c.ece_after = core::ExpectedCalibrationError(tempered, labels);
  return c;
}

namespace {

// Roles and disjointness, before any simulation: the first suite is a train
// suite; no room of one suite may equal a room of the other (same name, or
// the same scenario apart from its name). Fills roles[2]; 0, or the exit code
// after Fail.
int CheckFitSuites(const std::string& train_suite, const std::string& test_suite,
                   const std::string& out, std::string roles[2]) {
  std::vector<SuiteRoom> rooms[2];
  const std::string files[2] = {train_suite, test_suite};
  for (int s = 0; s < 2; ++s) {
    SuiteSpec suite;
    std::string error;
    if (!LoadSuite(files[s], &suite, &error)) return Fail(kExitBadInput, error);
    // Parameters are fitted on train suites only (scenarios/README.md, "Suite roles").
    if (s == 0 && suite.role != SuiteRole::kTrain) {
      return Fail(kExitBadInput, train_suite + ": suite '" + suite.name + "' has role '" +
                                     ToString(suite.role) +
                                     "'; thermo fit fits on a suite of role 'train' only");
    }
    roles[s] = ToString(suite.role);
    if (!ExpandSuite(suite, fs::path(out) / "generated" / (s == 0 ? "train" : "test"), &rooms[s],
                     &error)) {
      return Fail(kExitBadInput, error);
    }
  }
  for (const SuiteRoom& a : rooms[0]) {
    sim::RoomSpec a_spec = a.spec;
    a_spec.name.clear();
    const std::string a_yaml = ScenarioToYaml(a_spec);
    for (const SuiteRoom& b : rooms[1]) {
      sim::RoomSpec b_spec = b.spec;
      b_spec.name.clear();
      if (a.spec.name == b.spec.name || a_yaml == ScenarioToYaml(b_spec)) {
        return Fail(kExitBadInput, "train and test suites share room '" + a.spec.name + "' / '" +
                                       b.spec.name +
                                       "'; use disjoint suites (different generator seeds)");
      }
    }
  }
  return 0;
}

// The matched windows of both suites (sets[0] train, sets[1] test): read from
// OUT/windows_{train,test}.json when that file holds the same suite text and
// pipeline identity (TrainingPipelineIdentity), else simulated, detected and
// written there. 0, or the exit code after Fail.
int TrainingSets(const std::string suite_file[2], const std::string& out,
                 const TrainingOptions& training, bool verbose, TrainingSet* sets[2]) {
  const std::string pipeline = TrainingPipelineIdentity(training);
  std::string error;
  for (int s = 0; s < 2; ++s) {
    const char* which = s == 0 ? "train" : "test";
    const std::string suite_text = FileText(suite_file[s]);
    const fs::path saved = fs::path(out) / (std::string("windows_") + which + ".json");
    if (LoadTrainingSet(saved, suite_text, pipeline, sets[s])) {
      if (verbose) std::cerr << "thermo fit: reusing the windows of " << saved.string() << "\n";
      continue;
    }
    if (verbose) std::cerr << "thermo fit: simulating and detecting " << suite_file[s] << "\n";
    if (!ExtractTrainingWindows(suite_file[s], fs::path(out) / "generated" / which, training,
                                sets[s], &error)) {
      return Fail(kExitBadInput, error);
    }
    if (!WriteFileAtomic(saved, TrainingSetJson(*sets[s], suite_text, pipeline).dump() + "\n",
                         &error)) {
      return Fail(kExitFailed, error);
    }
  }
  return 0;
}

// The energy-parameter fits, Table II form and the extended damaged energy,
// as ("fitted_<form>", result). 0, or the exit code after Fail.
int FitEnergyForms(const TrainingSet& train, const FitCommandOptions& options, unsigned threads,
                   std::vector<std::pair<std::string, core::LabelFitResult>>* fits) {
  for (core::DamagedEnergyForm form :
       {core::DamagedEnergyForm::kTableTwo, core::DamagedEnergyForm::kWithClosedTerms}) {
    core::LabelFitOptions fit_options;
    fit_options.damaged_energy = form;
    fit_options.initial = form == core::DamagedEnergyForm::kTableTwo ? core::FittedLabelParams{}
                                                                     : core::ExtendedStartParams();
    fit_options.fit_samples = options.fit_samples;
    fit_options.seed = options.seed;
    fit_options.threads = static_cast<int>(threads);
    if (options.verbose) {
      std::cerr << "thermo fit: fitting (" << core::ToString(form) << ") on "
                << train.windows.size() << " windows\n";
    }
    fits->emplace_back(std::string("fitted_") + core::ToString(form),
                       core::FitLabelParams(train.windows, fit_options));
    if (!fits->back().second.ok) {
      return Fail(kExitFailed, "fit (" + std::string(core::ToString(form)) +
                                   ") failed: " + fits->back().second.failure);
    }
  }
  return 0;
}

// The normalised-statistics fits on the training windows.
struct StatFits {
  core::LogStatFitOptions options;     // of the default's fit
  core::LogStatFitResult samples;      // the 64 samples alone
  core::LogStatFitResult all_context;  // every context feature
  core::LogStatFitResult selected;     // the chosen features, one open law
  core::LogStatFitResult chosen;       // the chosen features with the open mixture: the default
  core::LogStatModel uncalibrated;     // chosen.model before the posterior temperature
  Calibration calibration;
  // The label forest (label_forest.h) on chosen.model's floors: the model
  // `thermo fit` writes, the default when copied to models/label_model.json.
  core::LabelForestFitResult forest;
};

// Fits the four normalised-statistics models and calibrates the default's
// posteriors (τ from out-of-fold posteriors, folds by room, on train). 0, or
// the exit code after Fail.
int FitStatModels(const TrainingSet& train, const FitCommandOptions& options, unsigned threads,
                  StatFits* fits) {
  core::LogStatFitOptions stat_options;
  stat_options.seed = options.seed;
  stat_options.threads = static_cast<int>(threads);
  if (options.verbose) {
    std::cerr << "thermo fit: fitting the normalised-statistics model on " << train.windows.size()
              << " windows\n";
  }
  // For comparison: the 64 samples alone, every context feature, the chosen
  // features with one open law; the chosen features with the open mixture are
  // the default.
  fits->samples = core::FitLogStatModel(train.windows, stat_options);
  if (!fits->samples.ok)
    return Fail(kExitFailed, "normalised-statistics fit failed: " + fits->samples.failure);
  stat_options.fit_context = true;
  if (options.verbose) std::cerr << "thermo fit: fitting the model with every context feature\n";
  fits->all_context = core::FitLogStatModel(train.windows, stat_options);
  if (!fits->all_context.ok)
    return Fail(kExitFailed, "context-feature fit failed: " + fits->all_context.failure);
  stat_options.initial.context_mask = options.context_mask;
  if (options.verbose) std::cerr << "thermo fit: fitting the selected features (one open law)\n";
  fits->selected = core::FitLogStatModel(train.windows, stat_options);
  if (!fits->selected.ok)
    return Fail(kExitFailed, "context-feature fit failed: " + fits->selected.failure);
  stat_options.fit_open_mixture = options.open_mixture;
  if (options.verbose) std::cerr << "thermo fit: fitting the selected features (open mixture)\n";
  fits->chosen = core::FitLogStatModel(train.windows, stat_options);
  if (!fits->chosen.ok)
    return Fail(kExitFailed, "context-feature fit failed: " + fits->chosen.failure);
  // Calibration: τ from out-of-fold posteriors (folds by room) on train.
  fits->calibration =
      CalibrateByRoom(train, stat_options, options.calibration_folds, threads, options.verbose);
  if (!fits->calibration.ok) return Fail(kExitFailed, fits->calibration.failure);
  fits->uncalibrated = fits->chosen.model;
  fits->chosen.model.posterior_temperature = fits->calibration.temperature;
  fits->options = stat_options;
  core::LabelForestFitOptions forest_options;
  forest_options.seed = options.seed;
  forest_options.threads = static_cast<int>(threads);
  forest_options.k_neighbours = stat_options.k_neighbours;
  forest_options.base = fits->chosen.model;
  if (options.verbose) std::cerr << "thermo fit: growing the label forest\n";
  fits->forest = core::FitLabelForest(train.windows, forest_options);
  if (!fits->forest.ok)
    return Fail(kExitFailed, "label forest fit failed: " + fits->forest.failure);
  return 0;
}

// Every labeling configuration evaluated, in report order: the paper, Table
// II robust, the energy fits, the committed default model and the
// normalised-statistics fits. `cache` serves their log Z.
std::vector<std::pair<std::string, core::LabelingOptions>> Configurations(
    const std::vector<std::pair<std::string, core::LabelFitResult>>& fits, const StatFits& stat,
    unsigned threads, core::ZCache* cache) {
  std::vector<std::pair<std::string, core::LabelingOptions>> configurations;
  core::LabelingOptions paper;
  paper.variant = core::Variant::kPaper;
  paper.z_cache = cache;
  paper.threads = static_cast<int>(threads);
  configurations.emplace_back("paper", paper);
  core::LabelingOptions robust;
  robust.robust_energy = core::RobustEnergy::kTableTwo;
  robust.z_cache = cache;
  robust.threads = static_cast<int>(threads);
  configurations.emplace_back("robust_table2", robust);
  for (const auto& [name, fit] : fits) {
    configurations.emplace_back(name, core::WithFittedParams(robust, fit.fitted));
  }
  core::LabelingOptions committed;  // the robust default: models/label_model.json, built in
  committed.model = DefaultLabelModel();
  committed.z_cache = cache;
  committed.threads = static_cast<int>(threads);
  configurations.emplace_back("committed_log_stat", committed);
  configurations.emplace_back("fitted_log_stat_samples",
                              core::WithLogStatModel(committed, stat.samples.model));
  configurations.emplace_back("fitted_log_stat_all_context",
                              core::WithLogStatModel(committed, stat.all_context.model));
  configurations.emplace_back("fitted_log_stat_uncalibrated",
                              core::WithLogStatModel(committed, stat.uncalibrated));
  configurations.emplace_back("fitted_log_stat_single_open",
                              core::WithLogStatModel(committed, stat.selected.model));
  configurations.emplace_back("fitted_log_stat",
                              core::WithLogStatModel(committed, stat.chosen.model));
  configurations.emplace_back("fitted_forest",
                              core::WithLogStatModel(committed, stat.forest.model));
  return configurations;
}

// The provenance line of the fitted model: suites, seed, training windows
// per label, train log loss, τ and its calibration, and the evaluation
// suite's accuracy of "fitted_log_stat".
std::string FitProvenance(
    const std::string& train_suite, const std::string& test_suite, const std::string& test_role,
    const FitCommandOptions& options, const TrainingSet& train, const StatFits& stat,
    const std::vector<std::pair<std::string, core::LabelEvaluation>>& test_evaluations) {
  const core::LabelEvaluation* held_out = nullptr;
  for (const auto& [name, evaluation] : test_evaluations) {
    if (name == "fitted_forest") held_out = &evaluation;
  }
  std::array<int, core::kNumLabels> per_label{};
  for (const core::LabelTrainingWindow& window : train.windows) {
    ++per_label[static_cast<int>(window.label)];
  }
  std::ostringstream provenance;
  provenance << "thermo fit " << train_suite << " " << test_suite << " (seed " << options.seed
             << ", " << stat.options.fit_samples
             << " Sobol' points per window): " << stat.chosen.windows_used
             << " training windows (closed " << per_label[0] << ", open " << per_label[1]
             << ", damaged " << per_label[2] << "), train log loss "
             << Fixed(stat.chosen.initial_log_loss, 3) << " -> "
             << Fixed(stat.chosen.final_log_loss, 3) << ", tau "
             << Fixed(stat.calibration.temperature, 3) << " (" << options.calibration_folds
             << "-fold by room: out-of-fold ECE " << Fixed(stat.calibration.ece_before, 3) << " -> "
             << Fixed(stat.calibration.ece_after, 3) << "); label forest of "
             << stat.forest.model.forest.trees.size() << " trees (" << stat.forest.nodes
             << " nodes) on " << stat.forest.windows_used << " windows, out-of-bag accuracy "
             << Fixed(stat.forest.out_of_bag_accuracy, 3) << ", tau "
             << Fixed(stat.forest.model.posterior_temperature, 3) << " (out-of-bag log loss "
             << Fixed(stat.forest.out_of_bag_log_loss_before, 3) << " -> "
             << Fixed(stat.forest.out_of_bag_log_loss_after, 3) << ", ECE "
             << Fixed(stat.forest.out_of_bag_ece_before, 3) << " -> "
             << Fixed(stat.forest.out_of_bag_ece_after, 3) << ")";
  if (held_out != nullptr) {
    provenance << ", " << test_role << "-suite accuracy " << Fixed(held_out->accuracy, 3)
               << " log loss " << Fixed(held_out->log_loss, 3) << " ECE " << Fixed(held_out->ece, 3)
               << " on " << held_out->windows << " windows";
  }
  return provenance.str();
}

// report["forest_fit"]: the label forest's size and out-of-bag calibration.
json ForestFitJson(const core::LabelForestFitResult& forest) {
  return {{"trees", forest.model.forest.trees.size()},
          {"nodes", forest.nodes},
          {"windows_used", forest.windows_used},
          {"windows_skipped", forest.windows_skipped},
          {"out_of_bag_windows", forest.out_of_bag_windows},
          {"out_of_bag_accuracy", forest.out_of_bag_accuracy},
          {"posterior_temperature", forest.model.posterior_temperature},
          {"out_of_bag_log_loss_before", forest.out_of_bag_log_loss_before},
          {"out_of_bag_log_loss_after", forest.out_of_bag_log_loss_after},
          {"out_of_bag_ece_before", forest.out_of_bag_ece_before},
          {"out_of_bag_ece_after", forest.out_of_bag_ece_after}};
}

// report["log_stat_fit"]: the normalised-statistics fit, its start and its calibration.
json LogStatFitJson(const StatFits& stat, int folds) {
  const core::LogStatFitResult& stat_fit = stat.chosen;
  const Calibration& calibration = stat.calibration;
  return {{"model", StatModelJson(stat_fit.model)},
          {"start", StatModelJson(stat_fit.start)},
          {"initial_train_log_loss", stat_fit.initial_log_loss},
          {"final_train_log_loss", stat_fit.final_log_loss},
          {"iterations", stat_fit.iterations},
          {"windows_used", stat_fit.windows_used},
          {"windows_skipped", stat_fit.windows_skipped},
          {"solver", stat_fit.solver_report},
          {"calibration",
           {{"folds", folds},
            {"posterior_temperature", calibration.temperature},
            {"out_of_fold_windows", calibration.windows},
            {"out_of_fold_accuracy", calibration.accuracy},
            {"out_of_fold_log_loss_before", calibration.log_loss_before},
            {"out_of_fold_log_loss_after", calibration.log_loss_after},
            {"out_of_fold_ece_before", calibration.ece_before},
            {"out_of_fold_ece_after", calibration.ece_after}}}};
}

}  // namespace

int FitCommand(const std::string& train_suite, const std::string& test_suite,
               const std::string& out, const FitCommandOptions& options) {
  if (out.empty()) return Fail(kExitBadInput, "fit needs an output folder (--out)");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return Fail(kExitBadInput, out + ": cannot create the output folder: " + ec.message());
  const unsigned threads =
      options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  std::string roles[2];
  if (const int exit = CheckFitSuites(train_suite, test_suite, out, roles)) return exit;

  TrainingOptions training;
  training.threads = threads;
  training.sim_cache = options.sim_cache;
  TrainingSet train;
  TrainingSet test;
  const std::string suite_file[2] = {train_suite, test_suite};
  TrainingSet* sets[2] = {&train, &test};
  if (const int exit = TrainingSets(suite_file, out, training, options.verbose, sets)) return exit;
  if (train.windows.empty()) {
    return Fail(kExitBadInput,
                train_suite + ": no detected window matched a true one; nothing to fit");
  }
  if (test.windows.empty()) {
    return Fail(kExitBadInput,
                test_suite + ": no detected window matched a true one; nothing to test");
  }
  std::vector<std::pair<std::string, core::LabelFitResult>> fits;
  if (const int exit = FitEnergyForms(train, options, threads, &fits)) return exit;
  StatFits stat;
  if (const int exit = FitStatModels(train, options, threads, &stat)) return exit;

  core::ZCache cache;
  const std::vector<std::pair<std::string, core::LabelingOptions>> configurations =
      Configurations(fits, stat, threads, &cache);
  std::vector<std::pair<std::string, core::LabelEvaluation>> test_evaluations;
  std::vector<std::pair<std::string, core::LabelEvaluation>> train_evaluations;
  for (const auto& [name, labeling] : configurations) {
    if (options.verbose) std::cerr << "thermo fit: evaluating " << name << "\n";
    test_evaluations.emplace_back(name, core::EvaluateLabeling(test.windows, labeling));
    train_evaluations.emplace_back(name, core::EvaluateLabeling(train.windows, labeling));
  }

  json report = FitReportJson(train, test, fits, test_evaluations, train_evaluations);
  report["train_suite"] = train_suite;
  report["test_suite"] = test_suite;
  report["train_role"] = roles[0];
  report["test_role"] = roles[1];
  report["fit_samples"] = options.fit_samples;
  report["seed"] = options.seed;
  stat.forest.model.provenance =
      FitProvenance(train_suite, test_suite, roles[1], options, train, stat, test_evaluations);
  report["log_stat_fit"] = LogStatFitJson(stat, options.calibration_folds);
  report["forest_fit"] = ForestFitJson(stat.forest);
  report["table3"] = TableThreeJson(test, configurations, 3);
  // The fitted model as a thermo-label-model/1 file: copied to
  // models/label_model.json it becomes the default; `--model` runs it as is.
  std::string error;
  if (!WriteFileAtomic(fs::path(out) / "label_model.json", LabelModelToJson(stat.forest.model),
                       &error)) {
    return Fail(kExitFailed, error);
  }
  if (!WriteFileAtomic(fs::path(out) / "fit.json", report.dump(2) + "\n", &error) ||
      !WriteFileAtomic(fs::path(out) / "fit.md", FitReportMarkdown(report), &error)) {
    return Fail(kExitFailed, error);
  }
  if (options.verbose) std::cerr << FitReportMarkdown(report);
  return 0;
}

int FitCommand(const std::string& train_suite, const std::string& test_suite,
               const std::string& out) {
  return FitCommand(train_suite, test_suite, out, FitCommandOptions{});
}

}  // namespace thermo::scenarios
