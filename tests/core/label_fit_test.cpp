// Fitting the labeling's α's and Δ (core/fit/src/label_fit.cpp): the analytic
// gradient against central differences, the fitting approximation of log Z
// against LabelWindow's real estimator, thread independence, input errors, and
// held-out accuracy on synthetic closed / open / damaged windows (the
// generator of tests/core/labeling_test.cpp) against Table II.
#include "thermo/core/label_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "label_test_util.h"

namespace thermo::core {
namespace {

using fixtures::MakeSuite;
using fixtures::MakeWindow;

LabelingOptions CachedOptions() {
  static ZCache cache;
  LabelingOptions options;
  options.robust_energy = RobustEnergy::kTableTwo;  // these tests are about Eq. 5a–5c
  options.z_cache = &cache;
  return options;
}

TEST(LabelFitObjective, GradientMatchesCentralDifferences) {
  for (DamagedEnergyForm form :
       {DamagedEnergyForm::kTableTwo, DamagedEnergyForm::kWithClosedTerms}) {
    LabelFitOptions options;
    options.fit_samples = 256;
    options.damaged_energy = form;
    options.initial =
        form == DamagedEnergyForm::kTableTwo ? FittedLabelParams{} : ExtendedStartParams();
    const LabelFitObjective objective(MakeSuite(10, 3), options);
    ASSERT_EQ(objective.used(), 9);
    // A point away from Table II so every term matters.
    const std::array<double, 8> x = {std::log(0.3), std::log(0.7), std::log(1.5), std::log(0.4),
                                     std::log(2.0), std::log(0.2), std::log(0.3), std::log(3.0)};
    std::array<double, 8> gradient{};
    const double value = objective.Evaluate(x.data(), gradient.data());
    EXPECT_NEAR(objective.Evaluate(x.data(), nullptr), value, 0.0);
    for (int k = 0; k < 8; ++k) {
      const double numeric = fixtures::CentralDifference(objective, x, k);
      EXPECT_NEAR(gradient[k], numeric, 1e-6 + 1e-5 * std::abs(numeric))
          << "parameter " << k << " form " << ToString(form);
      if (form == DamagedEnergyForm::kTableTwo && (k == 5 || k == 6)) {
        EXPECT_EQ(gradient[k], 0.0);
      }
    }
  }
}

TEST(LabelFitObjective, ApproximationMatchesLabelWindow) {
  // The fitting approximation (one scrambling of 2048 Sobol' points on the
  // window's own graph) against LabelWindow's 16 × 1024 estimator.
  const std::vector<LabelTrainingWindow> windows = MakeSuite(20, 2);
  for (DamagedEnergyForm form :
       {DamagedEnergyForm::kTableTwo, DamagedEnergyForm::kWithClosedTerms}) {
    LabelFitOptions options;
    options.damaged_energy = form;
    options.initial =
        form == DamagedEnergyForm::kTableTwo ? FittedLabelParams{} : ExtendedStartParams();
    const LabelFitObjective objective(windows, options);
    ASSERT_EQ(objective.used(), static_cast<int>(windows.size()));
    FittedLabelParams params = options.initial;
    params.box_width = 3.0;
    params.params[0].a_smooth = 0.5;
    const auto x = LabelFitObjective::ToVector(params);
    const LabelingOptions labeling = WithFittedParams(CachedOptions(), params);
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const LabelingResult result =
          LabelWindow(windows[i].points, windows[i].temperature_c, labeling);
      ASSERT_TRUE(result.ok) << result.failure;
      const auto log_posterior = objective.LogPosterior(static_cast<int>(i), x.data());
      for (int label = 0; label < kNumLabels; ++label) {
        const double reference = std::log(std::max(result.posterior[label], 1e-300));
        if (reference < -30) continue;  // both negligible
        EXPECT_NEAR(log_posterior[label], reference, 0.02)
            << "window " << i << " label " << label << " form " << ToString(form);
      }
    }
  }
}

TEST(LabelFitObjective, ThreadCountDoesNotChangeResults) {
  const std::vector<LabelTrainingWindow> windows = MakeSuite(30, 4);
  LabelFitOptions one;
  one.fit_samples = 128;
  one.threads = 1;
  const LabelFitObjective a(windows, one);
  const auto x = LabelFitObjective::ToVector(FittedLabelParams{});
  std::array<double, 8> ga{};
  const double la = a.Evaluate(x.data(), ga.data());
  one.max_iterations = 15;
  const LabelFitResult fit_one = FitLabelParams(windows, one);
  ASSERT_TRUE(fit_one.ok) << fit_one.failure;
  for (int threads : {2, 3}) {
    LabelFitOptions other = one;
    other.threads = threads;
    const LabelFitObjective b(windows, other);
    std::array<double, 8> gb{};
    EXPECT_EQ(la, b.Evaluate(x.data(), gb.data())) << threads;
    EXPECT_EQ(ga, gb) << threads;
    // The whole fit, bit for bit.
    const LabelFitResult fit = FitLabelParams(windows, other);
    ASSERT_TRUE(fit.ok) << fit.failure;
    EXPECT_EQ(LabelFitObjective::ToVector(fit.fitted), LabelFitObjective::ToVector(fit_one.fitted))
        << threads;
    EXPECT_EQ(fit.final_log_loss, fit_one.final_log_loss) << threads;
    EXPECT_EQ(fit.iterations, fit_one.iterations) << threads;
  }
}

TEST(LabelingEnergy, ExtendedDamagedFormAddsClosedTerms) {
  const LabelTrainingWindow window = MakeWindow(WindowLabel::kDamaged, 77);
  // With zero extra weights the extended form is Table II exactly, Z included.
  LabelingOptions table_two = CachedOptions();
  LabelingOptions extended = table_two;
  extended.damaged_energy = DamagedEnergyForm::kWithClosedTerms;
  const LabelingResult a = LabelWindow(window.points, window.temperature_c, table_two);
  const LabelingResult b = LabelWindow(window.points, window.temperature_c, extended);
  ASSERT_TRUE(a.ok && b.ok);
  for (int label = 0; label < kNumLabels; ++label) {
    EXPECT_EQ(a.energy[label], b.energy[label]);
    EXPECT_EQ(a.log_z[label], b.log_z[label]);
    EXPECT_EQ(a.posterior[label], b.posterior[label]);
  }
  // With weights: E_D = a_rough·n/R + a_var·S2/n + a_smooth·R/n, by hand.
  extended.params[2].a_var = 0.3;
  extended.params[2].a_smooth = 0.7;
  const LabelingResult c = LabelWindow(window.points, window.temperature_c, extended);
  ASSERT_TRUE(c.ok);
  const NeighbourGraph graph = BuildNeighbourGraph(window.points, 4);
  std::vector<double> t(window.temperature_c.begin(), window.temperature_c.end());
  double mean = 0.0;
  for (double v : t) mean += v / t.size();
  double s2 = 0.0;
  double r = 0.0;
  for (int j = 0; j < graph.n; ++j) {
    s2 += (t[j] - mean) * (t[j] - mean);
    for (int k = 0; k < graph.k; ++k) r += std::abs(t[j] - t[graph.Row(j)[k]]) / graph.k;
  }
  const double n = graph.n;
  EXPECT_NEAR(c.energy[2], 0.1 * n / r + 0.3 * s2 / n + 0.7 * r / n, 1e-9);
  // Its Z differs (a cache hit of the Table II entry would be a bug).
  EXPECT_GT(std::abs(c.log_z[2] - a.log_z[2]), 0.1);
}

// A window of n = 16 points (4 × 4 jittered grid) whose temperatures are drawn
// from label `label`'s Boltzmann law on the box [0, Δ]^16 (the model the fit
// assumes) by 400 sweeps of reflected random-walk Metropolis.
LabelTrainingWindow SampleBoltzmannWindow(WindowLabel label, const FittedLabelParams& model,
                                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> step(0.0, 0.4 * model.box_width);
  LabelTrainingWindow window;
  window.label = label;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      window.points.emplace_back(0.1f * i + 0.01f * static_cast<float>(uniform(rng)),
                                 0.1f * j + 0.01f * static_cast<float>(uniform(rng)), 0.0f);
    }
  }
  const NeighbourGraph graph = BuildNeighbourGraph(window.points, 4);
  const EnergyParams& params = model.params[static_cast<int>(label)];
  auto energy = [&](const std::vector<double>& t) {
    return LabelingEnergy(label, params, model.damaged_energy, ComputeEnergyTerms(graph, t.data()),
                          graph.n);
  };
  std::vector<double> t(16);
  for (double& v : t) v = model.box_width * uniform(rng);
  double e = energy(t);
  for (int sweep = 0; sweep < 400; ++sweep) {
    for (int j = 0; j < 16; ++j) {
      const double old = t[j];
      double proposal = old + step(rng);
      // Reflect into [0, Δ] (a symmetric proposal on the box).
      while (proposal < 0.0 || proposal > model.box_width) {
        proposal = proposal < 0.0 ? -proposal : 2.0 * model.box_width - proposal;
      }
      t[j] = proposal;
      const double e_new = energy(t);
      if (std::log(uniform(rng)) < e - e_new) {
        e = e_new;
      } else {
        t[j] = old;
      }
    }
  }
  for (double v : t) window.temperature_c.push_back(static_cast<float>(v));
  return window;
}

