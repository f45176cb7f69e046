// The `thermo` command (docs/cli.md): simulate, run, score, suite, summarize,
// report and the others.
// Exit codes: 0 success, 1 a run that failed, 2 bad input (the message says
// what to fix).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "thermo/hw/dataset.h"
#include "thermo/hw/mapping.h"
#include "thermo/hw/sim/sim_backend.h"
#include "thermo/hw/version.h"
#include "thermo/scenarios/dataset_folder.h"
#include "thermo/scenarios/fit_command.h"
#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/label_model_file.h"
#include "thermo/scenarios/memory_budget.h"
#include "thermo/scenarios/report.h"
#include "thermo/scenarios/room_record.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/scoring.h"
#include "thermo/scenarios/sim_cache.h"
#include "thermo/scenarios/suite_runner.h"
#include "thermo/scenarios/sweep.h"
#include "thermo/scenarios/thresholds.h"

// `thermo report` renders through OSMesa, which keeps every framebuffer it
// creates in a global list it never frees (a bounded leak inside libOSMesa,
// not in this project): without this, a sanitizer build of thermo would exit
// with LeakSanitizer's error after a correct report. Ignored by normal builds.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace fs = std::filesystem;
using nlohmann::json;
using namespace thermo;

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

int Fail(int code, const std::string& message) {
  std::cerr << "thermo: error: " << message << "\n";
  return code;
}

// Prints detected windows like the paper's Table III.
void PrintWindows(const core::PipelineResult& result) {
  std::printf("%-8s %-8s %8s %8s %8s %10s  %s\n", "window", "wall", "closed", "opened", "damaged",
              "p(error)", "label");
  for (std::size_t i = 0; i < result.windows.size(); ++i) {
    const core::DetectedWindow& w = result.windows[i];
    std::printf("%-8zu %-8d %8.4f %8.4f %8.4f %10.4f  %s\n", i, w.wall, w.posterior[0],
                w.posterior[1], w.posterior[2], w.p_error, core::ToString(w.label));
  }
}

// The --max-memory budget (empty: the default) and where it comes from, for
// messages; false after Fail.
bool ChooseMemoryBudget(const std::string& text, std::uint64_t* budget, std::string* from,
                        int* exit) {
  if (text.empty()) {
    *budget = scenarios::DefaultMemoryBudget();
    *from = "half of the physical memory; --max-memory sets it";
    return true;
  }
  std::string error;
  if (!scenarios::ParseMemorySize(text, "--max-memory", budget, &error)) {
    *exit = Fail(kExitBadInput, error);
    return false;
  }
  *from = "--max-memory";
  return true;
}

int Simulate(const std::string& scenario_file, const std::string& out, bool force,
             std::optional<std::uint64_t> seed, unsigned threads, const std::string& max_memory) {
  std::uint64_t budget = 0;
  std::string budget_from;
  int exit = 0;
  if (!ChooseMemoryBudget(max_memory, &budget, &budget_from, &exit)) return exit;
  sim::RoomSpec spec;
  std::string error;
  if (!scenarios::LoadScenario(scenario_file, &spec, &error)) return Fail(kExitBadInput, error);
  if (!scenarios::CheckRoomMemory(spec, budget, budget_from, scenario_file, &error)) {
    return Fail(kExitBadInput, error);
  }
  if (seed) spec.seed = *seed;
  if (!scenarios::CheckDatasetDestination(out, force, &error)) return Fail(kExitBadInput, error);
  const scenarios::SimulatedRoom room = scenarios::SimulateRoom(spec, static_cast<int>(threads));
  if (!scenarios::WriteSimulatedRoom(room, out, force, &error)) return Fail(kExitFailed, error);
  std::size_t points = 0, images = 0;
  for (const auto& station : room.recording.dataset.stations) {
    points += station.scan.points_scanner.size();
    images += station.images.size();
  }
  std::printf("simulated %s: %zu stations, %zu scan points, %zu thermal images -> %s\n",
              spec.name.c_str(), room.recording.dataset.stations.size(), points, images,
              out.c_str());
  return 0;
}

// The --variant and --stage options as pipeline variants; false after Fail.
bool ParseVariants(const std::string& variant_name, const std::string& stage_spec,
                   core::Variant* variant, std::optional<core::StageVariants>* stages, int* exit) {
  const auto parsed = scenarios::ParseVariant(variant_name);
  if (!parsed) {
    *exit = Fail(kExitBadInput,
                 "--variant: '" + variant_name + "' (allowed: paper, paper-literal, robust)");
    return false;
  }
  *variant = *parsed;
  if (stage_spec.empty()) return true;
  core::StageVariants per_stage;
  std::string error;
  if (!scenarios::ParseStageVariants(stage_spec, *variant, &per_stage, &error)) {
    *exit = Fail(kExitBadInput, "--stage: " + error);
    return false;
  }
  *stages = per_stage;
  return true;
}

// The model of --model (empty: the default); false after Fail.
bool ChooseModel(const std::string& model_file, scenarios::LabelModelChoice* choice, int* exit) {
  std::string error;
  if (!scenarios::ChooseLabelModel(model_file, choice, &error)) {
    // The built-in model fails only for a build with a broken
    // models/label_model.json: a failed run, not the user's input.
    *exit =
        model_file.empty() ? Fail(kExitFailed, error) : Fail(kExitBadInput, "--model: " + error);
    return false;
  }
  return true;
}

