// The paper's Monte Carlo estimator of Z (Section IV-C, Eq. 8–11) exactly as
// published, plus the exact value of the finite part of what it targets. See
// estimators.h and core/README.md for the space it really integrates over.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator_internal.h"
#include "thermo/base/parallel.h"
#include "thermo/core/estimators.h"

namespace thermo::core {
namespace {

using internal::LogAccumulator;
using internal::MixSeed;

constexpr double kLogSqrtTwoPi = 0.91893853320467274178;
constexpr std::int64_t kChunk = 1024;

}  // namespace

int PaperProposal::NumClusters() const {
  return cluster.empty() ? 0 : *std::max_element(cluster.begin(), cluster.end()) + 1;
}

bool PaperProposal::IsValid(int n, std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (static_cast<int>(cluster.size()) != n) {
    return fail("paper proposal has " + std::to_string(cluster.size()) + " cluster indices for " +
                std::to_string(n) + " points");
  }
  const int clusters = NumClusters();
  std::vector<int> sizes(std::max(clusters, 0), 0);
  for (int index : cluster) {
    if (index < 0) return fail("paper proposal has a negative cluster index");
    ++sizes[index];
  }
  for (int size : sizes) {
    if (size == 0) return fail("paper proposal cluster indices must be 0..c-1 without gaps");
  }
  if (!(step_weight > 0.0) || !std::isfinite(step_weight)) return fail("W must be > 0");
  if (!(sigma2 > 0.0) || !std::isfinite(sigma2)) return fail("sigma^2 must be > 0");
  if (!std::isfinite(k)) return fail("k must be finite");
  if (!(roughness_weight >= 0.0) || !std::isfinite(roughness_weight))
    return fail("W2 must be >= 0");
  return true;
}

PaperProposal PaperProposalFor(WindowLabel label, std::vector<int> cluster) {
  PaperProposal proposal;
  proposal.cluster = std::move(cluster);
  proposal.sigma2 = 0.3;
  proposal.step_weight = label == WindowLabel::kOpen ? 20.0 : 1.0;
  proposal.per_point = label == WindowLabel::kDamaged;
  proposal.roughness_weight = 5.0;
  return proposal;
}

std::vector<int> PaperClusters(const std::vector<Eigen::Vector3f>& points, int num_clusters) {
  const int n = static_cast<int>(points.size());
  std::vector<int> cluster(n, 0);
  if (n == 0 || num_clusters <= 1) return cluster;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points) mean += p.cast<double>();
  mean /= n;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3d centred = p.cast<double>() - mean;
    covariance += centred * centred.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d axis_u = solver.eigenvectors().col(2);  // largest spread
  const Eigen::Vector3d axis_v = solver.eigenvectors().col(1);
  std::vector<double> u(n);
  std::vector<double> v(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d centred = points[j].cast<double>() - mean;
    u[j] = centred.dot(axis_u);
    v[j] = centred.dot(axis_v);
  }
  const auto [u_min, u_max] = std::minmax_element(u.begin(), u.end());
  const auto [v_min, v_max] = std::minmax_element(v.begin(), v.end());
  const double extent_u = std::max(*u_max - *u_min, 1e-9);
  const double extent_v = std::max(*v_max - *v_min, 1e-9);
  // The grid with the most cells (at most num_clusters), then the squarest cells.
  int grid_u = 1;
  int grid_v = 1;
  double best_aspect = std::numeric_limits<double>::infinity();
  for (int candidate_u = 1; candidate_u <= num_clusters; ++candidate_u) {
    const int candidate_v = num_clusters / candidate_u;
    const double aspect = std::abs(std::log((extent_u / candidate_u) / (extent_v / candidate_v)));
    if (candidate_u * candidate_v > grid_u * grid_v ||
        (candidate_u * candidate_v == grid_u * grid_v && aspect < best_aspect)) {
      grid_u = candidate_u;
      grid_v = candidate_v;
      best_aspect = aspect;
    }
  }
  std::vector<int> cell(n);
  for (int j = 0; j < n; ++j) {
    const int iu = std::min(grid_u - 1, static_cast<int>((u[j] - *u_min) / extent_u * grid_u));
    const int iv = std::min(grid_v - 1, static_cast<int>((v[j] - *v_min) / extent_v * grid_v));
    const int column = iv % 2 == 0 ? iu : grid_u - 1 - iu;  // serpentine chain order
    cell[j] = iv * grid_u + column;
  }
  std::vector<int> renumber(static_cast<std::size_t>(grid_u) * grid_v, -1);
  std::vector<int> sorted_cells = cell;
  std::sort(sorted_cells.begin(), sorted_cells.end());
  sorted_cells.erase(std::unique(sorted_cells.begin(), sorted_cells.end()), sorted_cells.end());
  for (std::size_t i = 0; i < sorted_cells.size(); ++i) {
    renumber[sorted_cells[i]] = static_cast<int>(i);
  }
  for (int j = 0; j < n; ++j) cluster[j] = renumber[cell[j]];
  return cluster;
}

