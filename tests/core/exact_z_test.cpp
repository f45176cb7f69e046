// Exact Z references (core/src/exact_z.cpp): the ordering/simplex method
// against the iterated brute-force rule, its convergence in the node count, the
// closed-form Gaussian Z_C, and analytic one-gap integrals.
#include "thermo/core/exact_z.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"

namespace thermo::core {
namespace {

constexpr WindowLabel kLabels[] = {WindowLabel::kClosed, WindowLabel::kOpen, WindowLabel::kDamaged};

// A 5-point chain-like window whose K = 2 graph is not complete.
NeighbourGraph ChainGraph5() {
  std::vector<Eigen::Vector3f> points;
  for (int j = 0; j < 5; ++j) {
    points.emplace_back(static_cast<float>(j) + 0.01f * j * j, 0.3f * static_cast<float>(j % 2),
                        0.0f);
  }
  return BuildNeighbourGraph(points, 2);
}

TEST(GaussLegendre, IntegratesPolynomialsOfDegree2mMinus1Exactly) {
  std::vector<double> nodes;
  std::vector<double> weights;
  for (int m : {1, 2, 5, 16, 40}) {
    GaussLegendreRule(m, &nodes, &weights);
    for (int degree = 0; degree <= 2 * m - 1; ++degree) {
      double integral = 0.0;
      for (int i = 0; i < m; ++i) integral += weights[i] * std::pow(nodes[i], degree);
      EXPECT_NEAR(integral, 1.0 / (degree + 1), 1e-14) << "m=" << m << " degree=" << degree;
    }
  }
  EXPECT_THROW(GaussLegendreRule(0, &nodes, &weights), std::invalid_argument);
}

TEST(ExactZ, MatchesBruteForceForTwoAndThreePoints) {
  for (WindowLabel label : kLabels) {
    for (int n : {2, 3}) {
      const LogWeightFn log_weight =
          LabelLogWeight(label, PaperEnergyParams(label), CompleteGraph(n));
      for (double box_width : {0.7, 3.0}) {
        const double exact = ExactBoxLogZ(n, log_weight, box_width, 14);
        const double brute = BruteForceBoxLogZ(n, log_weight, box_width, n == 2 ? 16 : 8);
        EXPECT_NEAR(exact, brute, 1e-10 * std::abs(exact) + 1e-12)
            << ToString(label) << " n=" << n << " delta=" << box_width;
      }
    }
  }
}

TEST(ExactZ, TwoPointClosedMatchesAnalyticIntegral) {
  // n = 2, K = 1: t_1 − t_2 = g, S2 = g²/2, R = g, so with a_smooth = 0
  // Z = 2∫_0^Δ (Δ − g) exp(−a g²/4) dg, a closed form with erf.
  const double a = 0.8;
  const double box_width = 2.5;
  EnergyParams params;
  params.a_var = a;
  const LogWeightFn log_weight = LabelLogWeight(WindowLabel::kClosed, params, CompleteGraph(2));
  const double c = a / 4.0;
  const double integral_1 = 0.5 * std::sqrt(M_PI / c) * std::erf(std::sqrt(c) * box_width);
  const double integral_g = (1.0 - std::exp(-c * box_width * box_width)) / (2.0 * c);
  const double expected = std::log(2.0 * (box_width * integral_1 - integral_g));
  EXPECT_NEAR(ExactBoxLogZ(2, log_weight, box_width, 20), expected, 1e-13);
}

TEST(ExactZ, ConvergesInNodeCountToTenDigits) {
  for (WindowLabel label : kLabels) {
    const LogWeightFn log4 = LabelLogWeight(label, PaperEnergyParams(label), CompleteGraph(4));
    const double coarse4 = ExactBoxLogZ(4, log4, 3.0, 10);
    const double fine4 = ExactBoxLogZ(4, log4, 3.0, 14);
    EXPECT_NEAR(coarse4, fine4, 1e-10 * std::abs(fine4)) << ToString(label) << " n=4";
  }
  // n = 5 on a K = 2 graph, the hardest label (open: exp(−b/S2) at the corner).
  const LogWeightFn log5 =
      LabelLogWeight(WindowLabel::kOpen, PaperEnergyParams(WindowLabel::kOpen), ChainGraph5());
  const double coarse5 = ExactBoxLogZ(5, log5, 3.0, 10, 2);
  const double fine5 = ExactBoxLogZ(5, log5, 3.0, 12, 2);
  EXPECT_NEAR(coarse5, fine5, 1e-10 * std::abs(fine5));
  // Too few nodes is visibly worse, so the test can tell converged from not.
  EXPECT_GT(std::abs(ExactBoxLogZ(5, log5, 3.0, 4, 2) - fine5), 1e-8);
}

TEST(ExactZ, GaussianClosedFormWithFixedMean) {
  // a_smooth = 0: the gap-space mass A over the whole quotient is √n·Z_C.
  for (int n : {2, 3, 4}) {
    EnergyParams params;
    params.a_var = 5.0;
    params.temperature = 1.3;
    const LogWeightFn log_weight = LabelLogWeight(WindowLabel::kClosed, params, CompleteGraph(n));
    // The weight is below e^-60 once the total gap exceeds ~20 here.
    const ShiftQuotientIntegrals integrals = ExactShiftQuotient(n, log_weight, 40.0, 14);
    const double expected =
        GaussianClosedLogZ(n, params.a_var, params.temperature) + 0.5 * std::log(n);
    EXPECT_NEAR(integrals.log_mass, expected, 1e-11) << "n=" << n;
    // On a box the shift direction gives Z(2Δ) − Z(Δ) = Δ·A for a confined weight.
    const double z1 = std::exp(ExactBoxLogZ(n, log_weight, 40.0, 14));
    const double z2 = std::exp(ExactBoxLogZ(n, log_weight, 80.0, 14));
    EXPECT_NEAR(std::log((z2 - z1) / 40.0), expected, 1e-9) << "n=" << n;
  }
  EXPECT_THROW(GaussianClosedLogZ(1, 1.0, 1.0), std::invalid_argument);
}

TEST(ExactZ, ThreadCountDoesNotChangeTheResult) {
  const LogWeightFn log_weight = LabelLogWeight(
      WindowLabel::kDamaged, PaperEnergyParams(WindowLabel::kDamaged), CompleteGraph(4));
  EXPECT_EQ(ExactBoxLogZ(4, log_weight, 2.0, 8, 1), ExactBoxLogZ(4, log_weight, 2.0, 8, 2));
  EXPECT_EQ(ExactBoxLogZ(4, log_weight, 2.0, 8, 1), ExactBoxLogZ(4, log_weight, 2.0, 8, 3));
}

TEST(ExactZ, RejectsBadInput) {
  const LogWeightFn log_weight = LabelLogWeight(
      WindowLabel::kClosed, PaperEnergyParams(WindowLabel::kClosed), CompleteGraph(3));
  EXPECT_THROW(ExactBoxLogZ(1, log_weight, 1.0, 8), std::invalid_argument);
  EXPECT_THROW(ExactBoxLogZ(7, log_weight, 1.0, 8), std::invalid_argument);
  EXPECT_THROW(ExactBoxLogZ(3, log_weight, 0.0, 8), std::invalid_argument);
  EXPECT_THROW(ExactBoxLogZ(3, log_weight, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(BruteForceBoxLogZ(4, log_weight, 1.0, 8), std::invalid_argument);
}

}  // namespace
}  // namespace thermo::core