// The pipeline that `run` and `suite` choose by --variant, --stage, --season
// and --model.
struct PipelineChoice {
  core::Variant variant = core::Variant::kRobust;
  std::optional<core::StageVariants> stages;
  core::Season season = core::Season::kAuto;
  scenarios::LabelModelChoice model;
};

// Parses those options into *choice; false after Fail (*exit its code).
bool ParsePipelineChoice(const std::string& variant_name, const std::string& stage_spec,
                         const std::string& season_name, const std::string& model_file,
                         PipelineChoice* choice, int* exit) {
  if (!ParseVariants(variant_name, stage_spec, &choice->variant, &choice->stages, exit)) {
    return false;
  }
  const auto season = scenarios::ParseSeason(season_name);
  if (!season) {
    *exit =
        Fail(kExitBadInput, "--season: '" + season_name + "' (allowed: auto, heating, cooling)");
    return false;
  }
  choice->season = *season;
  return ChooseModel(model_file, &choice->model, exit);
}

// The --variant, --stage and --season options of `run` and `suite`
// (ParsePipelineChoice reads them).
void AddPipelineOptions(CLI::App* command, std::string* variant, std::string* stage_spec,
                        std::string* season) {
  command->add_option("--variant", *variant, "paper | paper-literal | robust (default robust)");
  command->add_option("--stage", *stage_spec,
                      "per-stage variants, e.g. walls=paper,threshold=robust (stages walls, "
                      "wall_filter, threshold, clustering, window_rect: paper | paper-literal | "
                      "robust; labeling: paper | paper-fitted | robust); the others run --variant");
  command->add_option("--season", *season,
                      "auto | heating | cooling: which temperature tail holds the windows");
}

int Run(const std::string& dataset, const std::string& out, const std::string& variant_name,
        const std::string& stage_spec, const std::string& season_name, bool remap, bool force,
        unsigned seed, unsigned threads, const std::string& model_file) {
  PipelineChoice choice;
  int exit = 0;
  if (!ParsePipelineChoice(variant_name, stage_spec, season_name, model_file, &choice, &exit)) {
    return exit;
  }
  const fs::path result_file = fs::path(out) / "result.json";
  if (fs::exists(result_file) && !force) {
    return Fail(kExitBadInput, result_file.string() + " exists; pass --force to overwrite it");
  }
  std::string error;
  scenarios::DatasetManifest manifest;
  if (!scenarios::CheckDatasetFolder(dataset, {remap ? "dataset.yaml" : "mapped/cloud.ply"},
                                     &manifest, &error)) {
    return Fail(kExitBadInput, error);
  }
  core::ThermalCloud cloud;
  json frame_quality;  // the mapping's frame screening, when known
  if (remap) {
    hw::Dataset data;
    if (!hw::ReadDataset(dataset, &data, &error)) return Fail(kExitBadInput, error);
    if (data.stations.size() != manifest.stations) {
      return Fail(kExitBadInput,
                  dataset + ": dataset.yaml has " + std::to_string(data.stations.size()) +
                      " stations but manifest.json says " + std::to_string(manifest.stations) +
                      "; " + scenarios::ResimulateAdvice(dataset));
    }
    hw::MappingOptions mapping_options;
    mapping_options.threads = static_cast<int>(threads);
    hw::MappingResult mapped = hw::MapThermal(data, mapping_options);
    if (!mapped.ok) return Fail(kExitFailed, "thermal mapping: " + mapped.failure);
    frame_quality = scenarios::MappingQualityToJson(mapped);
    cloud = std::move(mapped.cloud);
  } else {
    std::vector<std::uint8_t> seen;
    if (!hw::ReadMappedCloud(fs::path(dataset) / "mapped" / "cloud.ply", &cloud, &seen, &error)) {
      return Fail(kExitBadInput, error);
    }
    const fs::path quality_file = fs::path(dataset) / "mapped" / "quality.json";
    if (fs::exists(quality_file) &&
        !scenarios::ReadJsonFile(quality_file, &frame_quality, &error)) {
      return Fail(kExitBadInput, error);
    }
    if (cloud.size() != manifest.mapped_points) {
      return Fail(kExitBadInput,
                  dataset + ": mapped/cloud.ply has " + std::to_string(cloud.size()) +
                      " points but manifest.json says " + std::to_string(manifest.mapped_points) +
                      "; " + scenarios::ResimulateAdvice(dataset));
    }
  }
  core::PipelineOptions options;
  options.variant = choice.variant;
  options.stages = choice.stages;
  options.season = choice.season;
  options.seed = seed;
  options.threads = static_cast<int>(threads);
  options.label_model = std::make_shared<const core::LogStatModel>(choice.model.model);
  const core::PipelineResult result = core::RunPipeline(cloud, options);
  json j = scenarios::PipelineResultToJson(result);
  j["variant"] = scenarios::VariantLabel(choice.variant, choice.stages);
  j["dataset"] = dataset;
  j["label_model"] = scenarios::LabelModelRecord(choice.model);
  if (frame_quality.is_object()) j["quality"]["frames"] = frame_quality;
  // Every quality finding as a warning line.
  for (const json* section : {&j["quality"], &frame_quality}) {
    if (!section->is_object() || !section->contains("warnings")) continue;
    for (const json& w : section->at("warnings")) {
      if (w.is_string()) {
        std::cerr << "thermo: warning: " << dataset << ": " << w.get<std::string>() << "\n";
      }
    }
  }
  if (!scenarios::WriteFileAtomic(result_file, j.dump(2) + "\n", &error)) {
    return Fail(kExitFailed, error);
  }
  if (!result.ok) {
    std::printf("pipeline failed at stage '%s': %s\n", result.failed_stage.c_str(),
                result.failure.c_str());
  } else {
    std::printf("walls found (confidence %.2f); %zu windows\n", result.walls.confidence,
                result.windows.size());
    PrintWindows(result);
  }
  std::printf("result: %s\n", result_file.string().c_str());
  if (!result.ok && result.quality.units != "m") {
    // A cloud not in metres is bad input, not a failed run.
    return Fail(kExitBadInput, fs::path(dataset).string() + "/mapped/cloud.ply: " + result.failure);
  }
  return result.ok ? 0 : kExitFailed;
}

