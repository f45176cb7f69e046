// Wiring of the whole pipeline: detection (Section III), then labeling of each
// detected window (Section IV).
#include "thermo/core/pipeline.h"

#include <chrono>

#include "thermo/core/detection.h"
#include "thermo/core/labeling.h"

namespace thermo::core {

const char* ToString(WindowLabel label) {
  switch (label) {
    case WindowLabel::kClosed:
      return "closed";
    case WindowLabel::kOpen:
      return "open";
    case WindowLabel::kDamaged:
      return "damaged";
  }
  return "?";
}

bool PipelineOptions::IsValid(std::string* error) const {
  (void)error;
  return true;
}

PipelineResult RunPipeline(const ThermalCloud& cloud, const PipelineOptions& options) {
  PipelineResult result;
  std::string error;
  if (!options.IsValid(&error)) {
    result.failed_stage = "options";
    result.failure = error;
    return result;
  }
  DetectionOptions detection_options;
  detection_options.variant = options.variant;
  detection_options.season = options.season;
  detection_options.seed = options.seed;
  DetectionResult detection = DetectWindows(cloud, detection_options);
  result.walls = detection.walls;
  result.timings = detection.timings;
  result.input_points = detection.input_points;
  result.wall_points = detection.wall_points;
  result.candidate_points = detection.candidate_points;
  if (!detection.ok) {
    result.failed_stage = detection.failed_stage;
    result.failure = detection.failure;
    return result;
  }

  const auto start = std::chrono::steady_clock::now();
  LabelingOptions labeling_options;
  labeling_options.variant = options.variant;
  labeling_options.seed = options.seed;
  for (DetectedWindow& window : detection.windows) {
    LabelingResult labeled =
        LabelWindow(window.sample_points, window.sample_temperature_c, labeling_options);
    if (!labeled.ok) {
      // A window too small to label keeps its detection; its posterior stays
      // uniform so scoring counts it as uncertain rather than confident.
      window.posterior.fill(1.0 / kNumLabels);
      window.p_error = 1.0 - 1.0 / kNumLabels;
      continue;
    }
    window.label = labeled.label;
    window.posterior = labeled.posterior;
    window.energy = labeled.energy;
    window.p_error = labeled.p_error;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.timings.push_back({"labeling", seconds});
  result.windows = std::move(detection.windows);
  result.ok = true;
  return result;
}

}  // namespace thermo::core
