// ctest `convergence` (short version of bench/core/convergence_bench.cpp): the
// best box estimator of Z (randomized Sobol') against the exact reference for
// n = 4 and every label — fitted log-log slope of the RMSE vs N must be ≤ −0.4,
// and the 95 % intervals over R = 200 independent replicates must cover the
// truth at a rate consistent with 0.95 (two-sided exact binomial test, 1 %).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"
#include "thermo/core/exact_z.h"

namespace thermo::core {
namespace {

constexpr int kReplicates = 200;
constexpr int kSobolScrambles = 16;
constexpr double kT15 = 2.131449546;  // 0.975 quantile of Student t with 15 d.o.f.

NeighbourGraph Graph4() {
  std::vector<Eigen::Vector3f> points;
  for (int j = 0; j < 4; ++j) {
    points.emplace_back(static_cast<float>(j) + 0.01f * j * j, 0.3f * static_cast<float>(j % 2),
                        0.0f);
  }
  return BuildNeighbourGraph(points, 2);
}

// Two-sided exact binomial p-value of `successes` out of `trials` at rate p.
double BinomialTwoSidedP(int successes, int trials, double p) {
  std::vector<double> pmf(trials + 1);
  for (int k = 0; k <= trials; ++k) {
    pmf[k] =
        std::exp(std::lgamma(trials + 1.0) - std::lgamma(k + 1.0) - std::lgamma(trials - k + 1.0) +
                 k * std::log(p) + (trials - k) * std::log1p(-p));
  }
  double total = 0.0;
  for (int k = 0; k <= trials; ++k) {
    if (pmf[k] <= pmf[successes] * (1.0 + 1e-9)) total += pmf[k];
  }
  return std::min(1.0, total);
}

TEST(Convergence, BinomialTestIsCalibrated) {
  EXPECT_GT(BinomialTwoSidedP(190, 200, 0.95), 0.5);
  EXPECT_LT(BinomialTwoSidedP(175, 200, 0.95), 0.01);
  EXPECT_LT(BinomialTwoSidedP(200, 200, 0.5), 1e-50);
}

TEST(Convergence, SobolSlopeAndCoverageForEveryLabel) {
  const NeighbourGraph graph = Graph4();
  const double box_width = 3.0;
  const std::vector<std::int64_t> sizes = {256, 1024, 4096, 16384};
  for (WindowLabel label : {WindowLabel::kClosed, WindowLabel::kOpen, WindowLabel::kDamaged}) {
    const LogWeightFn log_weight = LabelLogWeight(label, PaperEnergyParams(label), graph);
    const double exact = ExactBoxLogZ(4, log_weight, box_width, 14);
    std::vector<double> log_n;
    std::vector<double> log_rmse;
    int covered = 0;
    for (std::int64_t n_samples : sizes) {
      double squared_error = 0.0;
      for (int r = 0; r < kReplicates; ++r) {
        BoxEstimatorOptions options;
        options.kind = ZEstimatorKind::kSobol;
        options.n_samples = n_samples;
        options.replicates = kSobolScrambles;
        options.seed = 1000003ull * static_cast<std::uint64_t>(n_samples) + r;
        const ZEstimate estimate = EstimateBoxLogZ(4, log_weight, box_width, options);
        const double error = estimate.log_z - exact;
        squared_error += error * error;
        if (n_samples == 4096 && std::abs(error) <= kT15 * estimate.std_error) ++covered;
      }
      log_n.push_back(std::log(static_cast<double>(n_samples)));
      log_rmse.push_back(0.5 * std::log(squared_error / kReplicates));
    }
    // Least-squares slope of log RMSE on log N.
    double mean_x = 0.0;
    double mean_y = 0.0;
    for (std::size_t i = 0; i < log_n.size(); ++i) {
      mean_x += log_n[i] / log_n.size();
      mean_y += log_rmse[i] / log_n.size();
    }
    double sxy = 0.0;
    double sxx = 0.0;
    for (std::size_t i = 0; i < log_n.size(); ++i) {
      sxy += (log_n[i] - mean_x) * (log_rmse[i] - mean_y);
      sxx += (log_n[i] - mean_x) * (log_n[i] - mean_x);
    }
    const double slope = sxy / sxx;
    const double p_value = BinomialTwoSidedP(covered, kReplicates, 0.95);
    std::printf("%-8s slope %.3f coverage %d/%d (p = %.3g)\n", ToString(label), slope, covered,
                kReplicates, p_value);
    EXPECT_LE(slope, -0.4) << ToString(label);
    EXPECT_GE(p_value, 0.01) << ToString(label) << " coverage " << covered << "/" << kReplicates;
  }
}

}  // namespace
}  // namespace thermo::core
