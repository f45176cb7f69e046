// Point-to-plane ICP registration of the stations (registration.h).
#include "thermo/hw/registration.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <nanoflann.hpp>
#include <tuple>

#include "thermo/base/parallel.h"

namespace thermo::hw {

namespace {

struct PointSet {
  std::vector<Eigen::Vector3d> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return points[i][static_cast<int>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// Sums of the linearized point-to-plane normal equations over correspondences.
struct NormalEquations {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  double sum_sq = 0.0;
  std::size_t count = 0;
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointSet>,
                                                   PointSet, 3>;

// One point per occupied voxel (the first in input order): deterministic thinning.
std::vector<Eigen::Vector3d> VoxelThin(const std::vector<Eigen::Vector3d>& points, double voxel) {
  std::map<std::tuple<long long, long long, long long>, std::size_t> seen;
  std::vector<Eigen::Vector3d> thinned;
  for (const Eigen::Vector3d& p : points) {
    const auto key = std::make_tuple(static_cast<long long>(std::floor(p.x() / voxel)),
                                     static_cast<long long>(std::floor(p.y() / voxel)),
                                     static_cast<long long>(std::floor(p.z() / voxel)));
    if (seen.emplace(key, thinned.size()).second) thinned.push_back(p);
  }
  return thinned;
}

Eigen::Isometry3d ExpSe3(const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.head<3>();
  if (w.norm() > 0) T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  T.translation() = xi.tail<3>();
  return T;
}

// Station s's scan points at least min_range_m from the scanner, voxel-thinned.
std::vector<Eigen::Vector3d> StationPoints(const Dataset& dataset, std::size_t s,
                                           const RegistrationOptions& options) {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3f& p : dataset.stations[s].scan.points_scanner)
    if (p.norm() >= options.min_range_m) points.push_back(p.cast<double>());
  return VoxelThin(points, options.voxel_m);
}

// PCA normals of the target points from their k nearest neighbours; planar 1
// where the neighbourhood is planar enough to trust its normal.
struct TargetNormals {
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::uint8_t> planar;
};

TargetNormals EstimateNormals(const KdTree& tree, const PointSet& target, std::size_t k,
                              int threads) {
  TargetNormals result{std::vector<Eigen::Vector3d>(target.points.size(), Eigen::Vector3d::Zero()),
                       std::vector<std::uint8_t>(target.points.size(), 0)};
  base::ParallelFor(target.points.size(), 2048, threads, [&](std::size_t begin, std::size_t end) {
    std::vector<unsigned int> indices(k);
    std::vector<double> distances(k);
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t found =
          tree.knnSearch(target.points[i].data(), k, indices.data(), distances.data());
      if (found < 3) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < found; ++j) mean += target.points[indices[j]];
      mean /= static_cast<double>(found);
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (std::size_t j = 0; j < found; ++j) {
        const Eigen::Vector3d d = target.points[indices[j]] - mean;
        covariance += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
      // Planar enough: the smallest spread well below the middle one.
      if (solver.eigenvalues()[0] > 0.1 * solver.eigenvalues()[1]) continue;
      result.normals[i] = solver.eigenvectors().col(0);
      result.planar[i] = 1;
    }
  });
  return result;
}

// Normal equations of the linearized point-to-plane error of the source
// points under T_data_scanner against their nearest planar target point
// within max_distance: sums over fixed chunks, added in chunk order.
NormalEquations PointToPlaneSums(const KdTree& tree, const PointSet& target,
                                 const TargetNormals& normals,
                                 const std::vector<Eigen::Vector3d>& source,
                                 const Eigen::Isometry3d& T_data_scanner, double max_distance,
                                 int threads) {
  const std::size_t chunk = 4096;
  return base::ParallelReduce(
      source.size(), chunk, threads, NormalEquations{},
      [&](std::size_t begin, std::size_t end) {
        NormalEquations part;
        for (std::size_t i = begin; i < end; ++i) {
          const Eigen::Vector3d p = T_data_scanner * source[i];
          unsigned int index = 0;
          double distance_sq = 0;
          if (tree.knnSearch(p.data(), 1, &index, &distance_sq) != 1) continue;
          if (!normals.planar[index] || distance_sq > max_distance * max_distance) continue;
          const Eigen::Vector3d& n = normals.normals[index];
          const double r = n.dot(p - target.points[index]);
          Eigen::Matrix<double, 6, 1> J;
          J.head<3>() = p.cross(n);
          J.tail<3>() = n;
          part.A += J * J.transpose();
          part.b -= J * r;
          part.sum_sq += r * r;
          ++part.count;
        }
        return part;
      },
      [](NormalEquations total, const NormalEquations& part) {
        total.A += part.A;
        total.b += part.b;
        total.sum_sq += part.sum_sq;
        total.count += part.count;
        return total;
      });
}

// Point-to-plane ICP of station s's source points against the target (with
// its tree and normals), from the station's odometry pose into *reg; the
// correspondence gate shrinks from initial to final over the first half of
// the iterations. "" on success, else RegisterStations' failure message.
std::string IcpStation(const Dataset& dataset, std::size_t s,
                       const std::vector<Eigen::Vector3d>& source, const KdTree& tree,
                       const PointSet& target, const TargetNormals& normals,
                       const RegistrationOptions& options, StationRegistration* reg) {
  reg->T_data_scanner = dataset.stations[s].T_data_scanner;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const double shrink = options.max_iterations > 1
                              ? std::min(1.0, iteration / (0.5 * options.max_iterations))
                              : 1.0;
    const double max_distance =
        options.initial_correspondence_m *
        std::pow(options.final_correspondence_m / options.initial_correspondence_m, shrink);
    const NormalEquations sums = PointToPlaneSums(
        tree, target, normals, source, reg->T_data_scanner, max_distance, options.threads);
    reg->iterations = iteration + 1;
    reg->correspondences = sums.count;
    if (sums.count < 50)
      return "RegisterStations: station " + std::to_string(s) + " has only " +
             std::to_string(sums.count) +
             " point-to-plane correspondences with the stations before it (odometry "
             "too far off, or no overlap)";
    reg->rms_m = std::sqrt(sums.sum_sq / static_cast<double>(sums.count));
    const Eigen::Matrix<double, 6, 1> xi = sums.A.ldlt().solve(sums.b);
    if (!xi.allFinite())
      return "RegisterStations: station " + std::to_string(s) +
             ": degenerate geometry (the ICP system is singular)";
    reg->T_data_scanner = ExpSe3(xi) * reg->T_data_scanner;
    // Orthonormalize against drift.
    const Eigen::Quaterniond q(reg->T_data_scanner.linear());
    reg->T_data_scanner.linear() = q.normalized().toRotationMatrix();
    const double motion = xi.tail<3>().norm() + xi.head<3>().norm() * 10.0;
    if (shrink >= 1.0 && motion < options.convergence_m) {
      reg->converged = true;
      break;
    }
  }
  return "";
}

}  // namespace

RegistrationResult RegisterStations(const Dataset& dataset, const RegistrationOptions& options) {
  RegistrationResult result;
  if (dataset.stations.empty()) {
    result.failure = "RegisterStations: the dataset has no stations";
    return result;
  }
  if (!(options.voxel_m > 0) || !(options.final_correspondence_m > 0) ||
      options.initial_correspondence_m < options.final_correspondence_m ||
      options.normal_neighbors < 3 || options.max_iterations < 1) {
    result.failure =
        "RegisterStations: options need voxel_m > 0, 0 < final_correspondence_m <= "
        "initial_correspondence_m, normal_neighbors >= 3 and max_iterations >= 1";
    return result;
  }
  result.stations.resize(dataset.stations.size());
  result.stations[0].converged = true;
  PointSet target;
  target.points = StationPoints(dataset, 0, options);
  for (std::size_t s = 1; s < dataset.stations.size(); ++s) {
    // Target: every station registered so far, thinned, with PCA normals.
    target.points = VoxelThin(target.points, options.voxel_m);
    KdTree tree(3, target, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    const TargetNormals normals = EstimateNormals(
        tree, target, static_cast<std::size_t>(options.normal_neighbors), options.threads);
    const std::vector<Eigen::Vector3d> source = StationPoints(dataset, s, options);
    StationRegistration& reg = result.stations[s];
    result.failure = IcpStation(dataset, s, source, tree, target, normals, options, &reg);
    if (!result.failure.empty()) return result;
    for (const Eigen::Vector3d& q : source) target.points.push_back(reg.T_data_scanner * q);
  }
  result.ok = true;
  return result;
}

Dataset WithRegisteredPoses(const Dataset& dataset, const RegistrationResult& result) {
  Dataset registered = dataset;
  for (std::size_t s = 0; s < registered.stations.size() && s < result.stations.size(); ++s)
    registered.stations[s].T_data_scanner = result.stations[s].T_data_scanner;
  return registered;
}

}  // namespace thermo::hw
