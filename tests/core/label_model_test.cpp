// The robust variant's normalised-statistics labeling model
// (core/label_model.h, core/fit/src/label_stat_fit.cpp): the statistics' scale
// invariance and white-noise value, the fit's analytic gradient against
// central differences, its log Z against LabelWindow's estimator, held-out
// accuracy on synthetic windows against Table II, and bad input.
#include "thermo/core/label_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "label_test_util.h"
#include "thermo/core/label_context.h"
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

// Synthetic context features (label_context.h) per label: each feature's
// centre depends on the label, one value in seven unknown (NaN).
void AddSyntheticContext(std::vector<LabelTrainingWindow>* windows, double separation,
                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  int index = 0;
  for (LabelTrainingWindow& window : *windows) {
    const int label = static_cast<int>(window.label);
    for (int k = 0; k < kNumContextFeatures; ++k) {
      const double centre = separation * ((label + k) % kNumLabels);
      window.context[k] = (index + k) % 7 == 3 ? std::nan("") : centre + normal(rng);
    }
    ++index;
  }
}

TEST(LogStatFitObjective, ThreadCountDoesNotChangeResults) {
  std::vector<LabelTrainingWindow> windows = MakeSuite(60, 4);
  AddSyntheticContext(&windows, 1.0, 4);
  LogStatFitOptions one;
  one.fit_samples = 128;
  one.fit_context = true;
  one.threads = 1;
  const LogStatFitObjective a(windows, one);
  const auto x = LogStatFitObjective::ToVector(MomentStartModel(windows, 4, one.initial));
  std::array<double, LogStatFitObjective::kNumParams> ga{};
  const double la = a.Evaluate(x.data(), ga.data());
  one.max_iterations = 15;
  const LogStatFitResult fit_one = FitLogStatModel(windows, one);
  ASSERT_TRUE(fit_one.ok) << fit_one.failure;
  for (int threads : {2, 3}) {
    LogStatFitOptions other = one;
    other.threads = threads;
    const LogStatFitObjective b(windows, other);
    std::array<double, LogStatFitObjective::kNumParams> gb{};
    EXPECT_EQ(la, b.Evaluate(x.data(), gb.data())) << threads;
    EXPECT_EQ(ga, gb) << threads;
    // The whole fit, bit for bit.
    const LogStatFitResult fit = FitLogStatModel(windows, other);
    ASSERT_TRUE(fit.ok) << fit.failure;
    EXPECT_EQ(LogStatFitObjective::ToVector(fit.model),
              LogStatFitObjective::ToVector(fit_one.model))
        << threads;
    EXPECT_EQ(fit.final_log_loss, fit_one.final_log_loss) << threads;
    EXPECT_EQ(fit.iterations, fit_one.iterations) << threads;
  }
}

TEST(LogStatFitObjective, GradientMatchesCentralDifferences) {
  constexpr int kP = LogStatFitObjective::kNumParams;
  std::vector<LabelTrainingWindow> windows = MakeSuite(10, 3);
  AddSyntheticContext(&windows, 1.0, 3);
  for (const int mode : {0, 1, 2}) {  // samples only; + context; + open mixture
    const bool fit_context = mode >= 1;
    LogStatFitOptions options;
    options.fit_samples = 128;
    options.fit_context = fit_context;
    options.fit_open_mixture = mode == 2;
    const LogStatFitObjective objective(windows, options);
    ASSERT_EQ(objective.used(), 9);
    std::array<double, kP> x{};
    const std::array<double, 13> stat = {-3.0, 0.2, -0.3, -1.0, 0.5,  0.1,          -1.2,
                                         -0.5, 0.0, 0.3,  -0.2, -0.8, std::log(3.0)};
    std::copy(stat.begin(), stat.end(), x.begin());
    for (int k = 13; k < kP; ++k) x[k] = 0.1 * (k % 5) - 0.2;
    std::array<double, kP> gradient{};
    const double value = objective.Evaluate(x.data(), gradient.data());
    EXPECT_EQ(objective.Evaluate(x.data(), nullptr), value);
    for (int k = 0; k < kP; ++k) {
      const double numeric = fixtures::CentralDifference(objective, x, k);
      EXPECT_NEAR(gradient[k], numeric, 1e-6 + 1e-5 * std::abs(numeric))
          << "parameter " << k << " mode " << mode;
      // Without fit_context the context entries do not enter the loss, nor
      // the second open component without the mixture.
      if ((!fit_context && k >= 13) || (mode < 2 && k >= LogStatFitObjective::SecondIndex(0))) {
        EXPECT_EQ(gradient[k], 0.0);
      }
      if (mode == 2 && k == LogStatFitObjective::kLogitSecondWeight) {
        EXPECT_NE(gradient[k], 0.0);
      }
    }
  }
}