int Score(const std::string& dataset, const std::string& run_dir) {
  std::string error;
  scenarios::DatasetManifest manifest;
  if (!scenarios::CheckDatasetFolder(
          dataset, {"mapped/cloud.ply", "truth/ground_truth.json", "truth/labels.bin"}, &manifest,
          &error)) {
    return Fail(kExitBadInput, error);
  }
  json result_json;
  if (!scenarios::ReadJsonFile(fs::path(run_dir) / "result.json", &result_json, &error)) {
    return Fail(kExitBadInput, error);
  }
  core::PipelineResult result;
  if (!scenarios::PipelineResultFromJson(result_json, &result, &error)) {
    return Fail(kExitBadInput, (fs::path(run_dir) / "result.json").string() + ": " + error);
  }
  scenarios::GroundTruth truth;
  if (!scenarios::ReadGroundTruth(fs::path(dataset) / "truth" / "ground_truth.json", &truth,
                                  &error)) {
    return Fail(kExitBadInput, error);
  }
  scenarios::MappingTruth mapping;
  core::ThermalCloud cloud;
  std::vector<std::uint8_t> seen;
  std::vector<std::vector<hw::simbackend::PointTruth>> point_truth;
  if (!hw::ReadMappedCloud(fs::path(dataset) / "mapped" / "cloud.ply", &cloud, &seen, &error) ||
      !hw::simbackend::ReadPointTruth(fs::path(dataset) / "truth" / "labels.bin", &point_truth,
                                      &error)) {
    return Fail(kExitBadInput, error);
  }
  // What the files hold of the suite's mapping truth: temperatures, the mapped
  // points' positions (which true windows the cloud observes) and which points
  // lie on a window. Occlusion and depth edges need the world and the raw scans.
  mapping.mapped_c = cloud.temperature_c;
  mapping.points_data = cloud.points_data;
  for (const auto& station : point_truth) {
    for (const auto& p : station) {
      mapping.true_c.push_back(p.temperature_c);
      mapping.on_window.push_back(p.window >= 0 ? 1 : 0);
    }
  }
  if (mapping.true_c.size() != manifest.truth_points ||
      mapping.mapped_c.size() != manifest.mapped_points) {
    return Fail(kExitBadInput,
                dataset + ": truth/labels.bin has " + std::to_string(mapping.true_c.size()) +
                    " points and mapped/cloud.ply " + std::to_string(mapping.mapped_c.size()) +
                    " but manifest.json says " + std::to_string(manifest.truth_points) + " and " +
                    std::to_string(manifest.mapped_points) + "; " +
                    scenarios::ResimulateAdvice(dataset));
  }
  if (truth.room != manifest.name) {
    return Fail(kExitBadInput, dataset + ": truth/ground_truth.json is of room '" + truth.room +
                                   "' but manifest.json says '" + manifest.name + "'; " +
                                   scenarios::ResimulateAdvice(dataset));
  }
  if (mapping.true_c.size() != mapping.mapped_c.size()) {
    return Fail(kExitBadInput, "truth/labels.bin has " + std::to_string(mapping.true_c.size()) +
                                   " points but mapped/cloud.ply has " +
                                   std::to_string(mapping.mapped_c.size()));
  }
  const scenarios::RoomScore score = scenarios::ScoreRoom(truth.room, result, truth, mapping);
  const json j = scenarios::RoomScoreToJson(score);
  if (!scenarios::WriteFileAtomic(fs::path(run_dir) / "score.json", j.dump(2) + "\n", &error)) {
    return Fail(kExitFailed, error);
  }
  const json summary =
      scenarios::Summarize(truth.room, result_json.value("variant", "?"), {score}, score.runtime_s);
  std::cout << scenarios::SummaryText(summary);
  std::printf("score: %s\n", (fs::path(run_dir) / "score.json").string().c_str());
  return 0;
}

// The exit code of a written summary (of `suite` or `summarize`): 1 when a
// room has no record (its simulation threw) or when no room's pipeline
// succeeded, since the summary then measures nothing; else 0.
int SummaryExitCode(const json& summary) {
  const json failures = summary.value("failures", json::array());
  std::string unrecorded;
  for (const json& f : failures) {
    if (f.value("stage", "") == "simulation") {
      unrecorded += (unrecorded.empty() ? "" : ", ") + f.value("room", "?");
    }
  }
  if (!unrecorded.empty()) {
    return Fail(kExitFailed, "no record for room(s) " + unrecorded +
                                 " (simulation failed; see `failures` in summary.json); a rerun "
                                 "into the same --out computes only these");
  }
  const int rooms = summary.value("rooms", 0);
  if (rooms > 0 && static_cast<int>(failures.size()) >= rooms) {
    return Fail(kExitFailed, "the pipeline failed in every room (" + std::to_string(rooms) +
                                 "); the stages and reasons are under `failures` in summary.json");
  }
  return 0;
}

