// Z estimators (core/src/estimator_*.cpp, sampler_sobol.cpp) against the exact
// references: every box estimator within 3 standard errors of the exact log Z
// at N = 1e5 for n = 2..5 and each label; the paper's estimator against the
// exact value of what it really targets; Sobol' net properties; thread-count
// independence.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "thermo/core/estimators.h"
#include "thermo/core/exact_z.h"

namespace thermo::core {
namespace {

constexpr double kBoxWidth = 3.0;

// Points on a slightly bent line, so the K-NN graph is a proper (not complete) graph.
std::vector<Eigen::Vector3f> LinePoints(int n) {
  std::vector<Eigen::Vector3f> points;
  for (int j = 0; j < n; ++j) {
    points.emplace_back(static_cast<float>(j) + 0.01f * j * j, 0.3f * static_cast<float>(j % 2),
                        0.0f);
  }
  return points;
}

NeighbourGraph TestGraph(int n) {
  return n <= 3 ? CompleteGraph(n) : BuildNeighbourGraph(LinePoints(n), 2);
}

// Exact log Z per (n, label), computed once per test binary.
double ExactLogZ(int n, WindowLabel label) {
  static std::map<std::pair<int, int>, double> cache;
  const auto key = std::make_pair(n, static_cast<int>(label));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const double value = ExactBoxLogZ(
      n, LabelLogWeight(label, PaperEnergyParams(label), TestGraph(n)), kBoxWidth, 12, 2);
  cache[key] = value;
  return value;
}

struct Case {
  ZEstimatorKind kind;
  WindowLabel label;
  int n;
};

class BoxEstimatorVsExact : public ::testing::TestWithParam<Case> {};

TEST_P(BoxEstimatorVsExact, WithinThreeStandardErrorsAtHundredThousandSamples) {
  const Case c = GetParam();
  BoxEstimatorOptions options;
  options.kind = c.kind;
  options.n_samples = 100000;
  options.seed = 2024;
  options.replicates = 32;
  const LogWeightFn log_weight =
      LabelLogWeight(c.label, PaperEnergyParams(c.label), TestGraph(c.n));
  const ZEstimate estimate = EstimateBoxLogZ(c.n, log_weight, kBoxWidth, options);
  const double exact = ExactLogZ(c.n, c.label);
  EXPECT_GT(estimate.std_error, 0.0);
  EXPECT_LT(estimate.std_error, 0.05);
  EXPECT_LT(std::abs(estimate.log_z - exact), 3.0 * estimate.std_error)
      << ToString(c.kind) << " " << ToString(c.label) << " n=" << c.n << " estimate "
      << estimate.log_z << " exact " << exact << " se " << estimate.std_error;
  EXPECT_GT(estimate.ess, 1.0);
  EXPECT_LE(estimate.n_samples, options.n_samples);
  EXPECT_GE(estimate.n_samples, options.n_samples * 9 / 10);
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (ZEstimatorKind kind :
       {ZEstimatorKind::kUniform, ZEstimatorKind::kSobol, ZEstimatorKind::kAis}) {
    for (WindowLabel label : {WindowLabel::kClosed, WindowLabel::kOpen, WindowLabel::kDamaged}) {
      for (int n = 2; n <= 5; ++n) cases.push_back({kind, label, n});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllLabels, BoxEstimatorVsExact, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(ToString(info.param.kind)) + "_" +
                                  ToString(info.param.label) + "_n" + std::to_string(info.param.n);
                         });

TEST(BoxEstimators, SobolBeatsUniformOnSmoothIntegrand) {
  // Same budget, n = 3 closed: randomized QMC's spread over replicates is smaller.
  const LogWeightFn log_weight =
      LabelLogWeight(WindowLabel::kClosed, PaperEnergyParams(WindowLabel::kClosed), TestGraph(3));
  BoxEstimatorOptions options;
  options.n_samples = 1 << 16;
  options.kind = ZEstimatorKind::kUniform;
  const double uniform_se = EstimateBoxLogZ(3, log_weight, kBoxWidth, options).std_error;
  options.kind = ZEstimatorKind::kSobol;
  const double sobol_se = EstimateBoxLogZ(3, log_weight, kBoxWidth, options).std_error;
  EXPECT_LT(sobol_se, 0.2 * uniform_se);
}

TEST(BoxEstimators, ResultsDoNotDependOnThreadCount) {
  const LogWeightFn log_weight =
      LabelLogWeight(WindowLabel::kOpen, PaperEnergyParams(WindowLabel::kOpen), TestGraph(4));
  for (ZEstimatorKind kind :
       {ZEstimatorKind::kUniform, ZEstimatorKind::kSobol, ZEstimatorKind::kAis}) {
    BoxEstimatorOptions options;
    options.kind = kind;
    options.n_samples = 20000;
    options.seed = 9;
    options.threads = 1;
    const ZEstimate one = EstimateBoxLogZ(4, log_weight, kBoxWidth, options);
    options.threads = 2;
    const ZEstimate two = EstimateBoxLogZ(4, log_weight, kBoxWidth, options);
    EXPECT_EQ(one.log_z, two.log_z) << ToString(kind);
    EXPECT_EQ(one.std_error, two.std_error) << ToString(kind);
    options.threads = 3;
    const ZEstimate three = EstimateBoxLogZ(4, log_weight, kBoxWidth, options);
    EXPECT_EQ(one.log_z, three.log_z) << ToString(kind);
    EXPECT_EQ(one.std_error, three.std_error) << ToString(kind);
    options.seed = 10;
    EXPECT_NE(EstimateBoxLogZ(4, log_weight, kBoxWidth, options).log_z, one.log_z)
        << ToString(kind);
  }
}

TEST(BoxEstimators, RejectBadOptions) {
  const LogWeightFn log_weight =
      LabelLogWeight(WindowLabel::kOpen, PaperEnergyParams(WindowLabel::kOpen), TestGraph(3));
  BoxEstimatorOptions options;
  options.n_samples = 1;
  EXPECT_THROW(EstimateBoxLogZ(3, log_weight, 1.0, options), std::invalid_argument);
  options.n_samples = 100;
  EXPECT_THROW(EstimateBoxLogZ(3, log_weight, -1.0, options), std::invalid_argument);
  options.kind = ZEstimatorKind::kPaper;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("uniform, sobol or ais"), std::string::npos);
}

TEST(Sobol, EveryScrambledBlockIsANet) {
  // Dimensions 0 and 1 of Sobol' form a (0, 2)-sequence, preserved by linear
  // scrambling + digital shift: each block of 2^m points has exactly one point
  // in every elementary box of area 2^-m; every 1-D projection is stratified.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SobolSequence sobol(8, seed);
    const int m = 6;
    const int points = 1 << m;
    std::vector<double> u(8);
    for (int block = 0; block < 3; ++block) {
      std::vector<std::vector<double>> block_points;
      for (int i = 0; i < points; ++i) {
        sobol.Point(static_cast<std::uint64_t>(block) * points + i, u.data());
        block_points.push_back(u);
      }
      for (int dim = 0; dim < 8; ++dim) {
        std::set<int> cells;
        for (const auto& p : block_points) cells.insert(static_cast<int>(p[dim] * points));
        EXPECT_EQ(static_cast<int>(cells.size()), points) << "dim " << dim;
      }
      for (int a = 0; a <= m; ++a) {
        std::set<std::pair<int, int>> boxes;
        for (const auto& p : block_points) {
          boxes.insert(
              {static_cast<int>(p[0] * (1 << a)), static_cast<int>(p[1] * (1 << (m - a)))});
        }
        EXPECT_EQ(static_cast<int>(boxes.size()), points) << "a=" << a;
      }
    }
  }
}

TEST(Sobol, SequentialMatchesRandomAccessAndSeedsDiffer) {
  SobolSequence a(20, 5);
  SobolSequence b(20, 6);
  std::vector<double> sequential(20);
  std::vector<double> direct(20);
  a.Seek(1000);
  for (std::uint64_t i = 1000; i < 1100; ++i) {
    a.Next(sequential.data());
    a.Point(i, direct.data());
    EXPECT_EQ(sequential, direct);
  }
  b.Point(5, direct.data());
  a.Point(5, sequential.data());
  EXPECT_NE(sequential, direct);
  EXPECT_THROW(SobolSequence(0, 1), std::invalid_argument);
}

// --- The paper's estimator ---------------------------------------------------

TEST(PaperEstimator, GapPartMatchesAnalyticGaussianTarget) {
  // Closed energy with a_smooth = 0 on 6 points in 3 clusters of 2: the gap
  // target W^-(c-1)·∫exp(−δᵀQδ)dδ is Gaussian. W = 20 (the open proposal) keeps
  // the weights' variance finite here, so the 3-s.e. test is meaningful.
  const int n = 6;
  EnergyParams params;
  params.a_var = 0.05;
  const LogWeightFn log_weight = LabelLogWeight(WindowLabel::kClosed, params, CompleteGraph(n));
  PaperProposal proposal = PaperProposalFor(WindowLabel::kOpen, {0, 0, 1, 1, 2, 2});
  ASSERT_EQ(proposal.step_weight, 20.0);
  // Σ_j (t_j − μ)² = 2·Σ_i (X_i − X̄)², X = L·δ.
  Eigen::Matrix<double, 3, 2> lower;
  lower << 0, 0, 1, 0, 1, 1;
  const Eigen::Matrix3d centring = Eigen::Matrix3d::Identity() - Eigen::Matrix3d::Constant(1.0 / 3);
  const Eigen::Matrix2d q = (params.a_var / n) * 2.0 * lower.transpose() * centring * lower;
  const double log_gaussian = std::log(M_PI) - 0.5 * std::log(q.determinant());
  const double target = log_gaussian - 2.0 * std::log(proposal.step_weight);
  // The quadrature version of the same target.
  EXPECT_NEAR(PaperGapTargetLog(n, log_weight, proposal, 400.0, 16), target, 1e-8);

  const ZEstimate estimate = EstimatePaperLogZ(n, log_weight, proposal, 200000, 77);
  EXPECT_LT(std::abs(estimate.log_gap - target), 3.0 * estimate.gap_std_error)
      << estimate.log_gap << " vs " << target << " se " << estimate.gap_std_error;
  EXPECT_LT(estimate.gap_std_error, 0.02);
}

TEST(PaperEstimator, OpenProposalTargetsTheRescaledStepIntegral) {
  // The published open configuration (W = 20, σ² = 0.3, Table II energy): its
  // gap part estimates W^-(c-1)·∫ w dδ, not ∫ w dδ.
  const int n = 6;
  const NeighbourGraph graph = BuildNeighbourGraph(LinePoints(n), 2);
  const LogWeightFn log_weight =
      LabelLogWeight(WindowLabel::kOpen, PaperEnergyParams(WindowLabel::kOpen), graph);
  const PaperProposal proposal = PaperProposalFor(WindowLabel::kOpen, {0, 0, 1, 1, 2, 2});
  const double target = PaperGapTargetLog(n, log_weight, proposal, 400.0, 16);
  const ZEstimate estimate = EstimatePaperLogZ(n, log_weight, proposal, 200000, 78);
  EXPECT_LT(std::abs(estimate.log_gap - target), 3.0 * estimate.gap_std_error)
      << estimate.log_gap << " vs " << target << " se " << estimate.gap_std_error;
  // W = 20 with 3 clusters: the unscaled integral is 2·log 20 ≈ 6 nats larger.
  EXPECT_GT(std::abs(estimate.log_gap - (target + 2.0 * std::log(20.0))), 1.0);
}

TEST(PaperEstimator, FullEstimateHasInfiniteExpectationAndDrifts) {
  // E[1/N(X_0; k, σ²)] = ∫ dX_0 = ∞: the published estimate keeps growing with
  // N (like log N) although its gap part converges. Medians over 21 seeds.
  const int n = 6;
  const NeighbourGraph graph = BuildNeighbourGraph(LinePoints(n), 2);
  const LogWeightFn log_weight =
      LabelLogWeight(WindowLabel::kOpen, PaperEnergyParams(WindowLabel::kOpen), graph);
  const PaperProposal proposal = PaperProposalFor(WindowLabel::kOpen, {0, 0, 1, 1, 2, 2});
  auto medians = [&](std::int64_t samples) {
    std::vector<double> full;
    std::vector<double> gap;
    for (int seed = 0; seed < 21; ++seed) {
      const ZEstimate e = EstimatePaperLogZ(n, log_weight, proposal, samples, 500 + seed);
      full.push_back(e.log_z);
      gap.push_back(e.log_gap);
    }
    std::sort(full.begin(), full.end());
    std::sort(gap.begin(), gap.end());
    return std::make_pair(full[10], gap[10]);
  };
  const auto small = medians(100);
  const auto large = medians(100000);
  EXPECT_GT(large.first - small.first, 0.3);               // full estimate drifts up
  EXPECT_LT(std::abs(large.second - small.second), 0.15);  // gap part settles
}

TEST(PaperEstimator, ClustersAreContiguousInChainOrder) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) points.emplace_back(0.17f * i, 0.0f, 0.16f * j);
  }
  const std::vector<int> cluster = PaperClusters(points, 8);
  std::vector<Eigen::Vector3d> centroid(8, Eigen::Vector3d::Zero());
  std::vector<int> size(8, 0);
  for (int j = 0; j < 64; ++j) {
    ASSERT_GE(cluster[j], 0);
    ASSERT_LT(cluster[j], 8);
    centroid[cluster[j]] += points[j].cast<double>();
    ++size[cluster[j]];
  }
  for (int c = 0; c < 8; ++c) {
    ASSERT_GT(size[c], 0);
    centroid[c] /= size[c];
  }
  for (int c = 1; c < 8; ++c) EXPECT_LT((centroid[c] - centroid[c - 1]).norm(), 0.7) << c;
}

TEST(PaperEstimator, DeterministicAcrossThreadsAndRejectsBadProposal) {
  const int n = 12;
  const NeighbourGraph graph = BuildNeighbourGraph(LinePoints(n), 3);
  const LogWeightFn log_weight =
      LabelLogWeight(WindowLabel::kDamaged, PaperEnergyParams(WindowLabel::kDamaged), graph);
  const PaperProposal proposal =
      PaperProposalFor(WindowLabel::kDamaged, {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3});
  const ZEstimate one = EstimatePaperLogZ(n, log_weight, proposal, 5000, 3, 1);
  const ZEstimate two = EstimatePaperLogZ(n, log_weight, proposal, 5000, 3, 2);
  EXPECT_EQ(one.log_z, two.log_z);
  EXPECT_EQ(one.log_gap, two.log_gap);
  PaperProposal bad = proposal;
  bad.cluster[0] = 7;
  EXPECT_THROW(EstimatePaperLogZ(n, log_weight, bad, 100, 1), std::invalid_argument);
  EXPECT_THROW(PaperGapTargetLog(n, log_weight, proposal, 10.0, 8), std::invalid_argument);
}

}  // namespace
}  // namespace thermo::core
