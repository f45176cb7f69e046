// A thin nanoflann (1.4.3) kd-tree over a contiguous array of 3D points, shared
// by the normal estimation and the Euclidean clustering stages. The tree keeps a
// reference to the points: they must outlive it and must not move.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <nanoflann.hpp>
#include <utility>
#include <vector>

namespace thermo::core {

// nanoflann dataset adaptor over std::vector<Eigen::Vector3f>.
struct PointArrayAdaptor {
  const std::vector<Eigen::Vector3f>* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t index, std::size_t dim) const { return (*points)[index][dim]; }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*bbox*/) const {
    return false;  // let nanoflann compute it
  }
};

// Static 3D kd-tree with float coordinates and 32-bit indices into the array.
class KdTree3f {
 public:
  using Index = std::uint32_t;
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointArrayAdaptor>,
                                          PointArrayAdaptor, 3, Index>;

  // Builds the tree. Precondition: points.size() < 2^32, all coordinates finite.
  explicit KdTree3f(const std::vector<Eigen::Vector3f>& points, std::size_t leaf_max_size = 16)
      : adaptor_{&points},
        tree_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_max_size)) {}

  // The k nearest neighbours of query (including a point equal to the query),
  // nearest first; returns how many were found (< k only for tiny arrays).
  std::size_t Knn(const Eigen::Vector3f& query, std::size_t k, Index* indices,
                  float* squared_distances) const {
    return tree_.knnSearch(query.data(), k, indices, squared_distances);
  }

  // Every point within radius of query (unsorted) into *matches.
  std::size_t Radius(const Eigen::Vector3f& query, float radius,
                     std::vector<std::pair<Index, float>>* matches) const {
    return tree_.radiusSearch(query.data(), radius * radius, *matches,
                              nanoflann::SearchParams(32, 0.0f, false));
  }

 private:
  PointArrayAdaptor adaptor_;
  Tree tree_;
};

}  // namespace thermo::core
