// Per-window temperature statistics of the TRUE windows of a simulated room,
// taken from the mapped thermal cloud the pipeline sees, on the same point set
// the labeler would get from a perfect detection: the wall filter's band
// (core::FilterWallPoints with core::WallFilterOptions, evaluated on the true
// walls and floor/ceiling heights), the points of the window's wall inside the
// true rectangle, their octree subsample of samples_per_window points (as
// core/src/window_rect.cpp hands to labeling), and the two sufficient
// statistics of the paper's energies on it (Eq. 5a–5c, DESIGN.md §8):
//   variance   Σ_j (t_j − μ)² / n
//   roughness  Σ_j d(x_j, K) / n,  d(x_j, K) = (1/K) Σ_{k ∈ kNN_K(x_j)} |t_j − t_k|
// with the K nearest spatial (3D) neighbours among the n sampled points (the
// neighbour graph labeling builds, core::BuildNeighbourGraph). For validating
// the simulator and for reports; it uses ground truth, so the pipeline never
// calls it.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"
#include "thermo/core/wall_filter.h"
#include "thermo/scenarios/ground_truth.h"

namespace thermo::scenarios {

struct WindowStatsOptions {
  // The labeler's band around each wall plane (defaults: the robust variant's).
  core::WallFilterOptions wall_filter;
  int samples_per_window = 64;  // core::PipelineOptions::samples_per_window
  int k_neighbours = 4;         // K of d(x_j, K), core::LabelingOptions::k_neighbours
  std::uint64_t seed = 0;       // octree subsample draws: seed + window index
  bool IsValid(std::string* error) const;
};

struct WindowStats {
  std::string id;
  std::string state;  // closed | open | tilted | damaged
  int points = 0;     // sampled points with a temperature (0: the window was not seen)
  double mean_c = 0.0;
  double variance_k2 = 0.0;  // Σ(t − μ)²/n
  double roughness_k = 0.0;  // Σ d(x_j, K)/n
};

// One entry per true window, in ground-truth order; a window with at most
// k_neighbours sampled points gets points = 0. Throws std::invalid_argument
// when options are invalid (the message names the option).
std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options = {});

nlohmann::json WindowStatsToJson(const std::vector<WindowStats>& stats);

}  // namespace thermo::scenarios
