// The robust variant's normalised-statistics labeling model
// (core/label_model.h, core/src/label_stat_fit.cpp): the statistics' scale
// invariance and white-noise value, the fit's analytic gradient against
// central differences, its log Z against LabelWindow's estimator, held-out
// accuracy on synthetic windows against Table II, and bad input.
#include "thermo/core/label_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "label_test_util.h"
#include "thermo/core/label_fit.h"

namespace thermo::core {
namespace {

using fixtures::MakeSuite;
using fixtures::MakeWindow;

LogStatFeatures FeaturesOf(const LabelTrainingWindow& window, const LogStatModel& model) {
  std::vector<double> t(window.temperature_c.begin(), window.temperature_c.end());
  const NeighbourGraph graph = BuildNeighbourGraph(window.points, 4);
  return ComputeLogStatFeatures(ComputeEnergyTerms(graph, t.data()), static_cast<int>(t.size()),
                                model);
}

TEST(LogStatFeatures, RatioIsScaleFreeAndWhiteNoiseIsLog2OverRootPi) {
  // Tiny floors so the analytic values hold.
  LogStatModel model;
  model.variance_floor_k2 = 1e-12;
  model.roughness_floor_k = 1e-12;
  LabelTrainingWindow window = MakeWindow(WindowLabel::kOpen, 5);
  const LogStatFeatures base = FeaturesOf(window, model);
  for (float& t : window.temperature_c) t = 3.0f * t + 40.0f;  // ΔT ×3, any offset
  const LogStatFeatures scaled = FeaturesOf(window, model);
  EXPECT_NEAR(scaled.log_ratio, base.log_ratio, 1e-5);
  EXPECT_NEAR(scaled.log_variance, base.log_variance + 2.0 * std::log(3.0), 1e-5);

  // Spatially white N(0, σ²) temperatures: E|t_j − t_k| = 2σ/√π, so
  // b → log(2/√π) = 0.1208 (n = 4096: standard error ≈ 0.01).
  LabelTrainingWindow white;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 2.0);
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      white.points.emplace_back(0.05f * i, 0.0f, 0.05f * j);
      white.temperature_c.push_back(static_cast<float>(15.0 + normal(rng)));
    }
  }
  const LogStatFeatures f = FeaturesOf(white, model);
  EXPECT_NEAR(f.log_ratio, std::log(2.0 / std::sqrt(M_PI)), 0.03);
  EXPECT_NEAR(f.log_variance, std::log(4.0), 0.1);
  // A smooth gradient is far below white noise.
  LabelTrainingWindow ramp = white;
  for (std::size_t j = 0; j < ramp.points.size(); ++j) {
    ramp.temperature_c[j] = 10.0f + 3.0f * ramp.points[j].z();
  }
  EXPECT_LT(FeaturesOf(ramp, model).log_ratio, f.log_ratio - 2.0);
}

TEST(LogStatFitObjective, GradientMatchesCentralDifferences) {
  LogStatFitOptions options;
  options.fit_samples = 128;
  const LogStatFitObjective objective(MakeSuite(10, 3), options);
  ASSERT_EQ(objective.used(), 9);
  const std::array<double, 13> x = {-3.0, 0.2, -0.3, -1.0, 0.5,  0.1,          -1.2,
                                    -0.5, 0.0, 0.3,  -0.2, -0.8, std::log(3.0)};
  std::array<double, 13> gradient{};
  const double value = objective.Evaluate(x.data(), gradient.data());
  EXPECT_EQ(objective.Evaluate(x.data(), nullptr), value);
  for (int k = 0; k < 13; ++k) {
    const double h = 1e-5;
    std::array<double, 13> plus = x, minus = x;
    plus[k] += h;
    minus[k] -= h;
    const double numeric =
        (objective.Evaluate(plus.data(), nullptr) - objective.Evaluate(minus.data(), nullptr)) /
        (2 * h);
    EXPECT_NEAR(gradient[k], numeric, 1e-6 + 1e-5 * std::abs(numeric)) << "parameter " << k;
  }
}