TEST(ContextFactor, NormalizationIsTheIntegralOfExpMinusEnergy) {
  // ∫ exp(−E(f)) df over ℝ by the substitution f = mean + width·√ν·tan θ
  // (trapezoid in θ: the integrand is smooth for ν >= 2) against the closed form.
  for (const double nu : {2.0, 3.0, 5.5}) {
    const ContextParams params{1.3, 0.7};
    const int steps = 20000;
    double integral = 0.0;
    for (int i = 1; i < steps; ++i) {
      const double theta = -M_PI / 2 + M_PI * i / steps;
      const double scale = params.width * std::sqrt(nu);
      const double f = params.mean + scale * std::tan(theta);
      const double df = scale / (std::cos(theta) * std::cos(theta)) * (M_PI / steps);
      integral += std::exp(-ContextEnergy(params, f, nu)) * df;
    }
    EXPECT_NEAR(std::log(integral), ContextLogZ(params, nu), 1e-4) << "nu " << nu;
  }
  // ν = 2: ∫ (1 + z²/2)^(−1) dz = π√2, times the width.
  EXPECT_NEAR(ContextLogZ(ContextParams{0.0, 2.0}, 2.0), std::log(2.0 * M_PI * std::sqrt(2.0)),
              1e-12);
}

TEST(ContextFactor, LabelWindowAddsEnergyAndLogZPerFiniteFeature) {
  const LabelTrainingWindow window = MakeWindow(WindowLabel::kClosed, 21);
  ZCache cache;
  LabelingOptions options;
  options.z_cache = &cache;
  const LabelingResult plain = LabelWindow(window.points, window.temperature_c, options);
  ASSERT_TRUE(plain.ok) << plain.failure;
  options.model.use_context = true;
  options.model.open_mixture = false;  // one component per label here; the mixture below
  options.model.context_mask = (1u << kNumContextFeatures) - 1u;  // every feature
  for (int label = 0; label < kNumLabels; ++label) {
    for (int k = 0; k < kNumContextFeatures; ++k) {
      options.model.context[label][k] = ContextParams{0.5 * label - 0.1 * k, 0.3 + 0.2 * label};
    }
  }
  std::array<double, kNumContextFeatures> features = NoContextFeatures();
  // No finite feature: exactly the samples-only result.
  const LabelingResult none = LabelWindow(window.points, window.temperature_c, features, options);
  ASSERT_TRUE(none.ok);
  for (int l = 0; l < kNumLabels; ++l) EXPECT_NEAR(none.posterior[l], plain.posterior[l], 1e-12);
  features[kColdness] = 1.0;
  features[kEdgeContrast] = -0.4;
  const LabelingResult with = LabelWindow(window.points, window.temperature_c, features, options);
  ASSERT_TRUE(with.ok);
  std::array<double, kNumLabels> log_score{};
  for (int l = 0; l < kNumLabels; ++l) {
    double energy = 0.0, log_z = 0.0;
    for (const int k : {static_cast<int>(kColdness), static_cast<int>(kEdgeContrast)}) {
      energy += ContextEnergy(options.model.context[l][k], features[k], options.model.tail_dof);
      log_z += ContextLogZ(options.model.context[l][k], options.model.tail_dof);
    }
    EXPECT_NEAR(with.energy[l], plain.energy[l] + energy, 1e-12);
    EXPECT_NEAR(with.log_z[l], plain.log_z[l] + log_z, 1e-12);
    log_score[l] = -with.energy[l] - with.log_z[l];
  }
  const double total =
      std::log(std::exp(log_score[0]) + std::exp(log_score[1]) + std::exp(log_score[2]));
  for (int l = 0; l < kNumLabels; ++l) {
    EXPECT_NEAR(with.posterior[l], std::exp(log_score[l] - total), 1e-12);
  }
  // With the open mixture, LabelWindow's open score moves by exactly the
  // mixture's −(energy + log Z) of ContextTerms; the other labels do not move.
  LabelingOptions mixed = options;
  mixed.model.open_mixture = true;
  mixed.model.open_second_weight = 0.4;
  for (int k = 0; k < kNumContextFeatures; ++k) {
    mixed.model.open_second[k] = ContextParams{-0.7 + 0.05 * k, 0.5};
  }
  const LabelingResult mixture = LabelWindow(window.points, window.temperature_c, features, mixed);
  ASSERT_TRUE(mixture.ok) << mixture.failure;
  double mixture_energy = 0.0, mixture_log_z = 0.0;
  ContextTerms(mixed.model, 1, features, &mixture_energy, &mixture_log_z);
  EXPECT_NEAR(mixture.energy[1] + mixture.log_z[1],
              plain.energy[1] + plain.log_z[1] + mixture_energy + mixture_log_z, 1e-9);
  EXPECT_NE(mixture.energy[1] + mixture.log_z[1], with.energy[1] + with.log_z[1]);
  for (const int l : {0, 2}) {
    EXPECT_NEAR(mixture.energy[l] + mixture.log_z[l], with.energy[l] + with.log_z[l], 1e-9);
  }
  // A feature outside context_mask is left out like an unknown one.
  LabelingOptions masked = options;
  masked.model.context_mask = 1u << kColdness;
  const LabelingResult only = LabelWindow(window.points, window.temperature_c, features, masked);
  ASSERT_TRUE(only.ok);
  for (int l = 0; l < kNumLabels; ++l) {
    const ContextParams& p = options.model.context[l][kColdness];
    EXPECT_NEAR(only.energy[l],
                plain.energy[l] + ContextEnergy(p, features[kColdness], options.model.tail_dof),
                1e-12);
    EXPECT_NEAR(only.log_z[l], plain.log_z[l] + ContextLogZ(p, options.model.tail_dof), 1e-12);
  }
  EXPECT_NE(HashLogStatModel(masked.model), HashLogStatModel(options.model));
  // The model hash (cache key) changes with the context parameters.
  LogStatModel other = options.model;
  other.context[1][2].mean += 0.25;
  EXPECT_NE(HashLogStatModel(other), HashLogStatModel(options.model));
  // ν <= 1 has no normalizable context factor: a clear error.
  options.model.tail_dof = 1.0;
  const LabelingResult bad = LabelWindow(window.points, window.temperature_c, features, options);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.failure.find("tail_dof"), std::string::npos) << bad.failure;
}