int Suite(const std::string& suite_file, const std::string& out, const std::string& variant_name,
          const std::string& stage_spec, const std::string& season_name, unsigned threads,
          bool force, bool no_progress, std::optional<std::uint64_t> seed,
          const std::string& model_file, const std::string& max_memory,
          const std::optional<std::string>& shard_text,
          const std::optional<std::string>& sim_cache) {
  if (sim_cache && sim_cache->empty()) {
    return Fail(kExitBadInput,
                "--sim-cache: empty folder name (give a folder, or leave the "
                "option out to simulate every room)");
  }
  PipelineChoice choice;
  int exit = 0;
  std::optional<scenarios::ShardSpec> shard;
  if (shard_text) {
    scenarios::ShardSpec parsed;
    std::string error;
    if (!scenarios::ParseShard(*shard_text, "--shard", &parsed, &error)) {
      return Fail(kExitBadInput, error);
    }
    shard = parsed;
  }
  if (!ParsePipelineChoice(variant_name, stage_spec, season_name, model_file, &choice, &exit)) {
    return exit;
  }
  scenarios::SuiteOptions options;
  if (!ChooseMemoryBudget(max_memory, &options.max_memory_bytes, &options.max_memory_from, &exit))
    return exit;
  options.label_model = std::make_shared<const core::LogStatModel>(choice.model.model);
  options.label_model_file = choice.model.file;
  options.season = choice.season;
  options.variant = choice.variant;
  options.stages = choice.stages;
  options.threads = threads;
  options.force = force;
  options.progress = !no_progress;
  options.seed = seed;
  options.shard = shard;
  if (sim_cache) options.sim_cache = *sim_cache;
  json summary;
  std::string error;
  bool bad_input = false;
  if (!scenarios::RunSuite(suite_file, out, options, &summary, &error, &bad_input)) {
    return Fail(bad_input ? kExitBadInput : kExitFailed, error);
  }
  if (shard) {
    // A shard writes its rooms' records and its manifest, no summary.
    std::string rooms;
    for (const json& name : summary["rooms"])
      rooms += (rooms.empty() ? "" : ", ") + name.get<std::string>();
    std::printf("shard %s of suite %s: %zu room(s)%s%s -> %s\n",
                summary.value("shard", "?").c_str(), summary.value("suite", "?").c_str(),
                summary["rooms"].size(), rooms.empty() ? "" : ": ", rooms.c_str(),
                (fs::path(out) / "rooms").string().c_str());
    std::printf(
        "manifest: %s\n",
        (fs::path(out) / "shards" / (scenarios::ShardStem(*shard) + ".json")).string().c_str());
    std::string unrecorded;
    for (const json& f : summary["failed"])
      unrecorded += (unrecorded.empty() ? "" : ", ") + f.value("room", "?");
    if (!unrecorded.empty()) {
      return Fail(kExitFailed, "no record for room(s) " + unrecorded +
                                   " (simulation failed; see `failed` in the manifest); a rerun "
                                   "of this shard into the same --out computes only these");
    }
    return 0;
  }
  std::cout << scenarios::SummaryText(summary);
  std::printf("summary: %s\n", (fs::path(out) / "summary.json").string().c_str());
  return SummaryExitCode(summary);
}

// `thermo summarize`: the summary of suite output folders (sharded runs).
int Summarize(const std::vector<std::string>& dirs, const std::string& out_option, bool partial) {
  std::string out = out_option;
  if (out.empty()) {
    if (dirs.size() > 1) {
      return Fail(kExitBadInput,
                  "--out: required with several folders (the folder to write summary.json to)");
    }
    out = dirs.front();
  }
  std::vector<fs::path> paths(dirs.begin(), dirs.end());
  json summary;
  std::string error;
  int exit = 0;
  if (!scenarios::SummarizeSuite(paths, out, partial, &summary, &error, &exit)) {
    return Fail(exit, error);
  }
  std::cout << scenarios::SummaryText(summary);
  std::printf("summary: %s\n", (fs::path(out) / "summary.json").string().c_str());
  return SummaryExitCode(summary);
}

