// PCA normals over k nearest neighbours (paper §III-A-1 needs a normal per
// point to drop the floor and the ceiling).
#include "thermo/core/normals.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "thermo/base/parallel.h"
#include "thermo/core/kdtree.h"

namespace thermo::core {

bool NormalOptions::IsValid(std::string* error) const {
  if (k_neighbours < 3 || k_neighbours > 256) {
    if (error)
      *error = "normals.k_neighbours must be in [3, 256], got " + std::to_string(k_neighbours);
    return false;
  }
  return true;
}

NormalResult EstimateNormals(const std::vector<Eigen::Vector3f>& points,
                             const NormalOptions& options) {
  NormalResult result;
  result.normals.assign(points.size(), Eigen::Vector3f::Zero());
  result.curvature.assign(points.size(), 1.0f);
  if (points.size() < 3) return result;
  const KdTree3f tree(points);
  const std::size_t k = std::min<std::size_t>(options.k_neighbours, points.size());
  // Fixed chunks of points; every point writes only its own normal.
  base::ParallelFor(points.size(), 2048, options.threads, [&](std::size_t begin, std::size_t end) {
    std::vector<KdTree3f::Index> neighbours(k);
    std::vector<float> squared_distances(k);
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t found = tree.Knn(points[i], k, neighbours.data(), squared_distances.data());
      // Covariance about the neighbourhood mean, in double and relative to the
      // query point to keep precision far from the origin.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < found; ++j)
        mean += (points[neighbours[j]] - points[i]).cast<double>();
      mean /= static_cast<double>(found);
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (std::size_t j = 0; j < found; ++j) {
        const Eigen::Vector3d d = (points[neighbours[j]] - points[i]).cast<double>() - mean;
        covariance += d * d.transpose();
      }
      const double trace = covariance.trace();
      if (!(trace > 0.0)) continue;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(covariance);
      Eigen::Vector3d normal = solver.eigenvectors().col(0);  // smallest eigenvalue
      if (!normal.allFinite() || normal.norm() < 0.5) continue;
      normal.normalize();
      if (normal.dot(points[i].cast<double>()) > 0.0) normal = -normal;  // face the origin
      result.normals[i] = normal.cast<float>();
      result.curvature[i] = static_cast<float>(std::max(0.0, solver.eigenvalues()(0)) / trace);
    }
  });
  return result;
}

}  // namespace thermo::core
