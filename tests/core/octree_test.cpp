// Octree subsampling: exact target counts, one point per voxel, the point
// nearest the voxel centre (brute force), determinism and small inputs.
#include "thermo/core/octree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

namespace thermo::core {
namespace {

std::vector<std::uint32_t> All(std::size_t n) {
  std::vector<std::uint32_t> indices(n);
  for (std::size_t i = 0; i < n; ++i) indices[i] = static_cast<std::uint32_t>(i);
  return indices;
}

std::vector<Eigen::Vector3f> RandomWindow(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < n; ++i)
    points.emplace_back(3.0f + 0.005f * u(rng), 1.4f * u(rng), 1.3f * u(rng));
  return points;
}

TEST(OctreeTest, ExactTargetOnePerVoxelNearestToCentre) {
  for (const int target : {16, 64, 200}) {
    const auto points = RandomWindow(static_cast<std::uint64_t>(target), 5000);
    OctreeSubsampleOptions options;
    options.target_points = target;
    const OctreeSubsampleResult result = OctreeSubsample(points, All(points.size()), options);
    ASSERT_EQ(result.indices.size(), static_cast<std::size_t>(target));
    EXPECT_TRUE(std::is_sorted(result.indices.begin(), result.indices.end()));
    EXPECT_GE(result.occupied_voxels, static_cast<std::size_t>(target));
    EXPECT_GT(result.voxel_size_m, 0.0);
    EXPECT_EQ(CountOccupiedVoxels(points, All(points.size()), result.voxel_size_m),
              result.occupied_voxels);
    // Brute force: voxel of every point relative to the bounding-box minimum.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9);
    for (const auto& p : points) lo = lo.cwiseMin(p.cast<double>());
    const double s = result.voxel_size_m;
    const auto cell = [&](const Eigen::Vector3f& p) {
      const Eigen::Vector3d c = ((p.cast<double>() - lo) / s).array().floor();
      return std::array<long, 3>{static_cast<long>(c.x()), static_cast<long>(c.y()),
                                 static_cast<long>(c.z())};
    };
    std::set<std::array<long, 3>> used;
    for (const std::uint32_t i : result.indices) {
      const auto c = cell(points[i]);
      EXPECT_TRUE(used.insert(c).second) << "two samples in one voxel";
      const Eigen::Vector3d centre =
          lo + (Eigen::Vector3d(c[0], c[1], c[2]).array() + 0.5).matrix() * s;
      const double mine = (points[i].cast<double>() - centre).squaredNorm();
      for (std::size_t j = 0; j < points.size(); ++j)
        if (cell(points[j]) == c) {
          EXPECT_LE(mine, (points[j].cast<double>() - centre).squaredNorm() + 1e-12);
        }
    }
    // Halving the voxel size cannot give fewer voxels than the target.
    EXPECT_GE(CountOccupiedVoxels(points, All(points.size()), 0.5 * s),
              static_cast<std::size_t>(target));
  }
}

TEST(OctreeTest, DeterministicAndSmallInputs) {
  const auto points = RandomWindow(9, 3000);
  OctreeSubsampleOptions options;
  options.seed = 5;
  EXPECT_EQ(OctreeSubsample(points, All(points.size()), options).indices,
            OctreeSubsample(points, All(points.size()), options).indices);
  // Fewer points than the target: all of them.
  const std::vector<std::uint32_t> few{7, 3, 11};
  EXPECT_EQ(OctreeSubsample(points, few, options).indices, (std::vector<std::uint32_t>{3, 7, 11}));
  // 100 copies of one point hold one distinct position: one sample.
  const std::vector<Eigen::Vector3f> same(100, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(OctreeSubsample(same, All(100), options).indices.size(), 1u);
  EXPECT_TRUE(OctreeSubsample(points, {}, options).indices.empty());
}

}  // namespace
}  // namespace thermo::core
