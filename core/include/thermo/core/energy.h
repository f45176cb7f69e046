// Boltzmann energies of the paper's window labels (Eq. 5a–5c, docs/z-math.md)
// over a K-nearest-neighbour graph of the window's points, with the Table II
// parameters. Energies are invariant to adding one constant to every
// temperature; divisions that can reach zero (E_O at zero variance, E_D at zero
// roughness) give +inf, i.e. a Boltzmann weight of exactly 0.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/types.h"

namespace thermo::core {

// Weights of one label's energy. Closed and open use a_var and a_smooth,
// damaged uses a_rough; temperature is the T of Eq. 4.
struct EnergyParams {
  double a_var = 0.0;
  double a_smooth = 0.0;
  double a_rough = 0.0;
  double temperature = 1.0;
  // Returns false and fills *error when a weight is negative or T <= 0.
  bool IsValid(std::string* error) const;
};

// Table II of the paper, read as docs/z-math.md says: closed a_var 0.05,
// a_smooth 1; open a_var 2, a_smooth 1; damaged a_rough 0.1; T = 1.
EnergyParams PaperEnergyParams(WindowLabel label);

// The K nearest spatial neighbours of every point (itself excluded), row-major
// n × k, each row sorted ascending so the graph (a set per point) hashes the
// same however ties were visited.
struct NeighbourGraph {
  int n = 0;
  int k = 0;
  std::vector<int> neighbours;
  const int* Row(int j) const { return neighbours.data() + static_cast<std::size_t>(j) * k; }
  // FNV-1a over n, k and the rows: the "neighbour graph" part of a Z cache key.
  std::uint64_t Hash() const;
  // True when 1 <= k < n and every index is in range and not the row itself.
  bool IsValid(std::string* error) const;
};

// kNN graph by nanoflann's kd-tree (n > 48) or brute force (smaller n).
// Precondition: 1 <= k < points.size(), all coordinates finite.
NeighbourGraph BuildNeighbourGraph(const std::vector<Eigen::Vector3f>& points, int k);
// The O(n²) reference, ordering ties by index; used by tests as the oracle.
NeighbourGraph BuildNeighbourGraphBruteForce(const std::vector<Eigen::Vector3f>& points, int k);
// Every point neighbours every other (k = n − 1): the graph for tiny windows.
NeighbourGraph CompleteGraph(int n);

// The two sufficient statistics of all energies: S2 = Σ_j (t_j − μ)² and
// R = Σ_j d(x_j, K) with d(x_j, K) = (1/K) Σ_{k ∈ kNN(j)} |t_j − t_k|.
struct EnergyTerms {
  double variance_sum = 0.0;
  double roughness_sum = 0.0;
};

// S2 and R of temperatures t[0..graph.n).
EnergyTerms ComputeEnergyTerms(const NeighbourGraph& graph, const double* t);

// E_L from its statistics for a window of n points (Eq. 5a–5c):
//   E_C = a_var·S2/n + a_smooth·R/n, E_O = a_var·n/S2 + a_smooth·R/n,
//   E_D = a_rough·n/R; n/0 terms with a positive weight give +inf.
double EnergyFromTerms(WindowLabel label, const EnergyParams& params, const EnergyTerms& terms,
                       int n);

// E_L(t) over the graph's points.
double Energy(WindowLabel label, const EnergyParams& params, const NeighbourGraph& graph,
              const double* t);

}  // namespace thermo::core