TEST(LogStatFit, ContextFeaturesImproveHeldOutLogLoss) {
  // Windows whose samples separate the labels only partly (few training
  // windows, a wide fixture) plus informative context features: fitting the
  // context factors must lower the held-out log loss and the model must
  // round-trip through its include form.
  std::vector<LabelTrainingWindow> train = MakeSuite(40, 8);
  std::vector<LabelTrainingWindow> test = MakeSuite(900, 8);
  AddSyntheticContext(&train, 2.0, 1);
  AddSyntheticContext(&test, 2.0, 2);
  LogStatFitOptions options;
  options.fit_samples = 128;
  options.threads = 2;
  const LogStatFitResult samples = FitLogStatModel(train, options);
  options.fit_context = true;
  const LogStatFitResult context = FitLogStatModel(train, options);
  ASSERT_TRUE(samples.ok && context.ok) << samples.failure << context.failure;
  EXPECT_FALSE(samples.model.use_context);
  EXPECT_TRUE(context.model.use_context);
  // The moment start's centres are the synthetic ones (separation·((label + k)
  // mod 3)) within 3.4 standard errors of a mean of 8 (σ = 1); the fit (cross-
  // entropy, not density estimation) moves them, the prior keeps them close.
  for (int label = 0; label < kNumLabels; ++label) {
    for (int k = 0; k < kNumContextFeatures; ++k) {
      EXPECT_NEAR(context.start.context[label][k].mean, 2.0 * ((label + k) % kNumLabels), 1.2);
      EXPECT_NEAR(context.model.context[label][k].mean, context.start.context[label][k].mean, 2.0);
    }
  }
  ZCache cache;
  LabelingOptions labeling;
  labeling.z_cache = &cache;
  labeling.z_samples = 2048;
  const LabelEvaluation a = EvaluateLabeling(test, WithLogStatModel(labeling, samples.model));
  const LabelEvaluation b = EvaluateLabeling(test, WithLogStatModel(labeling, context.model));
  EXPECT_LT(b.log_loss, a.log_loss);
  EXPECT_GE(b.accuracy, a.accuracy);
  std::printf("context features: accuracy %.3f -> %.3f, log loss %.3f -> %.3f\n", a.accuracy,
              b.accuracy, a.log_loss, b.log_loss);
}

