// Per-window temperature statistics of the TRUE windows of a simulated room,
// taken from the mapped thermal cloud the pipeline sees, on the same point set
// the labeler would get from a perfect detection: the wall filter's band
// (core::FilterWallPoints with core::WallFilterOptions, evaluated on the true
// walls and floor/ceiling heights), the points of the window's wall inside the
// true rectangle, their octree subsample of samples_per_window points (as
// core/src/window_rect.cpp hands to labeling), and the two sufficient
// statistics of the paper's energies on it (Eq. 5a–5c, docs/z-math.md):
//   variance   Σ_j (t_j − μ)² / n
//   roughness  Σ_j d(x_j, K) / n,  d(x_j, K) = (1/K) Σ_{k ∈ kNN_K(x_j)} |t_j − t_k|
// with the K nearest spatial (3D) neighbours among the n sampled points (the
// neighbour graph labeling builds, core::BuildNeighbourGraph). For validating
// the simulator and for reports; it uses ground truth, so the pipeline never
// calls it.
//
// Forms of the roughness that separate what makes it. On a 64-point sample of
// a smooth field with a large spread, neighbours ~0.15 m apart differ by
// gradient × spacing, so the 64-point roughness also measures the gradient. Hence also:
//   roughness_full_k       the same d(x, K) over ALL band points in the
//                          rectangle (the mapped cloud's full density);
//   roughness_detrended_k  d(x, K) on the 64 sample of the residual after a
//                          least-squares quadratic in the wall-plane
//                          coordinates (1, a, b, a², ab, b²);
// and, when the mapping truth is given (simulation only), the same 64 points
// with the true field instead of the mapped temperatures (roughness_field_k,
// variance_field_k2), the true field at full density (roughness_full_field_k),
// the mapped sample with the points coloured by an image that cannot see them
// (MappingTruth::occluded) set to their true value plus the window's mean mapping
// bias (roughness_occlusion_fixed_k: what wrong-image mapping adds is
// roughness_k − roughness_occlusion_fixed_k), and the roughness of the error
// t − field alone (roughness_error_k, camera + mapping; by the triangle
// inequality |roughness_k − roughness_field_k| <= roughness_error_k).
// (MappingTruth::near_depth_edge is not used: with a 0.6° radius and a 5 cm jump
// it flags 51–64 of the 64 points of most windows — recessed glass, obliquely
// seen reveals — so it does not single out the mapping errors.)
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thermo/core/thermal_cloud.h"
#include "thermo/core/wall_filter.h"
#include "thermo/scenarios/ground_truth.h"
#include "thermo/scenarios/scoring.h"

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
  // The roughness forms of the file comment.
  int full_points = 0;                 // band points in the rectangle (full density)
  double roughness_full_k = 0.0;       // d(x, K) mean over all full_points
  double roughness_detrended_k = 0.0;  // 64 sample, residual of the quadratic fit
  double variance_detrended_k2 = 0.0;  // Σ residual²/n of that fit
  bool has_field = false;              // the fields below are set (mapping truth given)
  double variance_field_k2 = 0.0;      // true field at the sampled points
  double roughness_field_k = 0.0;
  double roughness_full_field_k = 0.0;       // true field, all full_points
  int occluded_points = 0;                   // sampled points coloured by a blind image
  double roughness_occlusion_fixed_k = 0.0;  // mapped, those set to truth + mean bias
  double roughness_error_k = 0.0;            // d(x, K) of mapped − field at the sample
};

// One entry per true window, in ground-truth order; a window with at most
// k_neighbours sampled points gets points = 0. Throws std::invalid_argument
// when options are invalid (the message names the option).
std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options = {});
// The same with the simulator's per-point truth (MappingTruthOf; aligned with the
// cloud): also fills the has_field fields. mapping_truth.true_c must have the
// cloud's size (throws std::invalid_argument otherwise); an empty occluded
// vector counts as "no point occluded".
std::vector<WindowStats> ComputeWindowStats(const core::ThermalCloud& cloud,
                                            const GroundTruth& truth,
                                            const WindowStatsOptions& options,
                                            const MappingTruth& mapping_truth);

// Per state (closed, open, tilted, damaged): the count of seen windows and the
// median of every statistic above (the summary.json `window_statistics`).
nlohmann::json WindowStatisticsByState(const std::vector<std::vector<WindowStats>>& rooms);

nlohmann::json WindowStatsToJson(const std::vector<WindowStats>& stats);

}  // namespace thermo::scenarios
