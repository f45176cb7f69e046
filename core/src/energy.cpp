// Energies of Eq. 5a–5c and the kNN graph d(x_j, K) runs over (docs/z-math.md).
#include "thermo/core/energy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numeric>
#include <utility>

namespace thermo::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBruteForceMaxPoints = 48;

// nanoflann dataset adaptor over a vector of points.
struct PointsAdaptor {
  const std::vector<Eigen::Vector3f>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return points[index][static_cast<int>(dim)];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*bb*/) const {
    return false;
  }
};

void SortRows(NeighbourGraph* graph) {
  for (int j = 0; j < graph->n; ++j) {
    int* row = graph->neighbours.data() + static_cast<std::size_t>(j) * graph->k;
    std::sort(row, row + graph->k);
  }
}

}  // namespace

bool EnergyParams::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(a_var >= 0.0) || !std::isfinite(a_var)) return fail("a_var must be finite and >= 0");
  if (!(a_smooth >= 0.0) || !std::isfinite(a_smooth)) {
    return fail("a_smooth must be finite and >= 0");
  }
  if (!(a_rough >= 0.0) || !std::isfinite(a_rough)) return fail("a_rough must be finite and >= 0");
  if (!(temperature > 0.0) || !std::isfinite(temperature)) {
    return fail("temperature T must be finite and > 0");
  }
  return true;
}

EnergyParams PaperEnergyParams(WindowLabel label) {
  EnergyParams params;
  switch (label) {
    case WindowLabel::kClosed:
      params.a_var = 0.05;
      params.a_smooth = 1.0;
      break;
    case WindowLabel::kOpen:
      params.a_var = 2.0;
      params.a_smooth = 1.0;
      break;
    case WindowLabel::kDamaged:
      params.a_rough = 0.1;
      break;
  }
  params.temperature = 1.0;
  return params;
}

std::uint64_t NeighbourGraph::Hash() const {
  std::uint64_t hash = 14695981039346656037ull;
  auto mix = [&hash](std::uint64_t value) {
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (value >> (8 * byte)) & 0xffu;
      hash *= 1099511628211ull;
    }
  };
  mix(static_cast<std::uint64_t>(n));
  mix(static_cast<std::uint64_t>(k));
  for (int index : neighbours) mix(static_cast<std::uint64_t>(index));
  return hash;
}

bool NeighbourGraph::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (n < 2) return fail("neighbour graph needs at least 2 points, has " + std::to_string(n));
  if (k < 1 || k >= n) {
    return fail("neighbour count K must be in [1, n-1] = [1, " + std::to_string(n - 1) + "], is " +
                std::to_string(k));
  }
  if (neighbours.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(k)) {
    return fail("neighbour graph has " + std::to_string(neighbours.size()) +
                " entries, expected n*K");
  }
  for (int j = 0; j < n; ++j) {
    for (int c = 0; c < k; ++c) {
      const int other = Row(j)[c];
      if (other < 0 || other >= n || other == j) {
        return fail("neighbour graph row " + std::to_string(j) + " has invalid entry " +
                    std::to_string(other));
      }
    }
  }
  return true;
}

NeighbourGraph BuildNeighbourGraphBruteForce(const std::vector<Eigen::Vector3f>& points, int k) {
  NeighbourGraph graph;
  graph.n = static_cast<int>(points.size());
  graph.k = k;
  graph.neighbours.resize(static_cast<std::size_t>(graph.n) * static_cast<std::size_t>(k));
  std::vector<std::pair<float, int>> candidates;
  for (int j = 0; j < graph.n; ++j) {
    candidates.clear();
    for (int i = 0; i < graph.n; ++i) {
      if (i != j) candidates.emplace_back((points[i] - points[j]).squaredNorm(), i);
    }
    std::partial_sort(candidates.begin(), candidates.begin() + k, candidates.end());
    for (int c = 0; c < k; ++c) {
      graph.neighbours[static_cast<std::size_t>(j) * k + c] = candidates[c].second;
    }
  }
  SortRows(&graph);
  return graph;
}

