// Window detection of the paper's Section III as one call: normals and
// floor/ceiling removal, projection to the floor plane, wall detection
// (Algorithm 1 or robust), wall filter, temperature threshold, clustering
// (Algorithm 2 or kd-tree), window rectangles and octree subsampling. The
// per-stage functions have their own headers; this one wires them.
#pragma once

#include <string>
#include <vector>

#include "thermo/core/clustering.h"
#include "thermo/core/floor_ceiling.h"
#include "thermo/core/normals.h"
#include "thermo/core/thermal_cloud.h"
#include "thermo/core/threshold.h"
#include "thermo/core/types.h"
#include "thermo/core/wall_filter.h"
#include "thermo/core/walls.h"
#include "thermo/core/window_rect.h"

namespace thermo::core {

struct DetectionOptions {
  Variant variant = Variant::kRobust;
  Season season = Season::kAuto;
  unsigned seed = 0;
  int samples_per_window = 64;  // octree subsample size handed to labeling
  bool IsValid(std::string* error) const;

  // --- Extensions (defaults documented in each stage's header) ---
  // Worker threads for the parallel stages (0 = hardware concurrency); the
  // result does not depend on it.
  int threads = 0;
  // Fewer input points than this: failed_stage "input".
  std::size_t min_points = 500;
  // Per-stage options. DetectWindows overwrites the threshold's season, the
  // subsample size and seed and the normals' threads from the fields above,
  // and each stage's variant from `variant` unless per_stage_variants is true,
  // in which case each stage keeps its own (kPaperLiteral is kPaper in the
  // stages after the wall filter).
  bool per_stage_variants = false;
  // Robust threshold with Season::kAuto: the season is voted by the openings'
  // wall points (SeasonFromOpenings, opening.h) before the threshold;
  // undecided (no opening with a contrast) falls back to the threshold's tail
  // count.
  bool season_from_openings = true;
  NormalOptions normals;
  FloorCeilingOptions floor_ceiling;
  WallDetectionOptions walls;
  WallFilterOptions wall_filter;
  ThresholdOptions threshold;
  ClusteringOptions clustering;
  WindowRectOptions window_rect;
};

struct DetectionResult {
  bool ok = false;
  std::string failed_stage;  // empty when ok
  std::string failure;
  WallResult walls;
  std::vector<DetectedWindow> windows;  // labels not yet set
  std::vector<StageTiming> timings;
  std::size_t input_points = 0;
  std::size_t wall_points = 0;
  std::size_t candidate_points = 0;
  Season season = Season::kHeating;  // the season the threshold used (kAuto resolved)
  // Per wall, the temperature (°C) a candidate had to be below (heating) or
  // above (cooling); empty when the threshold stage did not run.
  std::vector<double> wall_threshold_c;
};

// Never throws for bad input (empty cloud, all-NaN temperatures, degenerate
// geometry): returns ok == false naming the failing stage and the reason.
DetectionResult DetectWindows(const ThermalCloud& cloud, const DetectionOptions& options);

}  // namespace thermo::core