ZEstimate EstimatePaperLogZ(int n, const LogWeightFn& log_weight, const PaperProposal& proposal,
                            std::int64_t n_samples, std::uint64_t seed, int threads) {
  std::string error;
  if (!proposal.IsValid(n, &error)) throw std::invalid_argument("paper estimator: " + error);
  if (n_samples < 2) throw std::invalid_argument("paper estimator: n_samples must be >= 2");
  if (threads < 1) throw std::invalid_argument("paper estimator: threads must be >= 1");
  const int clusters = proposal.NumClusters();
  const double sigma = std::sqrt(proposal.sigma2);
  const double log_norm = std::log(sigma) + kLogSqrtTwoPi;  // −log N(0; 0, σ²)
  const std::int64_t chunks = (n_samples + kChunk - 1) / kChunk;
  std::vector<LogAccumulator> full(chunks);
  std::vector<LogAccumulator> gap(chunks);
  // One fixed chunk per index (size 1): chunk = begin.
  base::ParallelFor(static_cast<std::size_t>(chunks), 1, threads,
                    [&](std::size_t begin, std::size_t) {
                      const auto chunk = static_cast<std::int64_t>(begin);
                      std::mt19937_64 rng(MixSeed(seed, 0x9a9e700000ull + chunk));
                      std::normal_distribution<double> normal(0.0, 1.0);
                      std::uniform_real_distribution<double> uniform(0.0, 1.0);
                      std::vector<double> x(clusters);
                      std::vector<double> r(clusters, 0.0);
                      std::vector<double> t(n);
                      const std::int64_t count = std::min(kChunk, n_samples - chunk * kChunk);
                      for (std::int64_t s = 0; s < count; ++s) {
                        // Eq. 8: X_0 ~ N(k, σ²), X_i = X_{i−1} + W·r_i, r_i ~ N(0, σ²).
                        const double z0 = normal(rng);
                        x[0] = proposal.k + sigma * z0;
                        const double log_p_x0 = -0.5 * z0 * z0 - log_norm;
                        double log_p_steps = 0.0;  // Eq. 9–10: Π N(r_i; 0, σ²), the density of r
                        for (int i = 1; i < clusters; ++i) {
                          const double z = normal(rng);
                          r[i] = sigma * z;
                          x[i] = x[i - 1] + proposal.step_weight * r[i];
                          log_p_steps += -0.5 * z * z - log_norm;
                        }
                        for (int j = 0; j < n; ++j) {
                          const int i = proposal.cluster[j];
                          if (!proposal.per_point || i == 0) {
                            t[j] = x[i];
                          } else {
                            // Eq. 11: p_j = X_{i−1} + W2·U(0,1)·r, one uniform per point.
                            t[j] = x[i - 1] + proposal.roughness_weight * uniform(rng) * r[i];
                          }
                        }
                        const double log_f = log_weight(t.data());
                        full[chunk].Add(log_f - log_p_x0 - log_p_steps);
                        gap[chunk].Add(log_f - log_p_steps);
                      }
                    });
  LogAccumulator total_full;
  LogAccumulator total_gap;
  for (std::int64_t c = 0; c < chunks; ++c) {
    total_full.Merge(full[c]);
    total_gap.Merge(gap[c]);
  }
  ZEstimate estimate;
  estimate.log_z = total_full.LogMean();
  estimate.std_error = total_full.LogStdError();
  estimate.ess = total_full.Ess();
  estimate.n_samples = total_full.count;
  estimate.log_gap = total_gap.LogMean();
  estimate.gap_std_error = total_gap.LogStdError();
  return estimate;
}

double PaperGapTargetLog(int n, const LogWeightFn& log_weight, const PaperProposal& proposal,
                         double gap_limit, int nodes, int threads) {
  std::string error;
  if (!proposal.IsValid(n, &error)) throw std::invalid_argument("paper target: " + error);
  if (proposal.per_point) {
    throw std::invalid_argument(
        "paper target: the per-point (damaged) proposal targets a divergent integral");
  }
  const int clusters = proposal.NumClusters();
  if (clusters < 2 || clusters > 6) {
    throw std::invalid_argument("paper target: needs 2..6 clusters, has " +
                                std::to_string(clusters));
  }
  // The weight as a function of the c cluster values.
  const LogWeightFn reduced = [&](const double* x) {
    std::vector<double> t(n);
    for (int j = 0; j < n; ++j) t[j] = x[proposal.cluster[j]];
    return log_weight(t.data());
  };
  const ShiftQuotientIntegrals integrals =
      ExactShiftQuotient(clusters, reduced, gap_limit, nodes, threads);
  return integrals.log_mass - (clusters - 1) * std::log(proposal.step_weight);
}

}  // namespace thermo::core