TEST(LogStatFit, HeldOutSyntheticAccuracyBeatsTableTwo) {
  const std::vector<LabelTrainingWindow> train = MakeSuite(100, 12);
  const std::vector<LabelTrainingWindow> test = MakeSuite(500, 10);
  LogStatFitOptions options;
  options.fit_samples = 256;
  options.threads = 2;
  const LogStatFitResult fit = FitLogStatModel(train, options);
  ASSERT_TRUE(fit.ok) << fit.failure;
  EXPECT_LT(fit.final_log_loss, fit.initial_log_loss);
  std::string error;
  EXPECT_TRUE(fit.model.IsValid(&error)) << error;

  ZCache cache;
  LabelingOptions labeling;
  labeling.z_cache = &cache;
  const LabelEvaluation fitted = EvaluateLabeling(test, WithLogStatModel(labeling, fit.model));
  LabelingOptions table_two = labeling;
  table_two.robust_energy = RobustEnergy::kTableTwo;
  const LabelEvaluation baseline = EvaluateLabeling(test, table_two);
  EXPECT_EQ(fitted.failed, 0);
  EXPECT_GE(fitted.accuracy, 0.95) << "damaged recall " << fitted.confusion[2][2];
  EXPECT_GT(fitted.accuracy, baseline.accuracy);
  EXPECT_LT(fitted.log_loss, baseline.log_loss);
  std::printf("synthetic held-out: fitted accuracy %.3f log loss %.3f; Table II %.3f / %.3f\n",
              fitted.accuracy, fitted.log_loss, baseline.accuracy, baseline.log_loss);

  // The fitting approximation of the posteriors (one scrambling of 256
  // Sobol' points) against LabelWindow's 16 × 1024 estimator on the box.
  const LogStatFitObjective objective(train, options);
  const std::array<double, 13> x = LogStatFitObjective::ToVector(fit.model);
  for (int i = 0; i < 6; ++i) {
    const LabelingResult result =
        LabelWindow(train[i].points, train[i].temperature_c, WithLogStatModel(labeling, fit.model));
    ASSERT_TRUE(result.ok) << result.failure;
    const std::array<double, kNumLabels> log_posterior = objective.LogPosterior(i, x.data());
    for (int l = 0; l < kNumLabels; ++l) {
      EXPECT_NEAR(std::exp(log_posterior[l]), result.posterior[l], 0.02) << i << " " << l;
    }
    // Eq. 2–4: the posterior ratio is the score difference (where both are
    // representable).
    if (result.posterior[0] > 1e-200 && result.posterior[1] > 1e-200) {
      EXPECT_NEAR(std::log(result.posterior[0] / result.posterior[1]),
                  -result.energy[0] - result.log_z[0] + result.energy[1] + result.log_z[1], 1e-9);
    }
  }
}

TEST(LogStatModel, CommittedModelIsValidAndDocumented) {
  const LogStatModel model = CommittedLogStatModel();
  std::string error;
  EXPECT_TRUE(model.IsValid(&error)) << error;
  EXPECT_FALSE(model.provenance.empty());
  // The robust default uses it; the include writer round-trips its numbers.
  EXPECT_EQ(LabelingOptions{}.robust_energy, RobustEnergy::kLogStatistics);
  EXPECT_EQ(HashLogStatModel(LabelingOptions{}.model), HashLogStatModel(model));
  const std::string include = LogStatModelToInclude(model);
  char hex[64];
  std::snprintf(hex, sizeof hex, "%a", model.labels[2].ratio_mean);
  EXPECT_NE(include.find(hex), std::string::npos) << include;
}

TEST(LogStatModel, BadModelAndConstantWindow) {
  const LabelTrainingWindow window = MakeWindow(WindowLabel::kClosed, 1);
  LabelingOptions options;
  options.model.labels[1].var_width = 0.0;
  LabelingResult result = LabelWindow(window.points, window.temperature_c, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("open: var_width"), std::string::npos) << result.failure;
  options = LabelingOptions();
  options.model.box_width = std::nan("");
  result = LabelWindow(window.points, window.temperature_c, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("box_width"), std::string::npos) << result.failure;
  // A constant window stays finite through the floors: labelled, no crash.
  std::vector<float> flat(window.temperature_c.size(), 18.3f);
  result = LabelWindow(window.points, flat, LabelingOptions());
  ASSERT_TRUE(result.ok) << result.failure;
  for (double e : result.energy) EXPECT_TRUE(std::isfinite(e));
  LogStatFitOptions fit;
  fit.initial.variance_floor_k2 = -1.0;
  EXPECT_FALSE(FitLogStatModel(MakeSuite(1, 1), fit).ok);
}

}  // namespace
}  // namespace thermo::core
