// Candidate clustering: the paper's Algorithm 2 and kd-tree Euclidean
// connected components.
#include "thermo/core/clustering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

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

// The distinct indices in increasing order.
std::vector<std::uint32_t> SortedUnique(std::vector<std::uint32_t> indices) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  return indices;
}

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

ClusteringResult ClusterEuclideanKdTree(const std::vector<Eigen::Vector3f>& points,
                                        const std::vector<std::uint32_t>& indices,
                                        const ClusteringOptions& options) {
  ClusteringResult result;
  const std::vector<std::uint32_t> sorted = SortedUnique(indices);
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

namespace {

// Disjoint sets with path halving and union by index (deterministic).
struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) {
    for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t Find(std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Union(std::uint32_t a, std::uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Bits per axis of a cell key (three axes in 63 bits).
constexpr int kCellBits = 21;
constexpr std::int64_t kCellMax = (std::int64_t{1} << kCellBits) - 1;

// The points sorted into cells of side ε/2, keyed by their packed integer
// coordinates: cell c holds keyed[cell_begin[c] .. cell_begin[c + 1]) and has
// key cell_key[c] (increasing).
struct CellGrid {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;  // (cell key, point index)
  std::vector<std::uint64_t> cell_key;
  std::vector<std::size_t> cell_begin;
  std::size_t cells() const { return cell_key.size(); }
};

// Sorts `sorted` (distinct indices) into cells of side `cell`; false when the
// extent is too large for kCellBits per axis (with a margin of 2 cells).
bool BuildCellGrid(const std::vector<Eigen::Vector3f>& points,
                   const std::vector<std::uint32_t>& sorted, double cell, CellGrid* grid) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const std::uint32_t i : sorted) lo = lo.cwiseMin(points[i].cast<double>());
  lo.array() -= 2.5 * cell;  // room for the ±2 offsets of LinkNeighbourCells
  bool fits = true;
  const auto key_of = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3d c = ((p.cast<double>() - lo) / cell).array().floor();
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t v = static_cast<std::int64_t>(c(a));
      if (v < 2 || v > kCellMax - 2) fits = false;
      key =
          (key << kCellBits) | static_cast<std::uint64_t>(std::clamp<std::int64_t>(v, 0, kCellMax));
    }
    return key;
  };
  grid->keyed.resize(sorted.size());
  for (std::size_t j = 0; j < sorted.size(); ++j)
    grid->keyed[j] = {key_of(points[sorted[j]]), sorted[j]};
  if (!fits) return false;
  std::sort(grid->keyed.begin(), grid->keyed.end());
  for (std::size_t j = 0; j < grid->keyed.size(); ++j) {
    if (j == 0 || grid->keyed[j].first != grid->keyed[j - 1].first) {
      grid->cell_key.push_back(grid->keyed[j].first);
      grid->cell_begin.push_back(j);
    }
  }
  grid->cell_begin.push_back(grid->keyed.size());
  return true;
}

// Half of the 5×5×5 cell offsets (each unordered pair of cells once), nearest
// first, so dense regions join through close cells and far pairs are mostly
// skipped as already joined.
std::vector<std::array<int, 3>> HalfNeighbourOffsets() {
  std::vector<std::array<int, 3>> offsets;
  for (int dx = -2; dx <= 2; ++dx)
    for (int dy = -2; dy <= 2; ++dy)
      for (int dz = -2; dz <= 2; ++dz) {
        const bool positive = dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0)));
        if (positive) offsets.push_back({dx, dy, dz});
      }
  std::stable_sort(offsets.begin(), offsets.end(), [](const auto& a, const auto& b) {
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2] < b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  });
  return offsets;
}

// Joins every two cells within 2 cells of each other that hold a pair of
// points within ε (each cell's own points are within ε of each other).
void LinkNeighbourCells(const std::vector<Eigen::Vector3f>& points, const CellGrid& grid,
                        double eps, DisjointSets* sets) {
  const auto shifted = [](std::uint64_t key, const std::array<int, 3>& d) {
    const std::uint64_t mask = (std::uint64_t{1} << kCellBits) - 1;
    const std::uint64_t x = ((key >> (2 * kCellBits)) & mask) + d[0];
    const std::uint64_t y = ((key >> kCellBits) & mask) + d[1];
    const std::uint64_t z = (key & mask) + d[2];
    return (x << (2 * kCellBits)) | (y << kCellBits) | z;
  };
  const float eps2 = static_cast<float>(eps * eps);
  for (const auto& offset : HalfNeighbourOffsets()) {
    for (std::size_t a = 0; a < grid.cells(); ++a) {
      const std::uint64_t target = shifted(grid.cell_key[a], offset);
      const auto it = std::lower_bound(grid.cell_key.begin(), grid.cell_key.end(), target);
      if (it == grid.cell_key.end() || *it != target) continue;
      const std::size_t b = static_cast<std::size_t>(it - grid.cell_key.begin());
      if (sets->Find(static_cast<std::uint32_t>(a)) == sets->Find(static_cast<std::uint32_t>(b)))
        continue;
      bool linked = false;
      for (std::size_t i = grid.cell_begin[a]; i < grid.cell_begin[a + 1] && !linked; ++i)
        for (std::size_t j = grid.cell_begin[b]; j < grid.cell_begin[b + 1]; ++j)
          if ((points[grid.keyed[i].second] - points[grid.keyed[j].second]).squaredNorm() <= eps2) {
            linked = true;
            break;
          }
      if (linked) sets->Union(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b));
    }
  }
}

// The members of each set of cells, sorted; clusters ordered by their
// smallest member.
std::vector<std::vector<std::uint32_t>> GatherClusters(const CellGrid& grid, DisjointSets* sets) {
  std::vector<std::vector<std::uint32_t>> by_root(grid.cells());
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    auto& members = by_root[sets->Find(static_cast<std::uint32_t>(c))];
    for (std::size_t j = grid.cell_begin[c]; j < grid.cell_begin[c + 1]; ++j)
      members.push_back(grid.keyed[j].second);
  }
  std::vector<std::vector<std::uint32_t>> clusters;
  for (auto& members : by_root) {
    if (members.empty()) continue;
    std::sort(members.begin(), members.end());
    clusters.push_back(std::move(members));
  }
  std::sort(clusters.begin(), clusters.end(),
            [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return clusters;
}

}  // namespace

ClusteringResult ClusterEuclidean(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<std::uint32_t>& indices,
                                  const ClusteringOptions& options) {
  ClusteringResult result;
  const std::vector<std::uint32_t> sorted = SortedUnique(indices);
  if (sorted.empty()) {
    result.ok = true;
    return result;
  }
  // Cells of side ε/2: their diagonal (0.87 ε) is within ε, so a cell's points
  // are all connected, and two points within ε lie at most 2 cells apart.
  const double eps = options.tolerance_m;
  CellGrid grid;
  if (!BuildCellGrid(points, sorted, 0.5 * eps, &grid))
    return ClusterEuclideanKdTree(points, indices, options);  // extent too large for the keys
  DisjointSets sets(grid.cells());
  LinkNeighbourCells(points, grid, eps, &sets);
  result.clusters = GatherClusters(grid, &sets);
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