TEST(FitLabelParams, RecoversAKnownBoltzmannModel) {
  // Windows drawn from the model itself with equal priors: the true parameters
  // minimise the expected log loss, so the fit must land near them.
  FittedLabelParams truth;
  truth.box_width = 2.0;
  truth.params[0] = EnergyParams{3.0, 4.0, 0.0, 1.0};
  truth.params[1] = EnergyParams{3.0, 1.0, 0.0, 1.0};
  truth.params[2] = EnergyParams{0.0, 0.0, 6.0, 1.0};
  std::vector<LabelTrainingWindow> windows;
  for (int s = 0; s < 300; ++s) {
    for (int label = 0; label < kNumLabels; ++label) {
      windows.push_back(
          SampleBoltzmannWindow(static_cast<WindowLabel>(label), truth, 9000 + 3 * s + label));
    }
  }
  LabelFitOptions options;
  options.fit_samples = 1024;
  options.fit_box_width = false;
  options.initial.box_width = truth.box_width;  // Table II weights, the true Δ
  options.prior_weight = 0.0;
  options.threads = 2;
  const LabelFitResult fit = FitLabelParams(windows, options);
  ASSERT_TRUE(fit.ok) << fit.failure;
  const LabelFitObjective objective(windows, options);
  const auto x_true = LabelFitObjective::ToVector(truth);
  const auto x_fit = LabelFitObjective::ToVector(fit.fitted);
  const auto x_start = LabelFitObjective::ToVector(options.initial);
  EXPECT_LE(fit.final_log_loss, objective.Evaluate(x_true.data(), nullptr) + 1e-9);
  double start_error = 0.0;
  double fit_error = 0.0;
  for (int k = 0; k < 5; ++k) {
    std::printf("param %d: true %.3f fit %.3f start %.3f\n", k, std::exp(x_true[k]),
                std::exp(x_fit[k]), std::exp(x_start[k]));
    EXPECT_NEAR(x_fit[k], x_true[k], 0.5) << "log-parameter " << k;
    start_error += std::abs(x_start[k] - x_true[k]);
    fit_error += std::abs(x_fit[k] - x_true[k]);
  }
  EXPECT_LT(fit_error, 0.3 * start_error);
}