NeighbourGraph BuildNeighbourGraph(const std::vector<Eigen::Vector3f>& points, int k) {
  if (static_cast<int>(points.size()) <= kBruteForceMaxPoints) {
    return BuildNeighbourGraphBruteForce(points, k);
  }
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                          PointsAdaptor, 3, std::uint32_t>;
  const PointsAdaptor adaptor{points};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  NeighbourGraph graph;
  graph.n = static_cast<int>(points.size());
  graph.k = k;
  graph.neighbours.resize(static_cast<std::size_t>(graph.n) * static_cast<std::size_t>(k));
  std::vector<std::uint32_t> indices(static_cast<std::size_t>(k) + 1);
  std::vector<float> distances(static_cast<std::size_t>(k) + 1);
  for (int j = 0; j < graph.n; ++j) {
    const std::size_t found = tree.knnSearch(points[j].data(), static_cast<std::size_t>(k) + 1,
                                             indices.data(), distances.data());
    // Drop the query point itself (or, with duplicates at distance 0 that
    // push it out of the list, the farthest candidate).
    int written = 0;
    for (std::size_t c = 0; c < found && written < k; ++c) {
      if (static_cast<int>(indices[c]) == j) continue;
      graph.neighbours[static_cast<std::size_t>(j) * k + written++] = static_cast<int>(indices[c]);
    }
  }
  SortRows(&graph);
  return graph;
}

NeighbourGraph CompleteGraph(int n) {
  NeighbourGraph graph;
  graph.n = n;
  graph.k = n - 1;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i != j) graph.neighbours.push_back(i);
    }
  }
  return graph;
}

EnergyTerms ComputeEnergyTerms(const NeighbourGraph& graph, const double* t) {
  EnergyTerms terms;
  const int n = graph.n;
  // Centre on t[0] first: exact for constant windows (S2 = 0, not 1e-29) and
  // free of cancellation at high absolute temperatures.
  const double origin = t[0];
  double mean = 0.0;
  for (int j = 0; j < n; ++j) mean += t[j] - origin;
  mean /= n;
  double variance_sum = 0.0;
  double roughness_sum = 0.0;
  for (int j = 0; j < n; ++j) {
    const double centred = (t[j] - origin) - mean;
    variance_sum += centred * centred;
    const int* row = graph.Row(j);
    double row_sum = 0.0;
    for (int c = 0; c < graph.k; ++c) row_sum += std::abs(t[j] - t[row[c]]);
    roughness_sum += row_sum;
  }
  terms.variance_sum = variance_sum;
  terms.roughness_sum = roughness_sum / graph.k;
  return terms;
}

double EnergyFromTerms(WindowLabel label, const EnergyParams& params, const EnergyTerms& terms,
                       int n) {
  const double inv_n = 1.0 / n;
  // a·n/x with the a = 0 and x = 0 cases spelled out: 0·∞ is taken as 0 (the
  // term is absent), a > 0 over x = 0 is +inf.
  auto inverse_term = [n](double weight, double x) {
    if (weight == 0.0) return 0.0;
    if (!(x > 0.0)) return kInf;
    return weight * n / x;
  };
  switch (label) {
    case WindowLabel::kClosed:
      return params.a_var * terms.variance_sum * inv_n +
             params.a_smooth * terms.roughness_sum * inv_n;
    case WindowLabel::kOpen:
      return inverse_term(params.a_var, terms.variance_sum) +
             params.a_smooth * terms.roughness_sum * inv_n;
    case WindowLabel::kDamaged:
      return inverse_term(params.a_rough, terms.roughness_sum);
  }
  return kInf;
}

double Energy(WindowLabel label, const EnergyParams& params, const NeighbourGraph& graph,
              const double* t) {
  return EnergyFromTerms(label, params, ComputeEnergyTerms(graph, t), graph.n);
}

}  // namespace thermo::core
