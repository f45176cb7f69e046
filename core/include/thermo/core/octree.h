// Octree subsampling (paper §III-B, last paragraph, after [7]): reduce a
// window's points to a fixed number by taking one point per occupied leaf
// voxel. The leaf size is found by bisection so that the number of occupied
// voxels is the target (or the smallest count above it, from which the target
// is drawn with the seed). A uniform grid anchored at the bounding-box minimum
// is exactly the leaf level of an octree rooted there, which is what we build.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace thermo::core {

struct OctreeSubsampleOptions {
  int target_points = 64;   // samples_per_window
  int max_bisections = 40;  // geometric bisection steps on the leaf size (stops early when exact)
  std::uint64_t seed = 0;   // draws the surplus voxels when the count cannot be hit exactly
  bool IsValid(std::string* error) const;
};

struct OctreeSubsampleResult {
  std::vector<std::uint32_t> indices;  // chosen points (into the cloud), ascending
  double voxel_size_m = 0.0;           // leaf size used (0 when every point was kept)
  std::size_t occupied_voxels = 0;     // at that size
};

// Picks min(target_points, #distinct points) of points[indices[i]], one per
// voxel: the point nearest its voxel centre (ties: the smaller index).
OctreeSubsampleResult OctreeSubsample(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<std::uint32_t>& indices,
                                      const OctreeSubsampleOptions& options);

// Number of occupied voxels of size voxel_size anchored at the bounding-box
// minimum of the selected points (exposed for tests).
std::size_t CountOccupiedVoxels(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<std::uint32_t>& indices, double voxel_size);

}  // namespace thermo::core
