// The whole detection and labeling pipeline of the paper (Sections III and IV)
// as one call: thermal cloud in, walls and labelled windows out, with timings
// and the first stage that failed. Each stage is also callable on its own
// through its own header; this file only wires them. The types the stages
// share are in types.h.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "thermo/core/cloud_quality.h"
#include "thermo/core/types.h"

namespace thermo::core {

struct LogStatModel;  // label_model.h

struct PipelineOptions {
  Variant variant = Variant::kRobust;
  Season season = Season::kAuto;
  unsigned seed = 0;  // for every random choice inside the pipeline (samplers, RANSAC)
  // --- Extensions (defaults as in DetectionOptions / LabelingOptions) ---
  int samples_per_window = 64;  // octree subsample per window handed to labeling
  int k_neighbours = 4;         // K of the labeling's d(x_j, K)
  // Worker threads of the parallel stages (normals, the labeling's Z
  // estimators); 0 = all cores. The result does not depend on it.
  int threads = 0;
  // When set, each stage runs its own variant and `variant` is ignored.
  std::optional<StageVariants> stages;
  // The robust labeler's model (label_model.h), shared so that copies of the
  // options do not copy it. Required when the labeling stage is
  // Labeler::kRobust (IsValid fails without one); the harness passes
  // scenarios::DefaultLabelModel() or the file of `--model`.
  std::shared_ptr<const LogStatModel> label_model;
  // Returns false and fills *error when an option is out of range or the
  // robust labeler has no label_model (delegates to DetectionOptions::IsValid
  // and LabelingOptions::IsValid of the options RunPipeline derives).
  bool IsValid(std::string* error) const;
};

struct PipelineResult {
  bool ok = false;
  std::string failed_stage;  // empty when ok
  std::string failure;       // why, in words a user can act on
  WallResult walls;
  std::vector<DetectedWindow> windows;
  std::vector<StageTiming> timings;
  std::size_t input_points = 0;
  std::size_t wall_points = 0;           // after floor/ceiling removal and the wall filter
  std::size_t candidate_points = 0;      // after the temperature threshold
  std::vector<double> wall_threshold_c;  // DetectionResult::wall_threshold_c
  Season season = Season::kHeating;      // the detection's season (DetectionResult::season)
  // The room's temperature frame the labeling used (label_context.h: season
  // sign and the room's wall-to-frame contrast).
  double frame_sign = 1.0;
  double frame_scale_k = 1.0;
  // The plausibility checks of the input cloud (cloud_quality.h).
  CloudQuality quality;
};

// Runs every stage in order. Never throws for bad input: an empty cloud, NaN
// temperatures or a failed stage give ok == false with failed_stage and failure.
PipelineResult RunPipeline(const ThermalCloud& cloud, const PipelineOptions& options);

}  // namespace thermo::core