TEST(LabelFitObjective, VectorRoundTripFoldsTemperatures) {
  const FittedLabelParams committed = CommittedFittedLabelParams();
  const auto x = LabelFitObjective::ToVector(committed);
  const FittedLabelParams back = LabelFitObjective::FromVector(x.data(), committed.damaged_energy);
  for (int label = 0; label < kNumLabels; ++label) {
    EXPECT_NEAR(back.params[label].a_var, committed.params[label].a_var, 1e-14);
    EXPECT_NEAR(back.params[label].a_smooth, committed.params[label].a_smooth, 1e-14);
    EXPECT_NEAR(back.params[label].a_rough, committed.params[label].a_rough, 1e-14);
    std::string error;
    EXPECT_TRUE(back.params[label].IsValid(&error)) << error;
  }
  EXPECT_NEAR(back.box_width, committed.box_width, 1e-12);
  // α/T is what matters: T = 2 with doubled weights is the same point.
  FittedLabelParams scaled = committed;
  for (EnergyParams& params : scaled.params) {
    params.a_var *= 2;
    params.a_smooth *= 2;
    params.a_rough *= 2;
    params.temperature = 2;
  }
  const auto x_scaled = LabelFitObjective::ToVector(scaled);
  for (int k = 0; k < LabelFitObjective::kNumParams; ++k) EXPECT_NEAR(x_scaled[k], x[k], 1e-14);
  const LabelingOptions options = WithFittedParams(LabelingOptions{}, committed);
  EXPECT_EQ(options.damaged_energy, DamagedEnergyForm::kWithClosedTerms);
  EXPECT_EQ(options.box_width, committed.box_width);
}

