// Training windows for the label fit from a suite: simulate, detect, match to
// the truth with ScoreRoom's one-to-one IoU matching, label by the true state.
#include "thermo/scenarios/training.h"

#include <algorithm>
#include <exception>
#include <memory>

#include "thermo/base/parallel.h"
#include "thermo/core/label_context.h"
#include "thermo/hw/version.h"
#include "thermo/scenarios/scenario.h"
#include "thermo/scenarios/scoring.h"
#include "thermo/scenarios/suite_runner.h"

namespace thermo::scenarios {

std::vector<core::LabelTrainingWindow> MatchedTrainingWindows(const std::string& room,
                                                              const core::PipelineResult& result,
                                                              const GroundTruth& truth,
                                                              std::vector<std::string>* ids) {
  return MatchedTrainingWindows(room, result, truth, nullptr, ids);
}

std::vector<core::LabelTrainingWindow> MatchedTrainingWindows(const std::string& room,
                                                              const core::PipelineResult& result,
                                                              const GroundTruth& truth,
                                                              const core::ThermalCloud* cloud,
                                                              std::vector<std::string>* ids) {
  std::vector<core::LabelTrainingWindow> windows;
  // Only the window matching of ScoreRoom is used; no mapping truth needed.
  const RoomScore score = ScoreRoom(room, result, truth, MappingTruth{});
  // The same context features RunPipeline gave the labeler (no truth used):
  // one pass, the windows on a wall each other's neighbours.
  std::vector<std::array<double, core::kNumContextFeatures>> context;
  core::ContextFrame frame;
  if (cloud != nullptr) {
    context = core::DetectedWindowsContextFeatures(*cloud, result.walls, result.windows,
                                                   result.season, &frame);
  }
  for (const WindowOutcome& outcome : score.window_outcomes) {
    if (outcome.detected < 0 || outcome.detected >= static_cast<int>(result.windows.size())) {
      continue;
    }
    const core::DetectedWindow& detected = result.windows[outcome.detected];
    core::LabelTrainingWindow window;
    window.points = detected.sample_points;
    window.temperature_c = detected.sample_temperature_c;
    window.label = static_cast<core::WindowLabel>(TrueLabelIndex(outcome.state));
    if (cloud != nullptr) {
      window.context = context[static_cast<std::size_t>(outcome.detected)];
      window.frame = frame;
    }
    windows.push_back(std::move(window));
    if (ids != nullptr) ids->push_back(room + "/" + outcome.id);
  }
  return windows;
}

namespace {

// The pipeline ExtractTrainingWindows runs on every room (seeded with the
// room's seed). The training windows come from the detection; the labeling
// stage runs with the default model (its labels are not part of a training
// window).
core::PipelineOptions TrainingPipeline(const TrainingOptions& options) {
  core::PipelineOptions pipeline;
  pipeline.variant = options.variant;
  pipeline.label_model = SuiteLabelModel(SuiteOptions{});
  return pipeline;
}

}  // namespace

std::string TrainingPipelineIdentity(const TrainingOptions& options) {
  const core::PipelineOptions pipeline = TrainingPipeline(options);
  return PipelineIdentity(pipeline.variant, pipeline.stages, pipeline.season,
                          *pipeline.label_model) +
         " software " + hw::SoftwareVersion() + " build " + hw::BuildId();
}

bool ExtractTrainingWindows(const std::filesystem::path& suite_file,
                            const std::filesystem::path& generated_dir,
                            const TrainingOptions& options, TrainingSet* set, std::string* error) {
  SuiteSpec suite;
  if (!LoadSuite(suite_file, &suite, error)) return false;
  std::vector<SuiteRoom> rooms;
  if (!ExpandSuite(suite, generated_dir, &rooms, error)) return false;
  if (rooms.empty()) {
    *error = suite_file.string() + ": the suite has no rooms (add `rooms:` or `generate:`)";
    return false;
  }
  const std::size_t count = rooms.size();
  const core::PipelineOptions room_pipeline = TrainingPipeline(options);
  std::vector<std::vector<core::LabelTrainingWindow>> windows(count);
  std::vector<std::vector<std::string>> ids(count);
  std::vector<TrainingRoom> info(count);
  // Each room is independent and writes only its own slots, so the order of
  // the result is the suite's whatever the thread count.
  auto work = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      const sim::RoomSpec& spec = rooms[i].spec;
      info[i].room = spec.name;
      try {
        bool from_cache = false;
        const CachedRoom simulated = SimulateOrReuse(spec, options.sim_cache, &from_cache);
        core::PipelineOptions pipeline = room_pipeline;
        pipeline.seed = static_cast<unsigned>(spec.seed);
        const core::PipelineResult result = core::RunPipeline(simulated.cloud, pipeline);
        info[i].true_windows = static_cast<int>(simulated.truth.windows.size());
        info[i].detected_windows = static_cast<int>(result.windows.size());
        if (!result.ok) info[i].failure = result.failed_stage + ": " + result.failure;
        windows[i] =
            MatchedTrainingWindows(spec.name, result, simulated.truth, &simulated.cloud, &ids[i]);
        info[i].matched_windows = static_cast<int>(windows[i].size());
      } catch (const std::exception& exception) {
        info[i].failure = std::string("simulation: ") + exception.what();
      }
    }
  };
  base::ParallelFor(count, 1, static_cast<int>(options.threads), work);

  *set = TrainingSet{};
  set->rooms = std::move(info);
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = 0; j < windows[i].size(); ++j) {
      set->windows.push_back(std::move(windows[i][j]));
      set->window_ids.push_back(std::move(ids[i][j]));
    }
  }
  return true;
}

}  // namespace thermo::scenarios