// `thermo thresholds`: writes the thresholds file from measured summaries.
int Thresholds(const std::vector<std::string>& summary_files,
               const scenarios::ThresholdMargins& margins, const std::string& out, bool force) {
  // The file holds hand-written notes above its bounds; replacing it is asked for.
  if (fs::exists(out) && !force) {
    return Fail(kExitBadInput, out +
                                   " exists; pass --force to overwrite it (its header comments "
                                   "are rewritten too)");
  }
  std::vector<json> summaries;
  std::string error, suite;
  for (const std::string& file : summary_files) {
    json j;
    if (!scenarios::ReadJsonFile(file, &j, &error)) return Fail(kExitBadInput, error);
    const std::string name = j.value("suite", "");
    if (!suite.empty() && name != suite) {
      return Fail(kExitBadInput, file + ": suite '" + name + "', but " + summary_files.front() +
                                     " is of suite '" + suite + "'; give summaries of one suite");
    }
    suite = name;
    summaries.push_back(std::move(j));
  }
  std::vector<scenarios::Threshold> thresholds;
  if (!scenarios::ThresholdsFromSummaries(summaries, margins, &thresholds, &error)) {
    return Fail(kExitBadInput, error);
  }
  if (!scenarios::WriteFileAtomic(out, scenarios::ThresholdsToYaml(suite, thresholds, margins),
                                  &error)) {
    return Fail(kExitFailed, error);
  }
  std::size_t bounds = 0;
  for (const scenarios::Threshold& t : thresholds) {
    if (!t.unbounded) {
      ++bounds;
    } else {
      std::printf("  no bound for %s %s: measured %.4f is within the margin of 0\n",
                  t.variant.c_str(), t.metric.c_str(), t.measured);
    }
  }
  std::printf("thresholds: %s (%zu bounds)\n", out.c_str(), bounds);
  for (const json& j : summaries) {
    std::printf("  variant %s: measured on suite %s, %s\n", j.value("variant", "?").c_str(),
                suite.c_str(), scenarios::RoleHeadline(j.value("role", "")).c_str());
  }
  return 0;
}

// `thermo check`: suite output folders against a thresholds file.
int Check(const std::vector<std::string>& dirs, const std::string& thresholds_file) {
  std::string error, suite;
  std::vector<scenarios::Threshold> thresholds;
  if (!scenarios::LoadThresholds(thresholds_file, &suite, &thresholds, &error)) {
    return Fail(kExitBadInput, error);
  }
  std::vector<fs::path> paths(dirs.begin(), dirs.end());
  scenarios::ThresholdCheck check;
  if (!scenarios::CheckThresholds(thresholds, suite, paths, &check, &error)) {
    return Fail(kExitBadInput, error);
  }
  std::cout << "suite " << suite << " against " << thresholds_file << ":\n" << check.report;
  return check.passed ? 0 : kExitFailed;
}

// `thermo sweep`: every cell of a sweep file through the suite runner, then
// the envelope's table, crossings and plots.
int Sweep(const std::string& sweep_file, const std::string& out,
          const scenarios::SweepOptions& options) {
  std::vector<std::string> unrecorded;
  std::string error;
  bool bad_input = false;
  if (!scenarios::RunSweep(sweep_file, out, options, &unrecorded, &error, &bad_input)) {
    return Fail(bad_input ? kExitBadInput : kExitFailed, error);
  }
  if (options.shard) {
    std::printf(
        "shard %s of sweep %s: its rooms of every cell -> %s (manifests in "
        "cells/<cell>/<variant>/shards/); once every shard is done, the same command without "
        "--shard writes the tables and computes no room the shards scored\n",
        scenarios::ToString(*options.shard).c_str(), sweep_file.c_str(),
        (fs::path(out) / "cells").string().c_str());
  } else {
    for (const char* file : {"sweep.csv", "sweep.json", "crossings.md"})
      std::printf("%s: %s\n", file, (fs::path(out) / file).string().c_str());
    std::printf("plots: %s\n", (fs::path(out) / "plots").string().c_str());
  }
  if (!unrecorded.empty()) {
    std::string rooms;
    for (const std::string& r : unrecorded) rooms += (rooms.empty() ? "" : ", ") + r;
    return Fail(kExitFailed, "no record for room(s) " + rooms +
                                 " (simulation failed; see `failures` in the cells' "
                                 "summary.json); a rerun into the same --out computes only these");
  }
  return 0;
}

int Report(const std::string& dir, const scenarios::ReportOptions& options) {
  std::string error;
  fs::path page;
  if (!scenarios::WriteReport(dir, options, &page, &error)) return Fail(kExitBadInput, error);
  std::printf("report: %s\n", page.string().c_str());
  return 0;
}

// The help of --max-memory (simulate; suite appends its own note).
constexpr const char* kMaxMemoryHelp =
    "memory budget, e.g. 16G (binary units K M G T; default: half of the physical memory); a "
    "room whose estimated memory is larger is refused before it is simulated";

// Every verb's option values and CLI11 handles. Verbs with an option of the
// same name (--out, --force, --threads, --seed, ...) share its variable: a
// command line has exactly one verb.
struct Cli {
  std::string scenario, out, dataset, variant = "robust", stage_spec, season = "auto", run_dir,
                                      suite_file, report_dir, model_file, max_memory;
  bool force = false, remap = false, no_progress = false;
  unsigned threads = 0;
  std::uint64_t seed = 0;

  CLI::App* simulate = nullptr;
  CLI::Option* sim_seed = nullptr;

  CLI::App* run = nullptr;
  CLI::Option* run_seed = nullptr;

  CLI::App* score = nullptr;

  CLI::App* suite = nullptr;
  CLI::Option* suite_seed = nullptr;
  std::string sim_cache;
  CLI::Option* suite_sim_cache = nullptr;
  std::string shard_text;
  CLI::Option* suite_shard = nullptr;

  CLI::App* sweep = nullptr;
  std::string sweep_file, sweep_cache, sweep_shard_text;
  CLI::Option* sweep_shard = nullptr;
  scenarios::SweepOptions sweep_options;

  std::vector<std::string> inputs;  // the folders or files of summarize, thresholds, check
  CLI::App* summarize = nullptr;
  CLI::Option* summarize_out = nullptr;
  bool partial = false;

  CLI::App* fit = nullptr;
  std::string train_suite, test_suite;
  std::optional<std::string> fit_sim_cache;

