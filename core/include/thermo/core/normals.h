// Stage 1a of the paper's pre-processing (§III-A-1): a surface normal per point
// by principal component analysis over its k nearest neighbours, found with a
// nanoflann kd-tree.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace thermo::core {

struct NormalOptions {
  int k_neighbours = 12;  // neighbourhood size of the PCA, including the point itself
  int threads = 0;        // 0 = hardware concurrency; results do not depend on it
  bool IsValid(std::string* error) const;
};

struct NormalResult {
  // Unit normal per input point, oriented towards the origin (the first
  // scanner); (0, 0, 0) where the neighbourhood is degenerate (all points equal).
  std::vector<Eigen::Vector3f> normals;
  // Surface variation λ0 / (λ0 + λ1 + λ2) of the neighbourhood, 0 = flat.
  std::vector<float> curvature;
};

// Estimates one normal per point. Precondition: every coordinate finite and
// points.size() >= 3; fewer points give zero normals.
NormalResult EstimateNormals(const std::vector<Eigen::Vector3f>& points,
                             const NormalOptions& options);

}  // namespace thermo::core
