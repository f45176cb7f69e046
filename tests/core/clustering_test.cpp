// Clustering: kd-tree Euclidean components against a brute-force union-find
// oracle, agreement with the paper's Algorithm 2 where clusters are well
// separated, and a constructed case where Algorithm 2's order dependence splits
// one connected cluster.
#include "thermo/core/clustering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>

namespace thermo::core {
namespace {

using Partition = std::set<std::vector<std::uint32_t>>;

Partition AsPartition(const ClusteringResult& result) {
  Partition partition;
  for (auto cluster : result.clusters) {
    std::sort(cluster.begin(), cluster.end());
    partition.insert(cluster);
  }
  return partition;
}

// O(n²) oracle: connected components of the "distance <= tolerance" graph.
Partition BruteForceComponents(const std::vector<Eigen::Vector3f>& points,
                               const std::vector<std::uint32_t>& indices, double tolerance,
                               std::size_t min_points) {
  std::vector<std::size_t> parent(indices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t a = 0; a < indices.size(); ++a)
    for (std::size_t b = a + 1; b < indices.size(); ++b)
      if ((points[indices[a]] - points[indices[b]]).norm() <= tolerance) parent[find(a)] = find(b);
  std::map<std::size_t, std::vector<std::uint32_t>> groups;
  for (std::size_t a = 0; a < indices.size(); ++a) groups[find(a)].push_back(indices[a]);
  Partition partition;
  for (auto& [root, members] : groups) {
    (void)root;
    std::sort(members.begin(), members.end());
    if (members.size() >= min_points) partition.insert(members);
  }
  return partition;
}

// Random blobs: dense Gaussian clumps plus uniform noise points.
std::vector<Eigen::Vector3f> RandomScene(std::uint64_t seed, int blobs, int per_blob, int noise,
                                         double blob_sigma) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 4.0f);
  std::normal_distribution<float> gauss(0.0f, static_cast<float>(blob_sigma));
  std::vector<Eigen::Vector3f> points;
  for (int b = 0; b < blobs; ++b) {
    const Eigen::Vector3f centre(uniform(rng), uniform(rng), uniform(rng));
    for (int i = 0; i < per_blob; ++i)
      points.push_back(centre + Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng)));
  }
  for (int i = 0; i < noise; ++i) points.emplace_back(uniform(rng), uniform(rng), uniform(rng));
  return points;
}

std::vector<std::uint32_t> AllIndices(std::size_t n) {
  std::vector<std::uint32_t> indices(n);
  std::iota(indices.begin(), indices.end(), 0u);
  return indices;
}

TEST(ClusteringTest, EuclideanMatchesBruteForceOracle) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto points = RandomScene(seed, 6, 150, 400, 0.05);
    ClusteringOptions options;
    options.tolerance_m = 0.06;
    options.min_points = 3;
    const auto indices = AllIndices(points.size());
    const ClusteringResult fast = ClusterEuclidean(points, indices, options);
    ASSERT_TRUE(fast.ok);
    const Partition oracle = BruteForceComponents(points, indices, 0.06, 3);
    EXPECT_EQ(AsPartition(fast), oracle) << seed;
    EXPECT_EQ(AsPartition(ClusterEuclideanKdTree(points, indices, options)), oracle) << seed;
    // Clusters ordered by their smallest member.
    for (std::size_t c = 1; c < fast.clusters.size(); ++c)
      EXPECT_LT(fast.clusters[c - 1].front(), fast.clusters[c].front());
  }
}

TEST(ClusteringTest, GridAndKdTreeAgreeOnDensePlanesAndSubsets) {
  // Two dense sheets (3 mm spacing) 7 cm apart, a third 12 cm away, ε = 8 cm:
  // many points per ε-ball and cells linked across the 2-cell reach.
  std::vector<Eigen::Vector3f> points;
  for (int sheet = 0; sheet < 3; ++sheet)
    for (int i = 0; i < 60; ++i)
      for (int j = 0; j < 60; ++j)
        points.emplace_back(0.003f * i, 0.003f * j,
                            sheet == 0 ? 0.0f : (sheet == 1 ? 0.07f : 0.26f));
  ClusteringOptions options;
  std::vector<std::uint32_t> subset;  // every third point, shuffled
  for (std::uint32_t i = 0; i < points.size(); i += 3) subset.push_back(i);
  std::shuffle(subset.begin(), subset.end(), std::mt19937_64(4));
  for (const auto& indices : {AllIndices(points.size()), subset}) {
    const ClusteringResult grid = ClusterEuclidean(points, indices, options);
    const ClusteringResult tree = ClusterEuclideanKdTree(points, indices, options);
    ASSERT_EQ(grid.clusters.size(), 2u);
    EXPECT_EQ(grid.clusters, tree.clusters);  // same members and the same order
  }
  EXPECT_TRUE(ClusterEuclidean(points, {}, options).clusters.empty());
}