TEST(ContextFactor, OpenMixtureIsANormalisedTwoComponentDensity) {
  // One used feature: the open label's mixture density exp(−(E + log Z)) must
  // integrate to 1 over ℝ (same substitution as above, both components) and
  // equal (1 − π)·p1 + π·p2 pointwise.
  LogStatModel model;
  model.use_context = true;
  model.context_mask = 1u << kVerticalTilt;
  model.open_mixture = true;
  model.open_second_weight = 0.3;
  model.context[1][kVerticalTilt] = ContextParams{0.8, 0.2};
  model.open_second[kVerticalTilt] = ContextParams{-0.9, 0.35};
  std::string error;
  ASSERT_TRUE(model.IsValid(&error)) << error;
  const double nu = model.tail_dof;
  auto density = [&](double f) {
    std::array<double, kNumContextFeatures> features = NoContextFeatures();
    features[kVerticalTilt] = f;
    double energy = 0.0, log_z = 0.0;
    ContextTerms(model, 1, features, &energy, &log_z);
    return std::exp(-energy - log_z);
  };
  for (const double f : {-1.5, -0.9, 0.0, 0.8, 2.0}) {
    const ContextParams& a = model.context[1][kVerticalTilt];
    const ContextParams& b = model.open_second[kVerticalTilt];
    const double expected = 0.7 * std::exp(-ContextEnergy(a, f, nu) - ContextLogZ(a, nu)) +
                            0.3 * std::exp(-ContextEnergy(b, f, nu) - ContextLogZ(b, nu));
    EXPECT_NEAR(density(f), expected, 1e-12 * expected);
  }
  double integral = 0.0;
  const int steps = 40000;
  for (int i = 1; i < steps; ++i) {
    const double theta = -M_PI / 2 + M_PI * i / steps;
    const double f = std::tan(theta);
    integral += density(f) / (std::cos(theta) * std::cos(theta)) * (M_PI / steps);
  }
  EXPECT_NEAR(integral, 1.0, 2e-3);
  // The other labels are unaffected by the mixture.
  std::array<double, kNumContextFeatures> features = NoContextFeatures();
  features[kVerticalTilt] = 0.1;
  double e_mix = 0.0, z_mix = 0.0, e_one = 0.0, z_one = 0.0;
  ContextTerms(model, 2, features, &e_mix, &z_mix);
  LogStatModel single = model;
  single.open_mixture = false;
  ContextTerms(single, 2, features, &e_one, &z_one);
  EXPECT_EQ(e_mix, e_one);
  EXPECT_EQ(z_mix, z_one);
  // π outside (0, 1) is rejected with its name.
  model.open_second_weight = 1.0;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_NE(error.find("open_second_weight"), std::string::npos) << error;
}

