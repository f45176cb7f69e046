// Wiring of the whole pipeline: detection (Section III), then labeling of each
// detected window (Section IV).
#include "thermo/core/pipeline.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "thermo/core/cloud_quality.h"
#include "thermo/core/detection.h"
#include "thermo/core/label_context.h"
#include "thermo/core/label_training.h"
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

StageVariants StageVariants::Of(Variant variant) {
  StageVariants stages;
  stages.walls = stages.wall_filter = stages.threshold = stages.clustering = stages.window_rect =
      variant;
  stages.labeling = variant == Variant::kRobust ? Labeler::kRobust : Labeler::kPaper;
  return stages;
}

namespace {

StageVariants StagesOf(const PipelineOptions& options) {
  return options.stages ? *options.stages : StageVariants::Of(options.variant);
}

// The detection and labeling options RunPipeline derives from options.
DetectionOptions DetectionOptionsOf(const PipelineOptions& options) {
  const StageVariants stages = StagesOf(options);
  DetectionOptions detection_options;
  detection_options.variant = options.variant;
  detection_options.per_stage_variants = true;
  detection_options.walls.variant = stages.walls;
  detection_options.wall_filter.variant = stages.wall_filter;
  detection_options.threshold.variant = stages.threshold;
  detection_options.clustering.variant = stages.clustering;
  detection_options.window_rect.variant = stages.window_rect;
  detection_options.season = options.season;
  detection_options.seed = options.seed;
  detection_options.samples_per_window = options.samples_per_window;
  detection_options.threads = options.threads;
  return detection_options;
}

LabelingOptions LabelingOptionsOf(const PipelineOptions& options) {
  LabelingOptions labeling_options;
  switch (StagesOf(options).labeling) {
    case Labeler::kPaper:
      labeling_options.variant = Variant::kPaper;
      break;
    case Labeler::kPaperFitted:
      labeling_options.variant = Variant::kRobust;
      labeling_options.robust_energy = RobustEnergy::kTableTwo;
      labeling_options = WithFittedParams(labeling_options, FittedTableTwoLabelParams());
      break;
    case Labeler::kRobust:
      labeling_options.variant = Variant::kRobust;
      if (options.label_model) labeling_options.model = *options.label_model;
      break;
  }
  labeling_options.seed = options.seed;
  labeling_options.k_neighbours = options.k_neighbours;
  labeling_options.threads =
      options.threads > 0 ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return labeling_options;
}

}  // namespace

bool PipelineOptions::IsValid(std::string* error) const {
  const auto known = [](Variant v) {
    return v == Variant::kPaper || v == Variant::kRobust || v == Variant::kPaperLiteral;
  };
  if (!known(variant)) {
    if (error) *error = "variant must be paper, paper-literal or robust";
    return false;
  }
  if (stages) {
    for (const Variant v : {stages->walls, stages->wall_filter, stages->threshold,
                            stages->clustering, stages->window_rect})
      if (!known(v)) {
        if (error) *error = "stage variants must be paper, paper-literal or robust";
        return false;
      }
    if (stages->labeling != Labeler::kPaper && stages->labeling != Labeler::kPaperFitted &&
        stages->labeling != Labeler::kRobust) {
      if (error) *error = "the labeler must be paper, paper-fitted or robust";
      return false;
    }
  }
  if (season != Season::kAuto && season != Season::kHeating && season != Season::kCooling) {
    if (error) *error = "season must be auto, heating or cooling";
    return false;
  }
  if (threads < 0) {
    if (error) *error = "threads must be >= 0 (0 = all cores), is " + std::to_string(threads);
    return false;
  }
  if (StagesOf(*this).labeling == Labeler::kRobust && !label_model) {
    if (error) {
      *error =
          "label_model: the robust labeler needs a model (none given; the harness passes "
          "models/label_model.json or the file of --model)";
    }
    return false;
  }
  return DetectionOptionsOf(*this).IsValid(error) && LabelingOptionsOf(*this).IsValid(error);
}

PipelineResult RunPipeline(const ThermalCloud& cloud, const PipelineOptions& options) {
  PipelineResult result;
  std::string error;
  if (!options.IsValid(&error)) {
    result.failed_stage = "options";
    result.failure = error;
    return result;
  }
  // Implausible input first: a cloud not in metres is refused, range outliers
  // are dropped (a clean cloud runs as given).
  ThermalCloud screened;
  if (!ScreenCloud(cloud, &screened, &result.quality, &error)) {
    result.failed_stage = "input";
    result.failure = error;
    return result;
  }
  const ThermalCloud& input = result.quality.range_outliers > 0 ? screened : cloud;
  DetectionResult detection = DetectWindows(input, DetectionOptionsOf(options));
  result.walls = detection.walls;
  result.timings = detection.timings;
  result.input_points = detection.input_points;
  result.wall_points = detection.wall_points;
  result.candidate_points = detection.candidate_points;
  result.wall_threshold_c = detection.wall_threshold_c;
  if (!detection.ok) {
    result.failed_stage = detection.failed_stage;
    result.failure = detection.failure;
    return result;
  }

  const auto start = std::chrono::steady_clock::now();
  const LabelingOptions labeling_options = LabelingOptionsOf(options);
  // The windows' surroundings (wall, strip below, rows; label_context.h), all
  // in one pass over the cloud.
  // The features and the samples are in the room's frame (season sign, the
  // room's own temperature scale).
  ContextFrame frame;
  const std::vector<std::array<double, kNumContextFeatures>> context_features =
      DetectedWindowsContextFeatures(input, detection.walls, detection.windows, detection.season,
                                     &frame);
  result.season = detection.season;
  result.frame_sign = frame.sign;
  result.frame_scale_k = frame.scale_k;
  for (std::size_t w = 0; w < detection.windows.size(); ++w) {
    DetectedWindow& window = detection.windows[w];
    LabelingResult labeled = LabelWindow(window.sample_points, window.sample_temperature_c,
                                         context_features[w], frame, labeling_options);
    if (!labeled.ok) {
      // A window too small to label keeps its detection; its posterior stays
      // uniform so scoring counts it as uncertain rather than confident.
      window.posterior.fill(1.0 / kNumLabels);
      window.p_error = 1.0 - 1.0 / kNumLabels;
      window.labeled = false;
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