  CLI::App* thresholds = nullptr;
  std::string thresholds_file;
  scenarios::ThresholdMargins margins;

  CLI::App* check = nullptr;

  CLI::App* report = nullptr;
  scenarios::ReportOptions report_options;
  bool report_quiet = false;
};

// Registers `simulate` and its options on app.
void AddSimulateCommand(CLI::App* app, Cli* cli) {
  CLI::App* simulate = app->add_subcommand("simulate", "Simulate a scenario into a dataset folder");
  cli->simulate = simulate;
  simulate->add_option("SCENARIO", cli->scenario, "scenario file (thermo-scenario/1)")->required();
  simulate->add_option("--out", cli->out, "dataset folder to write")->required();
  cli->sim_seed = simulate->add_option("--seed", cli->seed, "override the scenario's seed");
  simulate->add_flag("--force", cli->force, "overwrite a non-empty --out folder");
  simulate->add_option("--threads", cli->threads,
                       "worker threads (default: all cores); the dataset does not depend on it");
  simulate->add_option("--max-memory", cli->max_memory, kMaxMemoryHelp);
}

// Registers `run` and its options on app.
void AddRunCommand(CLI::App* app, Cli* cli) {
  CLI::App* run = app->add_subcommand("run", "Run the pipeline on a dataset folder");
  cli->run = run;
  run->add_option("DATASET", cli->dataset, "dataset folder")->required();
  run->add_option("--out", cli->out, "folder for result.json")->required();
  AddPipelineOptions(run, &cli->variant, &cli->stage_spec, &cli->season);
  run->add_flag("--remap", cli->remap, "redo thermal mapping from the raw scans and images");
  run->add_flag("--force", cli->force, "overwrite an existing result.json");
  cli->run_seed = run->add_option("--seed", cli->seed, "seed of the pipeline's random choices");
  run->add_option("--threads", cli->threads,
                  "worker threads (default: all cores); the result does not depend on it");
  run->add_option("--model", cli->model_file,
                  "robust labeling model file (thermo-label-model/1; default: the built-in "
                  "models/label_model.json)");
}

// Registers `score` and its arguments on app.
void AddScoreCommand(CLI::App* app, Cli* cli) {
  CLI::App* score = app->add_subcommand("score", "Score a run against the dataset's ground truth");
  cli->score = score;
  score->add_option("DATASET", cli->dataset, "dataset folder with truth/")->required();
  score->add_option("RUN", cli->run_dir, "folder with result.json from `thermo run`")->required();
}

// Registers `suite` and its options on app.
void AddSuiteCommand(CLI::App* app, Cli* cli) {
  CLI::App* suite = app->add_subcommand("suite", "Run a whole suite and write the summary");
  cli->suite = suite;
  suite->add_option("SUITE", cli->suite_file, "suite file (thermo-suite/1)")->required();
  suite->add_option("--out", cli->out, "output folder")->required();
  AddPipelineOptions(suite, &cli->variant, &cli->stage_spec, &cli->season);
  suite->add_option("--threads", cli->threads, "rooms in parallel (default: all cores)");
  suite->add_flag("--force", cli->force,
                  "recompute rooms already scored in --out (default: keep them and resume)");
  suite->add_flag("--no-progress", cli->no_progress, "plain log lines even on a terminal");
  cli->suite_seed = suite->add_option("--seed", cli->seed, "override every room's seed");
  suite->add_option("--model", cli->model_file,
                    "robust labeling model file (thermo-label-model/1; default: the built-in "
                    "models/label_model.json); part of every room's input hash");
  suite->add_option("--max-memory", cli->max_memory,
                    std::string(kMaxMemoryHelp) + " (each room against the whole budget)");
  cli->suite_sim_cache = suite->add_option(
      "--sim-cache", cli->sim_cache,
      "folder of simulated rooms shared between runs: a room simulated by a build with the same "
      "simulation id (thermo --version) for the same scenario is read from it instead of "
      "simulated again (results are the same); created if missing");
  cli->suite_shard =
      suite->add_option("--shard", cli->shard_text,
                        "K/N: run only shard K (0..N-1) of N, balanced by the rooms' estimated ray "
                        "counts; writes the rooms' records and OUT/shards/K-of-N.json, no summary "
                        "(`thermo summarize OUT` builds it)");
}

// Registers `sweep` and its options on app.
void AddSweepCommand(CLI::App* app, Cli* cli) {
  CLI::App* sweep = app->add_subcommand(
      "sweep", "Run a sweep file (thermo-sweep/1): the metrics over one or two parameters");
  cli->sweep = sweep;
  sweep->add_option("SWEEP", cli->sweep_file, "sweep file (thermo-sweep/1)")->required();
  sweep
      ->add_option("--out", cli->out,
                   "output folder (cells/, sweep.csv, sweep.json, crossings.md, plots/)")
      ->required();
  sweep
      ->add_option("--variant", cli->sweep_options.variants,
                   "paper | paper-literal | robust, a comma list or repeated (default: the sweep "
                   "file's variants)")
      ->delimiter(',');
  sweep->add_option("--threads", cli->sweep_options.threads,
                    "rooms in parallel (default: all cores); the results do not depend on it");
  sweep->add_option("--sim-cache", cli->sweep_cache,
                    "folder of simulated rooms shared by the cells' variants (default: "
                    "OUT/sim-cache)");
  sweep->add_flag("--no-progress", cli->no_progress, "plain log lines even on a terminal");
  cli->sweep_shard = sweep->add_option(
      "--shard", cli->sweep_shard_text,
      "K/N: run only shard K (0..N-1) of N of every cell's rooms (as `thermo suite --shard`); "
      "writes no table: shards may run at once into one --out, and a run without --shard "
      "afterwards keeps their rooms and writes the tables");
  sweep->footer(
      "Each cell is a generated suite, OUT/cells/<cell>/suite.yaml (`thermo suite` reruns it "
      "alone), run into OUT/cells/<cell>/<variant>/; a rerun into the same OUT keeps the rooms "
      "already scored. Outputs: OUT/sweep.csv (one row per cell, variant and metric with its 95 % "
      "interval), OUT/sweep.json, OUT/crossings.md (where each metric crosses 0.9), "
      "OUT/plots/<metric>.png. Sweep file keys: scenarios/README.md, \"Sweep files\".");
}

