// Window detection of the paper's Section III as one call: normals and
// floor/ceiling removal, projection to the floor plane, wall detection
// (Algorithm 1 or robust), wall filter, temperature threshold, clustering
// (Algorithm 2 or kd-tree), window rectangles and octree subsampling. The
// per-stage functions have their own headers; this one wires them.
#pragma once

#include <string>
#include <vector>

#include "thermo/core/pipeline.h"
#include "thermo/core/thermal_cloud.h"

namespace thermo::core {

struct DetectionOptions {
  Variant variant = Variant::kRobust;
  Season season = Season::kAuto;
  unsigned seed = 0;
  int samples_per_window = 64;  // octree subsample size handed to labeling
  bool IsValid(std::string* error) const;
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
};

// Never throws for bad input (empty cloud, all-NaN temperatures, degenerate
// geometry): returns ok == false naming the failing stage and the reason.
DetectionResult DetectWindows(const ThermalCloud& cloud, const DetectionOptions& options);

}  // namespace thermo::core
