// Octree (leaf-level voxel) subsampling to a fixed number of points per window.
#include "thermo/core/octree.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace thermo::core {

bool OctreeSubsampleOptions::IsValid(std::string* error) const {
  if (target_points < 1 || max_bisections < 1) {
    if (error) *error = "octree: target_points and max_bisections must be >= 1";
    return false;
  }
  return true;
}

namespace {

constexpr int kKeyBits = 21;
constexpr double kMaxCells = static_cast<double>((1u << kKeyBits) - 1);

struct Grid {
  Eigen::Vector3d origin;
  double size;
  std::uint64_t Key(const Eigen::Vector3f& p) const {
    const Eigen::Vector3d cell = ((p.cast<double>() - origin) / size).array().floor();
    const auto c = [](double v) {
      return static_cast<std::uint64_t>(std::clamp(v, 0.0, kMaxCells));
    };
    return (c(cell.x()) << (2 * kKeyBits)) | (c(cell.y()) << kKeyBits) | c(cell.z());
  }
  Eigen::Vector3d Centre(const Eigen::Vector3f& p) const {
    const Eigen::Vector3d cell = ((p.cast<double>() - origin) / size).array().floor();
    return origin + (cell.array() + 0.5).matrix() * size;
  }
};

Eigen::Vector3d MinCorner(const std::vector<Eigen::Vector3f>& points,
                          const std::vector<std::uint32_t>& indices, Eigen::Vector3d* extent) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const std::uint32_t i : indices) {
    lo = lo.cwiseMin(points[i].cast<double>());
    hi = hi.cwiseMax(points[i].cast<double>());
  }
  *extent = hi - lo;
  return lo;
}

// (key, index) pairs sorted by key then index.
std::vector<std::pair<std::uint64_t, std::uint32_t>> Keys(
    const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& indices,
    const Grid& grid) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(indices.size());
  for (std::size_t j = 0; j < indices.size(); ++j)
    keys[j] = {grid.Key(points[indices[j]]), indices[j]};
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::size_t CountUnique(const std::vector<std::pair<std::uint64_t, std::uint32_t>>& keys) {
  std::size_t count = 0;
  for (std::size_t j = 0; j < keys.size(); ++j)
    if (j == 0 || keys[j].first != keys[j - 1].first) ++count;
  return count;
}

}  // namespace

std::size_t CountOccupiedVoxels(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<std::uint32_t>& indices, double voxel_size) {
  if (indices.empty()) return 0;
  Eigen::Vector3d extent;
  const Grid grid{MinCorner(points, indices, &extent), voxel_size};
  return CountUnique(Keys(points, indices, grid));
}

OctreeSubsampleResult OctreeSubsample(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<std::uint32_t>& indices,
                                      const OctreeSubsampleOptions& options) {
  OctreeSubsampleResult result;
  const std::size_t target = static_cast<std::size_t>(std::max(1, options.target_points));
  if (indices.size() <= target) {
    result.indices = indices;
    std::sort(result.indices.begin(), result.indices.end());
    result.occupied_voxels = result.indices.size();
    return result;
  }
  Eigen::Vector3d extent;
  const Eigen::Vector3d origin = MinCorner(points, indices, &extent);
  const double largest = std::max(extent.maxCoeff(), 1e-9);
  // At hi every point shares one voxel; lo is the finest grid the keys can hold.
  double lo = largest / kMaxCells * 1.01, hi = largest * 1.01;
  const auto count_at = [&](double size) {
    return CountUnique(Keys(points, indices, Grid{origin, size}));
  };
  // Largest size with count >= target (counts grow as the size shrinks).
  if (count_at(lo) < target) hi = lo;  // fewer distinct points than the target
  for (int it = 0; it < options.max_bisections && hi > lo * (1 + 1e-9); ++it) {
    const double mid = std::sqrt(lo * hi);
    const std::size_t count = count_at(mid);
    if (count == target) {  // exact: no surplus voxels to draw
      lo = mid;
      break;
    }
    if (count > target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const Grid grid{origin, lo};
  const auto keys = Keys(points, indices, grid);
  std::vector<std::uint32_t> chosen;
  for (std::size_t begin = 0; begin < keys.size();) {
    std::size_t end = begin;
    std::uint32_t best = keys[begin].second;
    double best_distance = 1e300;
    while (end < keys.size() && keys[end].first == keys[begin].first) {
      const Eigen::Vector3f& p = points[keys[end].second];
      const double distance = (p.cast<double>() - grid.Centre(p)).squaredNorm();
      if (distance < best_distance) {  // keys sorted by index within a voxel: ties keep the smaller
        best_distance = distance;
        best = keys[end].second;
      }
      ++end;
    }
    chosen.push_back(best);
    begin = end;
  }
  result.voxel_size_m = lo;
  result.occupied_voxels = chosen.size();
  if (chosen.size() > target) {
    std::mt19937_64 rng(options.seed);
    std::shuffle(chosen.begin(), chosen.end(), rng);
    chosen.resize(target);
  }
  std::sort(chosen.begin(), chosen.end());
  result.indices = std::move(chosen);
  return result;
}

}  // namespace thermo::core