// Registers `summarize` and its options on app.
void AddSummarizeCommand(CLI::App* app, Cli* cli) {
  CLI::App* summarize = app->add_subcommand(
      "summarize", "Build summary.json/summary.md from the room records of suite output folders");
  cli->summarize = summarize;
  summarize->add_option("DIR", cli->inputs, "output folders of `thermo suite` (or its shards)")
      ->required();
  cli->summarize_out = summarize->add_option(
      "--out", cli->out, "folder for summary.json, summary.md and plots/ (default: the one DIR)");
  summarize->add_flag("--partial", cli->partial,
                      "summarize the rooms present when some have no record (listed under "
                      "missing_rooms); without it such a summary is refused");
}

// Registers `fit` and its options on app.
void AddFitCommand(CLI::App* app, Cli* cli) {
  CLI::App* fit = app->add_subcommand(
      "fit", "Fit the labeling's free parameters on one suite, evaluate on another");
  cli->fit = fit;
  fit->add_option("TRAIN_SUITE", cli->train_suite, "training suite (thermo-suite/1, role train)")
      ->required();
  fit->add_option("EVAL_SUITE", cli->test_suite,
                  "disjoint evaluation suite (regression.yaml, role dev, for choices)")
      ->required();
  fit->add_option("--out", cli->out,
                  "folder for fit.json, fit.md and label_model.json (the fitted model: copy it "
                  "to models/label_model.json to make it the default, or pass it to --model)")
      ->required();
  fit->footer(
      "The fitted model is written to OUT/label_model.json (thermo-label-model/1). Copy "
      "OUT/label_model.json to models/label_model.json to make it the default (the build "
      "embeds that file), or pass --model OUT/label_model.json to `thermo run` / `thermo "
      "suite`. The committed_log_stat row of fit.md is the built-in default model.");
  fit->add_option("--threads", cli->threads, "threads (default: all cores)");
  fit->add_option("--sim-cache", cli->fit_sim_cache,
                  "folder of simulated rooms shared with `thermo suite --sim-cache` (the same "
                  "entries; the windows are those of a run without it)");
}

// Registers `thresholds` and its options on app.
void AddThresholdsCommand(CLI::App* app, Cli* cli) {
  CLI::App* thresholds = app->add_subcommand(
      "thresholds", "Write an accuracy thresholds file from measured summaries minus a margin");
  cli->thresholds = thresholds;
  thresholds->add_option("SUMMARY", cli->inputs, "summary.json of `thermo suite`, one per variant")
      ->required();
  thresholds->add_option("--margin", cli->margins.rate,
                         "subtracted from rates and accuracies (default 0.03)");
  thresholds->add_option("--items", cli->margins.items,
                         "rates also get a margin of ITEMS / n over n counted items (default 1)");
  thresholds->add_option("--error-margin", cli->margins.error,
                         "relative slack on errors and log loss (default 0.25)");
  thresholds->add_option("--out", cli->out, "thresholds file to write")->required();
  thresholds->add_flag("--force", cli->force, "overwrite an existing thresholds file");
}

// Registers `check` and its options on app.
void AddCheckCommand(CLI::App* app, Cli* cli) {
  CLI::App* check = app->add_subcommand(
      "check", "Check suite output folders against a thresholds file (exit 1 on a regression)");
  cli->check = check;
  check->add_option("DIR", cli->inputs, "output folders of `thermo suite`, one per variant")
      ->required();
  check->add_option("--thresholds", cli->thresholds_file, "thresholds file (thermo-thresholds/1)")
      ->required();
}

// Registers `report` and its options on app.
void AddReportCommand(CLI::App* app, Cli* cli) {
  CLI::App* report =
      app->add_subcommand("report", "Write index.html for a suite or sweep output folder");
  cli->report = report;
  report
      ->add_option("DIR", cli->report_dir,
                   "output folder of `thermo suite`, or of `thermo sweep` (its curves, crossings "
                   "and worst cells; the other options do not apply)")
      ->required();
  scenarios::ReportOptions& report_options = cli->report_options;
  report
      ->add_option("--renders", report_options.renders,
                   "rooms to render (OSMesa): auto (all up to 12 rooms, else the 8 worst by "
                   "windows f1 and label accuracy plus the 2 best) | all | none | N (N worst "
                   "plus 2 best) | ROOM,ROOM,...")
      ->capture_default_str();
  report->add_option("--threads", report_options.threads,
                     "rooms re-created at once for the renders (0 = all cores)");
  report
      ->add_option("--image-size", report_options.image_size,
                   "width and height in pixels of the view and floor-plan renders (64..2048)")
      ->capture_default_str();
  report->add_flag("--no-progress", cli->report_quiet, "no line per rendered room on stderr");
}

