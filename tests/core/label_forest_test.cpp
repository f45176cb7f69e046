// The label forest (core/label_forest.h, core/fit label_fit.h FitLabelForest):
// the traversal rule (NaN goes left), validation, the energies the labeling
// uses, a fit that learns an interaction of two context features the
// per-feature laws cannot, and independence of the thread count.
#include "thermo/core/label_forest.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "label_test_util.h"
#include "thermo/core/label_fit.h"
#include "thermo/core/labeling.h"

namespace thermo::core {
namespace {

ForestNode Leaf(double closed, double open, double damaged) {
  ForestNode leaf;
  leaf.p = {closed, open, damaged};
  return leaf;
}

ForestNode SplitNode(int feature, double threshold, int left, int right) {
  ForestNode node;
  node.feature = feature;
  node.threshold = threshold;
  node.left = left;
  node.right = right;
  return node;
}

// One tree: coldness < 0.5 (or unknown) → closed, else damaged.
LabelForest OneSplit() {
  LabelForest forest;
  forest.trees.push_back({SplitNode(kColdness, 0.5, 1, 2), Leaf(1, 0, 0), Leaf(0, 0, 1)});
  return forest;
}

TEST(LabelForest, UnknownInputsGoLeftAndValuesAtTheThresholdRight) {
  const LabelForest forest = OneSplit();
  ASSERT_TRUE(forest.IsValid(nullptr));
  std::array<double, kForestInputs> x{};
  x[kColdness] = 0.2;
  EXPECT_EQ(ForestProbabilities(forest, x)[0], 1.0);
  x[kColdness] = 0.5;
  EXPECT_EQ(ForestProbabilities(forest, x)[2], 1.0);
  x[kColdness] = std::nan("");
  EXPECT_EQ(ForestProbabilities(forest, x)[0], 1.0);
  // Two trees average their leaves.
  LabelForest two = forest;
  two.trees.push_back({Leaf(0, 1, 0)});
  x[kColdness] = 0.9;
  const auto p = ForestProbabilities(two, x);
  EXPECT_DOUBLE_EQ(p[1], 0.5);
  EXPECT_DOUBLE_EQ(p[2], 0.5);
}

TEST(LabelForest, ValidationNamesTheTreeAndNode) {
  std::string error;
  LabelForest backwards = OneSplit();
  backwards.trees[0][0].left = 0;
  EXPECT_FALSE(backwards.IsValid(&error));
  EXPECT_NE(error.find("tree 0 node 0"), std::string::npos) << error;
  LabelForest bad_feature = OneSplit();
  bad_feature.trees[0][0].feature = kForestInputs;
  EXPECT_FALSE(bad_feature.IsValid(&error));
  LabelForest bad_leaf = OneSplit();
  bad_leaf.trees[0][2].p = {0.5, 0.2, 0.2};
  EXPECT_FALSE(bad_leaf.IsValid(&error));
  EXPECT_NE(error.find("node 2"), std::string::npos) << error;
  LabelForest empty_tree;
  empty_tree.trees.emplace_back();
  EXPECT_FALSE(empty_tree.IsValid(&error));
  LogStatModel model;
  model.forest = bad_leaf;
  EXPECT_FALSE(model.IsValid(&error));
}

TEST(LabelForest, LabelWindowTakesTheForestsEnergiesAndTemperature) {
  LogStatModel model;
  model.forest.trees.push_back({Leaf(0.1, 0.2, 0.7)});
  model.posterior_temperature = 2.0;
  LabelingOptions options;
  options.model = model;
  const LabelTrainingWindow window = fixtures::MakeWindow(WindowLabel::kClosed, 7);
  const LabelingResult result =
      LabelWindow(window.points, window.temperature_c, NoContextFeatures(), options);
  ASSERT_TRUE(result.ok) << result.failure;
  const std::array<double, kNumLabels> energy = ForestEnergies({0.1, 0.2, 0.7});
  double total = 0.0;
  for (int l = 0; l < kNumLabels; ++l) total += std::exp(-energy[l] / 2.0);
  for (int l = 0; l < kNumLabels; ++l) {
    EXPECT_DOUBLE_EQ(result.energy[l], energy[l]);
    EXPECT_EQ(result.log_z[l], 0.0);
    EXPECT_NEAR(result.posterior[l], std::exp(-energy[l] / 2.0) / total, 1e-12);
  }
  EXPECT_EQ(result.label, WindowLabel::kDamaged);
  // A label no tree votes for keeps a finite energy.
  EXPECT_TRUE(std::isfinite(ForestEnergies({1.0, 0.0, 0.0})[1]));
}

// Windows whose label is the XOR of two context features' signs (closed when
// both agree, damaged otherwise; open windows have a large third feature):
// each feature alone carries no information about closed against damaged.
std::vector<LabelTrainingWindow> XorWindows(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<LabelTrainingWindow> windows;
  for (int i = 0; i < count; ++i) {
    const WindowLabel state = static_cast<WindowLabel>(i % kNumLabels);
    LabelTrainingWindow window = fixtures::MakeWindow(WindowLabel::kClosed, seed + i);
    window.label = state;
    window.context = NoContextFeatures();
    double a = uniform(rng), b = uniform(rng);
    if (state == WindowLabel::kClosed && a * b < 0) b = -b;
    if (state == WindowLabel::kDamaged && a * b > 0) b = -b;
    window.context[kEdgeColdMax] = a;
    window.context[kGlassStreak] = b;
    window.context[kFill] = state == WindowLabel::kOpen ? 2.0 + uniform(rng) : uniform(rng);
    if (i % 7 == 0) window.context[kColdTail] = uniform(rng);  // sometimes known
    windows.push_back(std::move(window));
  }
  return windows;
}

double Accuracy(const LogStatModel& model, const std::vector<LabelTrainingWindow>& windows) {
  LabelingOptions options;
  options.model = model;
  int right = 0;
  for (const LabelTrainingWindow& w : windows) {
    const LabelingResult r = LabelWindow(w.points, w.temperature_c, w.context, options);
    right += r.ok && r.label == w.label ? 1 : 0;
  }
  return static_cast<double>(right) / windows.size();
}

TEST(FitLabelForest, LearnsAnInteractionAndIsCalibratedOutOfBag) {
  const std::vector<LabelTrainingWindow> train = XorWindows(11, 240);
  const std::vector<LabelTrainingWindow> held_out = XorWindows(9011, 120);
  LabelForestFitOptions options;
  options.trees = 60;
  options.seed = 3;
  const LabelForestFitResult fit = FitLabelForest(train, options);
  ASSERT_TRUE(fit.ok) << fit.failure;
  ASSERT_TRUE(fit.model.IsValid(nullptr));
  EXPECT_EQ(fit.windows_used, 240);
  EXPECT_EQ(fit.model.forest.trees.size(), 60u);
  EXPECT_GT(fit.out_of_bag_windows, 230);
  EXPECT_GT(fit.out_of_bag_accuracy, 0.72) << "out-of-bag";
  EXPECT_LE(fit.out_of_bag_log_loss_after, fit.out_of_bag_log_loss_before + 1e-12);
  const double forest_accuracy = Accuracy(fit.model, held_out);
  EXPECT_GT(forest_accuracy, 0.78) << "held out";

  // The per-feature Student-t laws cannot: each feature is uninformative alone.
  LogStatFitOptions naive;
  naive.fit_context = true;
  naive.fit_samples = 64;
  const LogStatFitResult stat = FitLogStatModel(train, naive);
  ASSERT_TRUE(stat.ok) << stat.failure;
  const double naive_accuracy = Accuracy(stat.model, held_out);
  EXPECT_LT(naive_accuracy, 0.72) << "per-feature laws";
  std::printf("held-out accuracy: forest %.3f (out of bag %.3f), per-feature laws %.3f\n",
              forest_accuracy, fit.out_of_bag_accuracy, naive_accuracy);
}

TEST(FitLabelForest, ThreadCountAndRepeatsDoNotChangeTheForest) {
  const std::vector<LabelTrainingWindow> train = XorWindows(21, 120);
  LabelForestFitOptions options;
  options.trees = 24;
  options.seed = 5;
  options.threads = 1;
  const LabelForestFitResult one = FitLabelForest(train, options);
  options.threads = 2;
  const LabelForestFitResult two = FitLabelForest(train, options);
  const LabelForestFitResult again = FitLabelForest(train, options);
  ASSERT_TRUE(one.ok && two.ok && again.ok);
  EXPECT_EQ(HashLabelForest(one.model.forest, 0), HashLabelForest(two.model.forest, 0));
  EXPECT_EQ(HashLabelForest(two.model.forest, 0), HashLabelForest(again.model.forest, 0));
  EXPECT_EQ(one.model.posterior_temperature, two.model.posterior_temperature);
  options.seed = 6;
  EXPECT_NE(HashLabelForest(FitLabelForest(train, options).model.forest, 0),
            HashLabelForest(one.model.forest, 0));
}

TEST(FitLabelForest, BadOptionsAreRefused) {
  LabelForestFitOptions options;
  options.trees = 0;
  const LabelForestFitResult fit = FitLabelForest(XorWindows(1, 9), options);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.failure.find("trees"), std::string::npos) << fit.failure;
  options.trees = 5;
  options.features_per_split = kForestInputs + 1;
  EXPECT_FALSE(FitLabelForest(XorWindows(1, 9), options).ok);
}

}  // namespace
}  // namespace thermo::core
