// Stage 6 (paper §III-B): spatial clustering of the window candidates.
//  - ClusterAlgorithm2: the paper's Algorithm 2 as written — each point joins
//    the first existing cluster holding a point within ε, else starts a new
//    one; clusters never merge, so the result depends on the point order, and
//    the cost is O(n²) in the worst case.
//  - ClusterEuclidean (the robust default): connected components of the
//    ε-neighbourhood graph (PCL EuclideanClusterExtraction semantics, order
//    independent) on a grid of ε/2 cells: a cell's points are connected
//    outright, and neighbouring cells (up to 2 apart) are joined when any pair
//    is within ε, nearest offsets first, skipping pairs already joined. Same
//    result as ClusterEuclideanKdTree, but its cost does not grow with the
//    number of points per ε-ball (the kd-tree breadth-first search visits
//    every neighbour of every point: 416 s for the window of a 16 M-point
//    scan on the shared machine).
//  - ClusterEuclideanKdTree: the same components by breadth-first search with
//    nanoflann radius queries (PCL's method).
// Both drop clusters with fewer than min_points points afterwards.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/types.h"

namespace thermo::core {

struct ClusteringOptions {
  Variant variant = Variant::kRobust;  // kPaper = Algorithm 2, kRobust = Euclidean components
  double tolerance_m = 0.08;           // ε: neighbour distance
  std::size_t min_points = 30;         // smaller clusters are dropped ("final filtering")
  // Algorithm 2 is quadratic; above this many candidates it refuses (ok == false)
  // instead of running for hours. Use the kd-tree variant for such inputs.
  std::size_t paper_max_points = 200000;
  bool IsValid(std::string* error) const;
};

struct ClusteringResult {
  bool ok = false;
  std::string failure;
  // Each cluster: indices into the cloud. Euclidean: members ascending and
  // clusters ordered by their smallest member; Algorithm 2: arrival order.
  std::vector<std::vector<std::uint32_t>> clusters;
  std::size_t dropped_clusters = 0;  // below min_points
};

// Clusters points[indices[i]]; dispatches on options.variant.
ClusteringResult ClusterPoints(const std::vector<Eigen::Vector3f>& points,
                               const std::vector<std::uint32_t>& indices,
                               const ClusteringOptions& options);

// Paper Algorithm 2, visiting indices in the given order.
ClusteringResult ClusterAlgorithm2(const std::vector<Eigen::Vector3f>& points,
                                   const std::vector<std::uint32_t>& indices,
                                   const ClusteringOptions& options);

// Euclidean connected components on the ε/2 grid (see above).
ClusteringResult ClusterEuclidean(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<std::uint32_t>& indices,
                                  const ClusteringOptions& options);

// Euclidean connected components by kd-tree breadth-first search.
ClusteringResult ClusterEuclideanKdTree(const std::vector<Eigen::Vector3f>& points,
                                        const std::vector<std::uint32_t>& indices,
                                        const ClusteringOptions& options);

}  // namespace thermo::core