TEST(FitLabelParams, BadInputGivesReasons) {
  LabelFitOptions options;
  options.initial.params[2].a_rough = 0.0;
  LabelFitResult result = FitLabelParams(MakeSuite(40, 1), options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.failure.find("a_rough"), std::string::npos) << result.failure;

  LabelTrainingWindow constant;
  for (int j = 0; j < 10; ++j) {
    constant.points.emplace_back(0.1f * j, 0.0f, 0.0f);
    constant.temperature_c.push_back(15.0f);
  }
  LabelTrainingWindow mismatched = constant;
  mismatched.temperature_c.pop_back();
  result = FitLabelParams({constant, mismatched}, LabelFitOptions{});
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.windows_skipped, 2);
  EXPECT_NE(result.failure.find("no usable training window"), std::string::npos);
}

struct HeldOut {
  LabelFitResult fit;
  LabelEvaluation table_two;
  LabelEvaluation fitted;
};

HeldOut FitAndEvaluate(DamagedEnergyForm form) {
  const std::vector<LabelTrainingWindow> train = MakeSuite(1, 20);
  const std::vector<LabelTrainingWindow> test = MakeSuite(500, 20);
  LabelFitOptions options;
  options.fit_samples = 1024;
  options.threads = 2;
  options.damaged_energy = form;
  options.initial =
      form == DamagedEnergyForm::kTableTwo ? FittedLabelParams{} : ExtendedStartParams();
  HeldOut out;
  out.fit = FitLabelParams(train, options);
  out.table_two = EvaluateLabeling(test, CachedOptions());
  if (out.fit.ok)
    out.fitted = EvaluateLabeling(test, WithFittedParams(CachedOptions(), out.fit.fitted));
  const LabelFitResult& fit = out.fit;
  std::printf(
      "%s: Table II robust: accuracy %.3f log loss %.3f; fitted: accuracy %.3f log loss %.3f\n",
      ToString(form), out.table_two.accuracy, out.table_two.log_loss, out.fitted.accuracy,
      out.fitted.log_loss);
  std::printf(
      "fitted: C a_var %.4g a_smooth %.4g, O a_var %.4g a_smooth %.4g, D a_rough %.4g "
      "a_var %.4g a_smooth %.4g, box %.4g K (%s)\n",
      fit.fitted.params[0].a_var, fit.fitted.params[0].a_smooth, fit.fitted.params[1].a_var,
      fit.fitted.params[1].a_smooth, fit.fitted.params[2].a_rough, fit.fitted.params[2].a_var,
      fit.fitted.params[2].a_smooth, fit.fitted.box_width, fit.solver_report.c_str());
  for (int t = 0; t < 3; ++t) {
    std::printf("true %d -> %d %d %d (table II %d %d %d)\n", t, out.fitted.confusion[t][0],
                out.fitted.confusion[t][1], out.fitted.confusion[t][2],
                out.table_two.confusion[t][0], out.table_two.confusion[t][1],
                out.table_two.confusion[t][2]);
  }
  return out;
}

TEST(FitLabelParams, TableTwoFormsImproveLogLossButNotDamaged) {
  const HeldOut out = FitAndEvaluate(DamagedEnergyForm::kTableTwo);
  ASSERT_TRUE(out.fit.ok) << out.fit.failure;
  EXPECT_LT(out.fit.final_log_loss, out.fit.initial_log_loss);
  EXPECT_EQ(out.fitted.failed, 0);
  EXPECT_LT(out.fitted.log_loss, out.table_two.log_loss - 0.1);
  // Finding: Eq. 5c alone cannot label streaky damaged windows, fitted or not.
  EXPECT_LE(out.fitted.confusion[2][2], 2);
}

TEST(FitLabelParams, ExtendedDamagedEnergyRaisesHeldOutAccuracy) {
  const HeldOut out = FitAndEvaluate(DamagedEnergyForm::kWithClosedTerms);
  ASSERT_TRUE(out.fit.ok) << out.fit.failure;
  EXPECT_LT(out.fit.final_log_loss, out.fit.initial_log_loss);
  EXPECT_EQ(out.fitted.failed, 0);
  EXPECT_LT(out.fitted.log_loss, out.table_two.log_loss);
  EXPECT_GE(out.fitted.accuracy, 0.9);
  EXPECT_GT(out.fitted.accuracy, out.table_two.accuracy + 0.15);
}

}  // namespace
}  // namespace thermo::core
