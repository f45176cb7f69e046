// Candidate clustering: the paper's Algorithm 2 and kd-tree Euclidean
// connected components.
#include "thermo/core/clustering.h"

#include <algorithm>

#include "thermo/core/kdtree.h"

namespace thermo::core {

bool ClusteringOptions::IsValid(std::string* error) const {
  if (!(tolerance_m > 0.0) || min_points < 1) {
    if (error) *error = "clustering: tolerance_m must be > 0 and min_points >= 1";
    return false;
  }
  return true;
}

namespace {

void DropSmall(std::size_t min_points, ClusteringResult* result) {
  std::vector<std::vector<std::uint32_t>> kept;
  for (auto& cluster : result->clusters) {
    if (cluster.size() >= min_points) {
      kept.push_back(std::move(cluster));
    } else {
      ++result->dropped_clusters;
    }
  }
  result->clusters = std::move(kept);
}

}  // namespace

ClusteringResult ClusterAlgorithm2(const std::vector<Eigen::Vector3f>& points,
                                   const std::vector<std::uint32_t>& indices,
                                   const ClusteringOptions& options) {
  ClusteringResult result;
  if (indices.size() > options.paper_max_points) {
    result.failure = "Algorithm 2 is O(n^2) and " + std::to_string(indices.size()) +
                     " candidates exceed clustering.paper_max_points (" +
                     std::to_string(options.paper_max_points) +
                     "); use the robust (kd-tree) clustering";
    return result;
  }
  const float eps2 = static_cast<float>(options.tolerance_m * options.tolerance_m);
  for (const std::uint32_t i : indices) {
    const Eigen::Vector3f& p = points[i];
    bool placed = false;
    for (auto& cluster : result.clusters) {
      for (const std::uint32_t j : cluster) {
        if ((p - points[j]).squaredNorm() <= eps2) {
          placed = true;  // add p_i to S_a and break out of both loops
          break;
        }
      }
      if (placed) {
        cluster.push_back(i);
        break;
      }
    }
    if (!placed) result.clusters.push_back({i});  // create S_n = {p_i}
  }
  DropSmall(options.min_points, &result);
  result.ok = true;
  return result;
}

ClusteringResult ClusterEuclidean(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<std::uint32_t>& indices,
                                  const ClusteringOptions& options) {
  ClusteringResult result;
  std::vector<std::uint32_t> sorted = indices;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::vector<Eigen::Vector3f> subset(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) subset[i] = points[sorted[i]];
  const KdTree3f tree(subset);
  std::vector<char> visited(subset.size(), 0);
  std::vector<std::pair<KdTree3f::Index, float>> matches;
  std::vector<std::uint32_t> queue;
  const float radius = static_cast<float>(options.tolerance_m);
  for (std::size_t seed = 0; seed < subset.size(); ++seed) {
    if (visited[seed]) continue;
    visited[seed] = 1;
    queue.assign(1, static_cast<std::uint32_t>(seed));
    for (std::size_t head = 0; head < queue.size(); ++head) {
      matches.clear();
      tree.Radius(subset[queue[head]], radius, &matches);
      for (const auto& [neighbour, distance] : matches) {
        (void)distance;
        if (visited[neighbour]) continue;
        visited[neighbour] = 1;
        queue.push_back(neighbour);
      }
    }
    std::sort(queue.begin(), queue.end());
    std::vector<std::uint32_t> cluster(queue.size());
    for (std::size_t i = 0; i < queue.size(); ++i) cluster[i] = sorted[queue[i]];
    result.clusters.push_back(std::move(cluster));
  }
  DropSmall(options.min_points, &result);
  result.ok = true;
  return result;
}

ClusteringResult ClusterPoints(const std::vector<Eigen::Vector3f>& points,
                               const std::vector<std::uint32_t>& indices,
                               const ClusteringOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    ClusteringResult result;
    result.failure = error;
    return result;
  }
  return options.variant == Variant::kPaper ? ClusterAlgorithm2(points, indices, options)
                                            : ClusterEuclidean(points, indices, options);
}

}  // namespace thermo::core
