// Labelled training windows for the label fit (core/label_fit.h) from a
// suite: every room is simulated in memory (SimulateRoom), the
// pipeline detects its windows, and each detected window matched one-to-one to
// a true window (ScoreRoom's greedy matching, IoU on the wall plane ≥ 0.5)
// becomes one LabelTrainingWindow with the true state as its label (tilted →
// open, TrueLabelIndex).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "thermo/core/label_fit.h"
#include "thermo/core/pipeline.h"
#include "thermo/core/thermal_cloud.h"
#include "thermo/scenarios/ground_truth.h"

namespace thermo::scenarios {

struct TrainingOptions {
  core::Variant variant = core::Variant::kRobust;  // pipeline variant used for detection
  unsigned threads = 0;                            // rooms in parallel; 0 = all cores
  // Simulated rooms are read from and stored in this folder (sim_cache.h,
  // `thermo fit --sim-cache`); empty: every room is simulated. The windows do
  // not depend on it.
  std::filesystem::path sim_cache;
};

// What one room contributed.
struct TrainingRoom {
  std::string room;
  int true_windows = 0;
  int detected_windows = 0;
  int matched_windows = 0;
  std::string failure;  // pipeline or simulator failure, empty when it ran
};

struct TrainingSet {
  std::vector<core::LabelTrainingWindow> windows;
  std::vector<std::string> window_ids;  // "<room>/<true window id>", parallel to windows
  std::vector<TrainingRoom> rooms;      // in suite order
};

// The matched detected windows of one pipeline result, labelled by the truth,
// in true-window order. ids (optional) receives "<room>/<window id>".
std::vector<core::LabelTrainingWindow> MatchedTrainingWindows(const std::string& room,
                                                              const core::PipelineResult& result,
                                                              const GroundTruth& truth,
                                                              std::vector<std::string>* ids);

// The same, with each window's context features (core/label_context.h)
// computed from `cloud`, the cloud the pipeline ran on (nullptr: none).
std::vector<core::LabelTrainingWindow> MatchedTrainingWindows(const std::string& room,
                                                              const core::PipelineResult& result,
                                                              const GroundTruth& truth,
                                                              const core::ThermalCloud* cloud,
                                                              std::vector<std::string>* ids);

// The identity of the pipeline ExtractTrainingWindows runs with `options`:
// PipelineIdentity of its options (variant, season, the default label model),
// the software version and the build (hw::BuildId). Windows extracted under
// another identity may differ.
std::string TrainingPipelineIdentity(const TrainingOptions& options);

// Expands the suite (generated rooms written to generated_dir), simulates and
// runs every room (rooms in parallel; the result does not depend on threads)
// and collects the matched windows in suite order. Returns false with *error
// when the suite cannot be loaded or expanded; failing rooms are recorded in
// TrainingSet::rooms, not errors.
bool ExtractTrainingWindows(const std::filesystem::path& suite_file,
                            const std::filesystem::path& generated_dir,
                            const TrainingOptions& options, TrainingSet* set, std::string* error);

}  // namespace thermo::scenarios