TEST(ClusteringTest, Algorithm2AgreesOnWellSeparatedCompactClusters) {
  // Grid patches (spacing 2 cm < ε) far apart, visited in scan-line order as
  // a scanner delivers them: every new point touches an earlier point of its
  // own patch, so Algorithm 2 builds exactly the connected components.
  std::vector<Eigen::Vector3f> points;
  for (int patch = 0; patch < 4; ++patch)
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 15; ++j)
        points.emplace_back(patch * 0.9f + 0.02f * i, 0.02f * j, 0.1f * patch);
  ClusteringOptions options;
  options.tolerance_m = 0.03;
  options.min_points = 10;
  const auto indices = AllIndices(points.size());
  const ClusteringResult paper = ClusterAlgorithm2(points, indices, options);
  const ClusteringResult fast = ClusterEuclidean(points, indices, options);
  ASSERT_TRUE(paper.ok);
  EXPECT_EQ(paper.clusters.size(), 4u);
  EXPECT_EQ(AsPartition(paper), AsPartition(fast));
  // Interleaving the patches (patch-major order broken) does not matter here
  // because each point still meets an earlier neighbour of its own patch.
  std::vector<std::uint32_t> interleaved;
  for (int k = 0; k < 300; ++k)
    for (int patch = 0; patch < 4; ++patch) interleaved.push_back(patch * 300 + k);
  EXPECT_EQ(AsPartition(ClusterAlgorithm2(points, interleaved, options)), AsPartition(fast));
  // Dropping small clusters.
  options.min_points = 301;
  const ClusteringResult none = ClusterEuclidean(points, indices, options);
  EXPECT_TRUE(none.clusters.empty());
  EXPECT_EQ(none.dropped_clusters, 4u);
}

TEST(ClusteringTest, Algorithm2OrderDependenceSplitsABridgedCluster) {
  // Two rows of points 10 cm apart joined by one bridge point in the middle.
  // With ε = 6 cm the neighbourhood graph is connected (one cluster). When the
  // bridge arrives last, Algorithm 2 has already opened two clusters and puts
  // the bridge into the first one it touches, never merging them.
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 20; ++i) points.emplace_back(-0.05f - 0.04f * i, 0.0f, 0.0f);  // left
  for (int i = 0; i < 20; ++i) points.emplace_back(0.05f + 0.04f * i, 0.0f, 0.0f);   // right
  points.emplace_back(0.0f, 0.0f, 0.0f);                                             // bridge
  ClusteringOptions options;
  options.tolerance_m = 0.06;
  options.min_points = 1;
  const auto bridge_last = AllIndices(points.size());
  const ClusteringResult fast = ClusterEuclidean(points, bridge_last, options);
  EXPECT_EQ(fast.clusters.size(), 1u);
  const ClusteringResult late = ClusterAlgorithm2(points, bridge_last, options);
  ASSERT_EQ(late.clusters.size(), 2u);
  EXPECT_EQ(late.clusters[0].size(), 21u);  // left row + bridge
  EXPECT_EQ(late.clusters[1].size(), 20u);
  // Bridge first, then alternating outwards: the same points form one cluster.
  std::vector<std::uint32_t> bridge_first{40};
  for (std::uint32_t i = 0; i < 20; ++i) {
    bridge_first.push_back(i);
    bridge_first.push_back(20 + i);
  }
  const ClusteringResult early = ClusterAlgorithm2(points, bridge_first, options);
  EXPECT_EQ(early.clusters.size(), 1u);
  EXPECT_EQ(AsPartition(early), AsPartition(fast));
}

TEST(ClusteringTest, Algorithm2RefusesHugeInputsAndBadOptionsAreReported) {
  std::vector<Eigen::Vector3f> points(50, Eigen::Vector3f::Zero());
  ClusteringOptions options;
  options.variant = Variant::kPaper;
  options.paper_max_points = 10;
  const ClusteringResult refused = ClusterPoints(points, AllIndices(50), options);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.failure.find("paper_max_points"), std::string::npos);
  options.tolerance_m = -1.0;
  EXPECT_FALSE(ClusterPoints(points, AllIndices(50), options).ok);
  // Identical points: one cluster in both variants.
  options = ClusteringOptions();
  options.min_points = 1;
  EXPECT_EQ(ClusterEuclidean(points, AllIndices(50), options).clusters.size(), 1u);
  EXPECT_EQ(ClusterAlgorithm2(points, AllIndices(50), options).clusters.size(), 1u);
}

}  // namespace
}  // namespace thermo::core
