// ctest `convergence_check` (labels unit, convergence; the short version of
// bench/core/convergence_bench.cpp): the box estimators of Z against the exact
// reference for n = 4 and every label, R = 200 independent replicates at each
// N in {256, 1024, 4096, 16384}. Each bound below is one that a plain Monte
// Carlo estimator, or a Sobol' estimator off by one standard error, misses:
//  - Sobol' RMSE at N = 4096 at least kMin*RmseRatio times below uniform's;
//  - the fitted log-log slope of Sobol' RMSE vs N at most kMaxSmoothSlope for
//    the smooth labels (closed, open) and kMaxDamagedSlope for damaged, whose
//    energy n/R has a kink at every t_j = t_k;
//  - the 95 % intervals (Sobol': t with 15 d.o.f. over 16 scramblings;
//    uniform: normal) cover the truth at every N at a rate consistent with
//    0.95 (two-sided exact binomial test at level kAlpha per cell);
//  - the mean error over the replicates is zero within kMeanErrorZ standard
//    errors of that mean, at every N, for both estimators.
// The reference is ExactBoxLogZ with enough nodes that its own error is far
// below the smallest standard error of a mean error tested here (checked in
// ExactReferenceIsConverged).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"
#include "thermo/core/exact_z.h"

namespace thermo::core {
namespace {

constexpr int kN = 4;
constexpr double kBoxWidth = 3.0;
constexpr int kReplicates = 200;
constexpr int kSobolScrambles = 16;
constexpr double kT15 = 2.131449546;  // 0.975 quantile of Student t with 15 d.o.f.
constexpr double kZ975 = 1.959963985;
constexpr std::array<std::int64_t, 4> kSizes = {256, 1024, 4096, 16384};
constexpr int kExactNodes = 24;
// Bounds, from the measured values (R = 200, these seeds; core/README.md) with
// a margin of at least 4 of their standard errors (RMSE ±5 %, ratio ±7 %,
// slope ±0.02): RMSE uniform / Sobol' at N = 4096 is 8.8 (closed), 7.2 (open),
// 2.5 (damaged); the Sobol' slopes are −1.04, −1.04, −0.71 (uniform: −0.50).
constexpr double kMinSmoothRmseRatio = 5.0;
constexpr double kMinDamagedRmseRatio = 1.8;
constexpr double kMaxSmoothSlope = -0.85;
constexpr double kMaxDamagedSlope = -0.62;
constexpr double kAlpha = 1e-3;  // 3 labels × 4 sizes × 2 estimators = 24 cells
constexpr double kMeanErrorZ = 4.0;

NeighbourGraph Graph4() {
  std::vector<Eigen::Vector3f> points;
  for (int j = 0; j < kN; ++j) {
    points.emplace_back(static_cast<float>(j) + 0.01f * j * j, 0.3f * static_cast<float>(j % 2),
                        0.0f);
  }
  return BuildNeighbourGraph(points, 2);
}

LogWeightFn WeightOf(WindowLabel label) {
  return LabelLogWeight(label, PaperEnergyParams(label), Graph4());
}

double ExactLogZ(WindowLabel label) {
  static std::map<int, double> cache;
  auto it = cache.find(static_cast<int>(label));
  if (it != cache.end()) return it->second;
  return cache[static_cast<int>(label)] = ExactBoxLogZ(kN, WeightOf(label), kBoxWidth, kExactNodes);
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

// The replicates' errors at one N.
struct Cell {
  double rmse = 0.0;
  double mean_error = 0.0;
  double mean_error_se = 0.0;  // standard deviation of the errors / √R
  double mean_std_error = 0.0;
  int covered = 0;
};

// One estimator and label at every N of kSizes (computed once per binary).
const std::vector<Cell>& Study(ZEstimatorKind kind, WindowLabel label) {
  static std::map<std::pair<int, int>, std::vector<Cell>> cache;
  const auto key = std::make_pair(static_cast<int>(kind), static_cast<int>(label));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const LogWeightFn log_weight = WeightOf(label);
  const double exact = ExactLogZ(label);
  const double quantile = kind == ZEstimatorKind::kSobol ? kT15 : kZ975;
  std::vector<Cell> cells;
  for (const std::int64_t n_samples : kSizes) {
    Cell cell;
    double sum = 0.0, sum_squares = 0.0, sum_se = 0.0;
    for (int r = 0; r < kReplicates; ++r) {
      BoxEstimatorOptions options;
      options.kind = kind;
      options.n_samples = n_samples;
      options.replicates = kSobolScrambles;
      options.seed = 1000003ull * static_cast<std::uint64_t>(n_samples) + r;
      const ZEstimate estimate = EstimateBoxLogZ(kN, log_weight, kBoxWidth, options);
      const double error = estimate.log_z - exact;
      sum += error;
      sum_squares += error * error;
      sum_se += estimate.std_error;
      if (std::abs(error) <= quantile * estimate.std_error) ++cell.covered;
    }
    cell.rmse = std::sqrt(sum_squares / kReplicates);
    cell.mean_error = sum / kReplicates;
    const double variance =
        (sum_squares - kReplicates * cell.mean_error * cell.mean_error) / (kReplicates - 1);
    cell.mean_error_se = std::sqrt(std::max(variance, 0.0) / kReplicates);
    cell.mean_std_error = sum_se / kReplicates;
    std::printf(
        "%-7s %-8s N %6lld  RMSE %.3e  mean error %+.2e (%+.2f se)  mean s.e. %.3e  "
        "coverage %d/%d\n",
        ToString(kind), ToString(label), static_cast<long long>(n_samples), cell.rmse,
        cell.mean_error, cell.mean_error / cell.mean_error_se, cell.mean_std_error, cell.covered,
        kReplicates);
    cells.push_back(cell);
  }
  return cache[key] = cells;
}

// Least-squares slope of log RMSE on log N.
double Slope(const std::vector<Cell>& cells) {
  const std::size_t m = cells.size();
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    mean_x += std::log(static_cast<double>(kSizes[i])) / m;
    mean_y += std::log(cells[i].rmse) / m;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const double dx = std::log(static_cast<double>(kSizes[i])) - mean_x;
    sxy += dx * (std::log(cells[i].rmse) - mean_y);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

constexpr std::array<WindowLabel, 3> kLabels = {WindowLabel::kClosed, WindowLabel::kOpen,
                                                WindowLabel::kDamaged};
constexpr std::array<ZEstimatorKind, 2> kKinds = {ZEstimatorKind::kSobol, ZEstimatorKind::kUniform};

std::size_t IndexOf(std::int64_t n_samples) {
  for (std::size_t i = 0; i < kSizes.size(); ++i) {
    if (kSizes[i] == n_samples) return i;
  }
  return kSizes.size();
}

TEST(Convergence, BinomialTestIsCalibrated) {
  EXPECT_GT(BinomialTwoSidedP(190, 200, 0.95), 0.5);
  EXPECT_LT(BinomialTwoSidedP(175, 200, 0.95), 0.01);
  EXPECT_LT(BinomialTwoSidedP(200, 200, 0.5), 1e-50);
}

TEST(Convergence, ExactReferenceIsConverged) {
  // The reference's own error, bounded by its change from fewer nodes, must be
  // far below the smallest mean-error standard error tested (Sobol', N = 16384).
  for (const WindowLabel label : kLabels) {
    const double coarse = ExactBoxLogZ(kN, WeightOf(label), kBoxWidth, kExactNodes - 6);
    const double change = std::abs(ExactLogZ(label) - coarse);
    const double smallest = Study(ZEstimatorKind::kSobol, label).back().mean_error_se;
    std::printf("%-8s exact log Z %.12f, change from %d nodes %.2e, smallest se %.2e\n",
                ToString(label), ExactLogZ(label), kExactNodes - 6, change, smallest);
    EXPECT_LT(change, 0.1 * smallest) << ToString(label);
  }
}

TEST(Convergence, SobolBeatsUniformAndConvergesFaster) {
  const std::size_t at = IndexOf(4096);
  for (const WindowLabel label : kLabels) {
    const std::vector<Cell>& sobol = Study(ZEstimatorKind::kSobol, label);
    const std::vector<Cell>& uniform = Study(ZEstimatorKind::kUniform, label);
    const double ratio = uniform[at].rmse / sobol[at].rmse;
    const double slope = Slope(sobol);
    std::printf("%-8s RMSE uniform / Sobol' at N = 4096: %.2f; Sobol' slope %.3f, uniform %.3f\n",
                ToString(label), ratio, slope, Slope(uniform));
    const bool damaged = label == WindowLabel::kDamaged;
    EXPECT_GE(ratio, damaged ? kMinDamagedRmseRatio : kMinSmoothRmseRatio) << ToString(label);
    EXPECT_LE(slope, damaged ? kMaxDamagedSlope : kMaxSmoothSlope) << ToString(label);
  }
}

TEST(Convergence, IntervalsCoverAtEveryN) {
  for (const ZEstimatorKind kind : kKinds) {
    for (const WindowLabel label : kLabels) {
      const std::vector<Cell>& cells = Study(kind, label);
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const double p = BinomialTwoSidedP(cells[i].covered, kReplicates, 0.95);
        EXPECT_GE(p, kAlpha) << ToString(kind) << " " << ToString(label) << " N " << kSizes[i]
                             << ": coverage " << cells[i].covered << "/" << kReplicates;
      }
    }
  }
}

TEST(Convergence, ErrorsHaveZeroMean) {
  for (const ZEstimatorKind kind : kKinds) {
    for (const WindowLabel label : kLabels) {
      const std::vector<Cell>& cells = Study(kind, label);
      for (std::size_t i = 0; i < cells.size(); ++i) {
        EXPECT_LE(std::abs(cells[i].mean_error), kMeanErrorZ * cells[i].mean_error_se)
            << ToString(kind) << " " << ToString(label) << " N " << kSizes[i] << ": mean error "
            << cells[i].mean_error << ", its standard error " << cells[i].mean_error_se;
      }
    }
  }
}

}  // namespace
}  // namespace thermo::core