TEST(LogStatFit, OpenMixtureFitsABimodalOpenFeature) {
  // Samples that do not tell the labels apart; the open windows' feature is
  // bimodal (±1.6, σ 0.3), closed sits at 0 and damaged at 3 (σ 0.3): a
  // single Student-t factor for open must be wide and overlaps closed; the
  // fitted mixture separates them. Held-out log loss must improve, and the
  // fitted components sit near ±1.6.
  auto make = [](int per_label, std::uint64_t seed) {
    // Every window's samples from the same (closed) field: only the feature tells.
    std::vector<LabelTrainingWindow> windows;
    for (int label = 0; label < kNumLabels; ++label) {
      for (int i = 0; i < per_label; ++i) {
        windows.push_back(MakeWindow(WindowLabel::kClosed, seed * 1000 + label * 300 + i));
        windows.back().label = static_cast<WindowLabel>(label);
      }
    }
    std::mt19937_64 rng(seed + 99);
    std::normal_distribution<double> normal(0.0, 0.3);
    int open_index = 0;
    for (LabelTrainingWindow& window : windows) {
      const int label = static_cast<int>(window.label);
      double centre = label == 0 ? 0.0 : label == 2 ? 3.0 : 0.0;
      if (label == 1) centre = (open_index++ % 2 == 0) ? 1.6 : -1.6;
      window.context = NoContextFeatures();
      window.context[kVerticalTilt] = centre + normal(rng);
    }
    return windows;
  };
  const std::vector<LabelTrainingWindow> train = make(40, 5);
  const std::vector<LabelTrainingWindow> test = make(50, 6);
  LogStatFitOptions options;
  options.fit_samples = 64;
  options.threads = 2;
  options.fit_context = true;
  options.initial.context_mask = 1u << kVerticalTilt;
  const LogStatFitResult single = FitLogStatModel(train, options);
  options.fit_open_mixture = true;
  const LogStatFitResult mixture = FitLogStatModel(train, options);
  ASSERT_TRUE(single.ok && mixture.ok) << single.failure << mixture.failure;
  EXPECT_TRUE(mixture.model.open_mixture);
  EXPECT_FALSE(single.model.open_mixture);
  const double first = mixture.model.context[1][kVerticalTilt].mean;
  const double second = mixture.model.open_second[kVerticalTilt].mean;
  EXPECT_NEAR(first, 1.6, 0.4);    // tilt >= 0 starts the first component
  EXPECT_NEAR(second, -1.6, 0.4);  // tilt < 0 the second
  EXPECT_NEAR(mixture.model.open_second_weight, 0.5, 0.2);
  ZCache cache;
  LabelingOptions labeling;
  labeling.z_cache = &cache;
  labeling.z_samples = 1024;
  const LabelEvaluation a = EvaluateLabeling(test, WithLogStatModel(labeling, single.model));
  const LabelEvaluation b = EvaluateLabeling(test, WithLogStatModel(labeling, mixture.model));
  EXPECT_LT(b.log_loss, a.log_loss - 0.05);
  EXPECT_GE(b.accuracy, a.accuracy);
  EXPECT_GE(b.accuracy, 0.9);
  std::printf("open mixture: accuracy %.3f -> %.3f, log loss %.3f -> %.3f\n", a.accuracy,
              b.accuracy, a.log_loss, b.log_loss);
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
  const std::array<double, LogStatFitObjective::kNumParams> x =
      LogStatFitObjective::ToVector(fit.model);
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

// A calibrated synthetic set: logits z ~ N(0, 1.5²) per label, the label drawn
// from softmax(z); the model's posteriors are softmax(3z), overconfident by a
// temperature of 3 (Box–Muller on std::mt19937_64 for a fixed sequence).
void OverconfidentSet(int n, std::vector<std::array<double, kNumLabels>>* posteriors,
                      std::vector<int>* labels) {
  std::mt19937_64 rng(17);
  auto uniform = [&rng]() { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  for (int i = 0; i < n; ++i) {
    std::array<double, kNumLabels> z{}, calibrated{}, sharp{};
    for (double& v : z) {
      v = 1.5 * std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
    }
    double total = 0.0, sharp_total = 0.0;
    for (int l = 0; l < kNumLabels; ++l) {
      calibrated[l] = std::exp(z[l]);
      sharp[l] = std::exp(3.0 * z[l]);
      total += calibrated[l];
      sharp_total += sharp[l];
    }
    const double u = uniform() * total;
    int label = 0;
    for (double c = calibrated[0]; c < u && label < kNumLabels - 1;) c += calibrated[++label];
    for (double& v : sharp) v /= sharp_total;
    posteriors->push_back(sharp);
    labels->push_back(label);
  }
}

TEST(Calibration, TemperatureScalingReducesTheExpectedCalibrationError) {
  std::vector<std::array<double, kNumLabels>> posteriors;
  std::vector<int> labels;
  OverconfidentSet(6000, &posteriors, &labels);
  const double tau = FitPosteriorTemperature(posteriors, labels);
  EXPECT_NEAR(tau, 3.0, 0.3);
  std::vector<std::array<double, kNumLabels>> tempered;
  for (const auto& p : posteriors) tempered.push_back(TemperedPosterior(p, tau));
  const double before = ExpectedCalibrationError(posteriors, labels);
  const double after = ExpectedCalibrationError(tempered, labels);
  EXPECT_GT(before, 0.08);
  EXPECT_LT(after, 0.03);
  EXPECT_LT(MeanLogLoss(posteriors, labels, tau), MeanLogLoss(posteriors, labels, 1.0) - 0.1);
  // ECE by hand on two windows: one right at 0.9 (bin 9), one wrong at 0.55
  // (bin 5): (1/2)|1 − 0.9| + (1/2)|0 − 0.55|.
  EXPECT_NEAR(ExpectedCalibrationError({{0.9, 0.05, 0.05}, {0.55, 0.45, 0.0}}, {0, 1}),
              0.5 * 0.1 + 0.5 * 0.55, 1e-12);
}

TEST(Calibration, LabelWindowAppliesThePosteriorTemperature) {
  const std::vector<LabelTrainingWindow> windows = MakeSuite(1, 5);
  LabelingOptions options;
  LabelingOptions tempered = options;
  tempered.model.posterior_temperature = 2.5;
  for (const LabelTrainingWindow& w : windows) {
    const LabelingResult a = LabelWindow(w.points, w.temperature_c, w.context, options);
    const LabelingResult b = LabelWindow(w.points, w.temperature_c, w.context, tempered);
    ASSERT_TRUE(a.ok && b.ok);
    EXPECT_EQ(a.label, b.label);  // the MAP label does not move
    const auto expected = TemperedPosterior(a.posterior, 2.5);
    for (int l = 0; l < kNumLabels; ++l) EXPECT_NEAR(b.posterior[l], expected[l], 1e-9);
  }
  tempered.model.posterior_temperature = 0.0;
  std::string error;
  EXPECT_FALSE(tempered.model.IsValid(&error));
  EXPECT_NE(error.find("posterior_temperature"), std::string::npos);
}

TEST(Calibration, SamplesInTheRoomsFrameAreScaleAndSignFree) {
  // The normalised-statistics model sees sign·t/scale: a window with every
  // temperature × 3 in a frame of scale 3, or mirrored in a frame of sign −1,
  // gets the same posterior.
  const std::vector<LabelTrainingWindow> windows = MakeSuite(1, 9);
  LabelingOptions options;
  for (const LabelTrainingWindow& w : windows) {
    const LabelingResult base = LabelWindow(w.points, w.temperature_c, w.context, options);
    std::vector<float> scaled = w.temperature_c, mirrored = w.temperature_c;
    for (float& t : scaled) t *= 3.0f;
    for (float& t : mirrored) t = 40.0f - t;
    const LabelingResult a =
        LabelWindow(w.points, scaled, w.context, ContextFrame{1.0, 3.0}, options);
    const LabelingResult b =
        LabelWindow(w.points, mirrored, w.context, ContextFrame{-1.0, 1.0}, options);
    ASSERT_TRUE(base.ok && a.ok && b.ok);
    for (int l = 0; l < kNumLabels; ++l) {
      EXPECT_NEAR(a.posterior[l], base.posterior[l], 1e-3);
      EXPECT_NEAR(b.posterior[l], base.posterior[l], 1e-3);
    }
  }
}

}  // namespace
}  // namespace thermo::core
