// The harness's top level: simulate a room into a dataset, run the pipeline on
// a dataset, score a result against ground truth, and run a whole suite (all
// of it for every room, in parallel, then the summary). The `thermo` command
// is a thin layer over these functions.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "thermo/core/label_model.h"
#include "thermo/core/pipeline.h"
#include "thermo/hw/mapping.h"
#include "thermo/hw/sim/sim_backend.h"
#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/scoring.h"
#include "thermo/scenarios/sim_cache.h"
#include "thermo/scenarios/suite_shards.h"
#include "thermo/scenarios/window_stats.h"
#include "thermo/sim/room_spec.h"

namespace thermo::scenarios {

// "paper" | "paper-literal" | "robust" ↔ core::Variant. ParseVariant returns
// nullopt for anything else.
std::optional<core::Variant> ParseVariant(const std::string& name);
const char* ToString(core::Variant variant);

// Per-stage variants (`--stage`): a comma-separated list of STAGE=VARIANT,
// STAGE one of walls, wall_filter, threshold, clustering, window_rect
// (VARIANT paper | paper-literal | robust) or labeling (paper | paper-fitted |
// robust); the stages not named run `base`. Returns false with *error naming
// the item and the allowed values.
bool ParseStageVariants(const std::string& spec, core::Variant base, core::StageVariants* stages,
                        std::string* error);
// Every stage, in the order above: "walls=paper,wall_filter=robust,...".
std::string ToString(const core::StageVariants& stages);
// The name a run goes by in records and summaries: the variant, or with
// per-stage variants "stages:" and ToString(stages).
std::string VariantLabel(core::Variant variant, const std::optional<core::StageVariants>& stages);
// The inverse of VariantLabel; false for an unknown label.
bool ParseVariantLabel(const std::string& label, core::Variant* variant,
                       std::optional<core::StageVariants>* stages);

// Pipeline result ↔ JSON (the `thermo run` output, result.json). Window sample
// points are not stored.
nlohmann::json PipelineResultToJson(const core::PipelineResult& result);
bool PipelineResultFromJson(const nlohmann::json& json, core::PipelineResult* result,
                            std::string* error);

// The frame screening of a thermal mapping (hw::MappingResult): frames
// checked, dropped frames with reason and detail, counts per reason, and
// warnings. `thermo simulate` writes it to mapped/quality.json; `thermo run`
// reports it in result.json under quality.frames.
nlohmann::json MappingQualityToJson(const hw::MappingResult& mapping);

// Everything the simulator produced for one room, in memory.
struct SimulatedRoom {
  hw::simbackend::SimulatedRecording recording;
  hw::MappingResult mapping;
  GroundTruth truth;
};

// World → recording (scans, images, odometry) → thermal mapping → ground truth,
// the parallel parts on `threads` workers (0 = all cores); the room depends
// only on spec, never on threads. Throws std::runtime_error only when the
// simulator itself fails.
SimulatedRoom SimulateRoom(const sim::RoomSpec& spec, int threads = 0);

// Writes the dataset folder of docs/file-formats.md (raw data, calibration, mapped
// cloud, truth). Refuses a non-empty folder unless overwrite.
bool WriteSimulatedRoom(const SimulatedRoom& room, const std::filesystem::path& dir, bool overwrite,
                        std::string* error);

// The mapping truth of a simulated room, aligned with its mapped cloud.
MappingTruth MappingTruthOf(const SimulatedRoom& room);

// The simulation of a room: read from the cache folder `cache` (sim_cache.h)
// when it holds the room for this simulation id (*from_cache true), else
// simulated (and, with a cache, stored there; a cache that cannot be written
// is reported on stderr and the room goes on). An empty `cache` always
// simulates. Throws what SimulateRoom throws.
CachedRoom SimulateOrReuse(const sim::RoomSpec& spec, const std::filesystem::path& cache,
                           bool* from_cache);

struct SuiteOptions {
  core::Variant variant = core::Variant::kRobust;
  unsigned threads = 0;               // 0 = all cores
  bool force = false;                 // recompute rooms already scored in the output folder
  bool progress = true;               // a progress bar when stderr is a terminal
  std::optional<std::uint64_t> seed;  // overrides every room's seed when set
  // The pipeline's season (which temperature tail holds the windows);
  // kAuto lets the pipeline decide. Part of every room's input hash.
  core::Season season = core::Season::kAuto;
  // Per-stage variants (core::PipelineOptions::stages); part of every room's
  // input hash and of the run's name (VariantLabel).
  std::optional<core::StageVariants> stages;
  // The robust labeler's model; nullptr = DefaultLabelModel() (label_model_file.h).
  // Its LabelModelDigest is part of every room's input hash, so runs with
  // different models never keep each other's rooms.
  std::shared_ptr<const core::LogStatModel> label_model;
  // Where label_model came from, as records and summary.json name it
  // ("default" or the --model path).
  std::string label_model_file = "default";
  // The estimated memory (memory_budget.h) of every room to compute (not the
  // rooms kept from an earlier run) must fit this budget, or the suite is
  // refused as bad input before any room runs; 0 = DefaultMemoryBudget().
  // max_memory_from names the budget in the message.
  std::uint64_t max_memory_bytes = 0;
  std::string max_memory_from = "half of the physical memory; --max-memory sets it";
  // Simulated rooms are read from and stored in this folder (sim_cache.h);
  // empty = simulate every room. Results are the same either way.
  std::filesystem::path sim_cache;
  // Runs only the rooms of this shard (AssignShards over the rooms' estimated
  // ray counts) and writes no summary (`thermo summarize` builds it); unset =
  // every room, shard 0/1, with the summary.
  std::optional<ShardSpec> shard;
};

// The model a suite runs with: options.label_model, or DefaultLabelModel().
std::shared_ptr<const core::LogStatModel> SuiteLabelModel(const SuiteOptions& options);

// Runs every room of the suite (or of options.shard) and writes
// out/rooms/<room>.json, out/scenarios/<room>.yaml, out/suite.json and
// out/shards/K-of-N.json (suite_shards.h); without a shard also
// out/summary.json, out/summary.md and out/plots/. *summary is the summary,
// or with a shard the shard's manifest. Returns false with *error when the
// suite cannot run at all (*bad_input true: the suite file or a room's
// scenario does not load, the suite has no rooms, a room to compute exceeds
// the memory budget, or the same shard is already running into `out`) or a
// file cannot be written (*bad_input false); rooms whose pipeline fails are
// scored as failures, not errors, and a room whose simulation throws is
// listed in the summary's failures (and the shard manifest's) with stage
// "simulation" and gets no record. Resume: unless options.force, a room whose
// out/rooms/<room>.json is a complete record of the same record version,
// variant and input hash (RoomInputHash) is kept untouched and summarised
// from that file; every other room is computed. The kept rooms are listed on
// stderr. Every file is written atomically, so a killed run leaves complete
// records or none; at start-up only temporaries whose writer is gone
// (IsStaleTemporary) are removed, so shards of one suite may run into one
// `out` at once.
bool RunSuite(const std::filesystem::path& suite_file, const std::filesystem::path& out,
              const SuiteOptions& options, nlohmann::json* summary, std::string* error,
              bool* bad_input = nullptr);

// The options that change a room's pipeline result, as text: the record
// version, the variant (or stage variants), the season and the label model's
// digest. RoomInputHash hashes it with the room's scenario; `thermo fit` keys
// its saved windows on it.
std::string PipelineIdentity(core::Variant variant,
                             const std::optional<core::StageVariants>& stages, core::Season season,
                             const core::LogStatModel& label_model);

// The hash stored in a room record ("input_hash"): the room's effective
// scenario (suite overrides and --seed applied) and every option that changes
// its result (variant or stage variants, season, the label model's digest),
// with the record version.
std::string RoomInputHash(const sim::RoomSpec& spec, const SuiteOptions& options);

// "auto" | "heating" | "cooling" ↔ core::Season; nullopt for anything else.
std::optional<core::Season> ParseSeason(const std::string& name);
const char* ToString(core::Season season);

// What a suite summary is built from: the suite, its options as records name
// them, and every room in suite order (score, true-window statistics,
// effective scenario).
struct SuiteSummaryInput {
  std::string suite, suite_file, role, variant, software;
  nlohmann::json label_model;  // LabelModelRecord
  std::vector<RoomScore> scores;
  std::vector<std::vector<WindowStats>> window_stats;
  std::vector<sim::RoomSpec> specs;
  double total_runtime_s = 0;
};

// Builds the suite summary into *summary and writes out/summary.json,
// out/summary.md and out/plots/reliability.png; the one summary code path of
// RunSuite and SummarizeSuite. `extra` is merged into summary.json (e.g.
// missing_rooms of a partial summary).
bool WriteSuiteSummary(const SuiteSummaryInput& input, const std::filesystem::path& out,
                       const nlohmann::json& extra, nlohmann::json* summary, std::string* error);

// Writes text to file atomically: a temporary file in the same folder named
// "<file>.tmp.<TemporaryTag()>.<n>" (unique per host, process and call), then
// rename; the temporary is removed when writing fails.
bool WriteFileAtomic(const std::filesystem::path& file, const std::string& text,
                     std::string* error);

// A few lines for people: the headline metrics of a summary, the first line
// with the suite's role (RoleHeadline).
std::string SummaryText(const nlohmann::json& summary);
// "role: test — reporting only" and the like for a summary's "role" value
// (train, dev, test, shifted, other; "role: unknown" for anything else).
std::string RoleHeadline(const std::string& role);

}  // namespace thermo::scenarios
