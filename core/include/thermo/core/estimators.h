// Monte Carlo estimators of the normalization constant Z of a label's
// Boltzmann distribution (paper Eq. 6–7, Section IV-B/C, docs/z-math.md):
//  - the paper's Markov-chain proposal of Eq. 8–11, implemented as published;
//  - uniform Monte Carlo and randomized (linearly scrambled + digitally
//    shifted) Sobol' quasi-Monte Carlo on the box B = [c − Δ/2, c + Δ/2]^n;
//  - annealed importance sampling (Neal 2001) from the uniform law on B.
// Box estimators return log Z_B = n·log Δ + log E_{U(B)}[exp(−E/T)]. Every draw
// comes from the seed in the options and results do not depend on the thread
// count (fixed chunks, per-chunk seeds, reduction in chunk order).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/exact_z.h"

namespace thermo::core {

// One estimate of log Z. std_error is the standard error of log Z by the delta
// method (se(Ẑ)/Ẑ); ess = (Σw)²/Σw² over the importance weights (for Sobol'
// over all points, for AIS over chains); n_samples counts energy evaluations.
struct ZEstimate {
  double log_z = 0.0;
  double std_error = 0.0;
  double ess = 0.0;
  std::int64_t n_samples = 0;
  // Paper estimator only: the same average without the X_0 factor
  // 1/N(X_0; k, σ²), i.e. an estimate of what the chain's increments target
  // (see EstimatePaperLogZ), with its own delta-method standard error.
  double log_gap = 0.0;
  double gap_std_error = 0.0;
};

enum class ZEstimatorKind { kPaper, kUniform, kSobol, kAis };
const char* ToString(ZEstimatorKind kind);  // "paper" | "uniform" | "sobol" | "ais"

// log w(t) = −E_L(t)/T_L over the graph's points (copies the graph).
LogWeightFn LabelLogWeight(WindowLabel label, const EnergyParams& params,
                           const NeighbourGraph& graph);

// ---------------------------------------------------------------------------
// Box estimators.

struct BoxEstimatorOptions {
  ZEstimatorKind kind = ZEstimatorKind::kSobol;  // kUniform, kSobol or kAis
  std::int64_t n_samples = 100000;               // energy evaluations in total
  std::uint64_t seed = 0;
  int threads = 1;
  int replicates = 16;        // Sobol': independent scramblings (standard error from their spread)
  int ais_temperatures = 16;  // AIS: intermediate inverse temperatures β_k = (k/K)^3
  int ais_steps = 1;          // AIS: Metropolis steps per temperature
  bool IsValid(std::string* error) const;
};

// log Z over [0, Δ]^n of w (shift invariance makes the centre irrelevant).
// Throws std::invalid_argument on invalid options, n < 1 or Δ <= 0.
ZEstimate EstimateBoxLogZ(int n, const LogWeightFn& log_weight, double box_width,
                          const BoxEstimatorOptions& options);

// Randomized Sobol' points in [0,1)^dims: primitive polynomials over GF(2)
// enumerated by degree (dimension 0 is van der Corput), initial direction
// numbers m_k odd and < 2^k drawn from a fixed generator, then a random linear
// matrix scramble and digital shift per `scramble_seed` (Matoušek 1998); Gray
// code order. Supports up to 4096 dimensions.
class SobolSequence {
 public:
  SobolSequence(int dims, std::uint64_t scramble_seed);
  int dims() const { return dims_; }
  // Writes point `index` to u[0..dims).
  void Point(std::uint64_t index, double* u) const;
  // Starts sequential generation at `index`; Next() then yields index, index+1, ...
  void Seek(std::uint64_t index);
  void Next(double* u);

 private:
  int dims_;
  std::vector<std::uint32_t> directions_;  // dims × 32, scrambled
  std::vector<std::uint32_t> shift_;       // digital shift per dimension
  std::vector<std::uint32_t> state_;       // current Gray-code point
  std::uint64_t next_index_ = 0;
};

// ---------------------------------------------------------------------------
// The paper's estimator (Section IV-C).
//
// Sampling, as published: X_0 ~ N(k, σ²), X_i = X_{i−1} + W·r_i with
// r_i ~ N(0, σ²) for clusters i = 1..c−1 in chain order (Eq. 8); every point of
// cluster i takes X_i (closed, open) or, for damaged windows,
// p_j = X_{i−1} + W2·u_j·r_i with u_j ~ U(0,1) per point (Eq. 11; cluster 0 points
// take X_0). The weight is exp(−E(t)/T)/p with p of Eq. 9–10:
// p = N(X_0; k, σ²)·Π N(r_i; 0, σ²), the density of r, not of the step W·r_i.
//
// What it really integrates (derived in core/README.md): p is exactly the
// density of the draws (X_0, r, u), so E[weight] = ∫_ℝ dX_0 ∫ dr ∫ du w(t(X_0,r,u)).
// The X_0 integral diverges (every energy is shift invariant): the published
// estimator has infinite expectation for every label and its sample mean grows
// like log N. Without the X_0 factor ("gap" estimate) the target is
//   G = ∫_{ℝ^{c−1}} w(t(0, r)) dr = W^{−(c−1)} · ∫ w dδ over cluster steps δ,
// finite for closed/open (smoothness confines the steps) and computed exactly
// by PaperGapTargetLog; for damaged it diverges too (E_D → 0 at large steps).
struct PaperProposal {
  std::vector<int> cluster;       // cluster index per point, 0..c−1 in chain order
  double step_weight = 1.0;       // W of Eq. 8
  double sigma2 = 0.3;            // σ² of Eq. 8
  double k = 0.0;                 // mean of X_0 (irrelevant by shift invariance)
  bool per_point = false;         // damaged rule of Eq. 11
  double roughness_weight = 5.0;  // W2 of Eq. 11 (not published; our choice)
  int NumClusters() const;
  bool IsValid(int n, std::string* error) const;
};

// The published proposal for a label: closed W = 1, σ² = 0.3; open W = 20,
// σ² = 0.3; damaged W = 1, σ² = 0.3, per-point rule with W2 = 5 (the paper gives
// no W/W2 for damaged; these are ours).
PaperProposal PaperProposalFor(WindowLabel label, std::vector<int> cluster);

// Spatial clusters for the proposal: the points' principal plane is cut into a
// grid of at most num_clusters cells (most cells, then squarest), visited in serpentine order so
// consecutive clusters are neighbours; empty cells are dropped.
// Precondition: points non-empty, num_clusters >= 1.
std::vector<int> PaperClusters(const std::vector<Eigen::Vector3f>& points, int num_clusters);

// The paper's estimator with n_samples draws (n_samples = energy evaluations).
// Throws std::invalid_argument on an invalid proposal or n_samples < 2.
ZEstimate EstimatePaperLogZ(int n, const LogWeightFn& log_weight, const PaperProposal& proposal,
                            std::int64_t n_samples, std::uint64_t seed, int threads = 1);

// Exact log G (see above) for closed/open proposals with 2..6 clusters:
// −(c−1)·log W + log ∫ w dδ by ExactShiftQuotient over the cluster values with
// the step space cut at gap_limit (choose it where w is negligible).
// Throws std::invalid_argument for per-point proposals or c outside [2, 6].
double PaperGapTargetLog(int n, const LogWeightFn& log_weight, const PaperProposal& proposal,
                         double gap_limit, int nodes, int threads = 1);

}  // namespace thermo::core