// False after Fail (*exit its code) when the parsed verb writes to an empty
// --out: that would write into the current folder past the checks for an
// existing output; the current folder is `--out .`.
bool CheckOutNotEmpty(const Cli& cli, int* exit) {
  if (*cli.summarize && cli.summarize_out->count() > 0 && cli.out.empty()) {
    *exit = Fail(kExitBadInput,
                 "--out: must not be empty (give the folder to write; --out . is "
                 "the current folder)");
    return false;
  }
  for (const CLI::App* verb :
       {cli.simulate, cli.run, cli.suite, cli.sweep, cli.fit, cli.thresholds}) {
    if (*verb && cli.out.empty()) {
      *exit = Fail(kExitBadInput, verb == cli.thresholds
                                      ? "--out: must not be empty (give the file to write)"
                                      : "--out: must not be empty (give the folder to write; "
                                        "--out . is the current folder)");
      return false;
    }
  }
  return true;
}

// `thermo suite` with the parsed options; its exit code.
int SuiteVerb(const Cli& cli) {
  return Suite(cli.suite_file, cli.out, cli.variant, cli.stage_spec, cli.season, cli.threads,
               cli.force, cli.no_progress,
               *cli.suite_seed ? std::optional<std::uint64_t>(cli.seed) : std::nullopt,
               cli.model_file, cli.max_memory,
               *cli.suite_shard ? std::optional<std::string>(cli.shard_text) : std::nullopt,
               *cli.suite_sim_cache ? std::optional<std::string>(cli.sim_cache) : std::nullopt);
}

// `thermo fit` with the parsed options; its exit code.
int FitVerb(const Cli& cli) {
  scenarios::FitCommandOptions fit_options;
  fit_options.threads = cli.threads;
  if (cli.fit_sim_cache) {
    if (cli.fit_sim_cache->empty()) {
      return Fail(kExitBadInput,
                  "--sim-cache: empty folder name (give a folder, or leave the option out to "
                  "simulate every room)");
    }
    fit_options.sim_cache = *cli.fit_sim_cache;
  }
  return scenarios::FitCommand(cli.train_suite, cli.test_suite, cli.out, fit_options);
}

// Runs the parsed verb; its exit code (kExitBadInput when none was parsed).
int RunVerb(const Cli& cli) {
  if (*cli.simulate) {
    return Simulate(cli.scenario, cli.out, cli.force,
                    *cli.sim_seed ? std::optional<std::uint64_t>(cli.seed) : std::nullopt,
                    cli.threads, cli.max_memory);
  }
  if (*cli.run)
    return Run(cli.dataset, cli.out, cli.variant, cli.stage_spec, cli.season, cli.remap, cli.force,
               *cli.run_seed ? unsigned(cli.seed) : 0u, cli.threads, cli.model_file);
  if (*cli.score) return Score(cli.dataset, cli.run_dir);
  if (*cli.suite) return SuiteVerb(cli);
  if (*cli.sweep) {
    scenarios::SweepOptions sweep_options = cli.sweep_options;
    sweep_options.sim_cache = cli.sweep_cache;
    sweep_options.progress = !cli.no_progress;
    if (*cli.sweep_shard) {
      scenarios::ShardSpec shard;
      std::string error;
      if (!scenarios::ParseShard(cli.sweep_shard_text, "--shard", &shard, &error))
        return Fail(kExitBadInput, error);
      sweep_options.shard = shard;
    }
    return Sweep(cli.sweep_file, cli.out, sweep_options);
  }
  if (*cli.report) {
    scenarios::ReportOptions report_options = cli.report_options;
    report_options.progress = !cli.report_quiet;
    return Report(cli.report_dir, report_options);
  }
  if (*cli.thresholds) return Thresholds(cli.inputs, cli.margins, cli.out, cli.force);
  if (*cli.check) return Check(cli.inputs, cli.thresholds_file);
  if (*cli.summarize) return Summarize(cli.inputs, cli.out, cli.partial);
  if (*cli.fit) return FitVerb(cli);
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli;
  CLI::App app{"thermo — simulation-and-validation harness for thermal 3D window analysis"};
  app.require_subcommand(1);
  // The build id names this executable; the simulation id (sim_cache.h) is
  // shared by every build that simulates rooms identically.
  app.set_version_flag("--version", std::string(hw::SoftwareVersion()) + "\nbuild " +
                                        hw::BuildId() + "\nsimulation " +
                                        scenarios::SimulationId());
  AddSimulateCommand(&app, &cli);
  AddRunCommand(&app, &cli);
  AddScoreCommand(&app, &cli);
  AddSuiteCommand(&app, &cli);
  AddSweepCommand(&app, &cli);
  AddSummarizeCommand(&app, &cli);
  AddFitCommand(&app, &cli);
  AddThresholdsCommand(&app, &cli);
  AddCheckCommand(&app, &cli);
  AddReportCommand(&app, &cli);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  int exit = 0;
  if (!CheckOutNotEmpty(cli, &exit)) return exit;
  try {
    return RunVerb(cli);
  } catch (const std::exception& e) {
    return Fail(kExitFailed, std::string("unexpected failure: ") + e.what());
  }
}
