// Per-window temperature statistics of the TRUE windows of a simulated room,
// taken from the mapped thermal cloud the pipeline sees: the variance and the
// roughness (mean K-nearest-neighbour temperature difference, the d(x_j, K) of
// paper Eq. 5) whose separation by state the paper's energies rely on. For
// validating the simulator and for reports; it uses ground truth, so the
// pipeline never calls it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"
#include "thermo/scenarios/ground_truth.h"

namespace thermo::scenarios {

struct WindowStatsOptions {
  double plane_tolerance_m = 0.12;  // points this close to the wall plane count
  int grid = 16;                    // the rectangle is sampled on grid × grid cells
  int k_neighbours = 4;             // K of d(x_j, K)
};

struct WindowStats {
  std::string id;
  std::string state;  // closed | open | tilted | damaged
  int points = 0;     // sampled points with a temperature (0: the window was not seen)
  double mean_c = 0.0;
  double variance_k2 = 0.0;  // Σ(t − μ)²/n
  double roughness_k = 0.0;  // Σ d(x_j, K)/n
};

// One entry per true window, in ground-truth order.
std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options = {});

nlohmann::json WindowStatsToJson(const std::vector<WindowStats>& stats);

}  // namespace thermo::scenarios
