// The built-in label model (models/label_model.json through
// scenarios::DefaultLabelModel): its energies, log Z and posteriors against a
// direct transcription of core/label_model.h (and of core/label_forest.h when
// the model carries a forest) on synthetic windows
// (tests/core/label_test_util.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../core/label_test_util.h"
#include "thermo/core/label_model.h"
#include "thermo/core/labeling.h"
#include "thermo/scenarios/label_model_file.h"

namespace thermo::core {
namespace {

using fixtures::MakeSuite;

// The default model's log score of label l on window t by a direct
// transcription of label_model.h: brute-force K = 4 nearest neighbours,
// S2, R, a(t), b(t), the Student-t energy, and log Z_l on [0, Δ]^n by plain
// Monte Carlo with its own generator (the log-statistics integrand is nearly
// flat on the box, so 4000 draws give log Z to about 1e-3).
struct Transcribed {
  std::array<double, kNumLabels> energy{}, log_z{}, log_z_se{}, posterior{};
};

Transcribed Transcribe(const LabelTrainingWindow& window, const LogStatModel& model) {
  const int n = static_cast<int>(window.points.size());
  constexpr int kK = 4;
  std::vector<std::array<int, kK>> neighbours(n);
  for (int j = 0; j < n; ++j) {
    std::vector<std::pair<float, int>> by_distance;
    for (int k = 0; k < n; ++k) {
      if (k != j) by_distance.emplace_back((window.points[k] - window.points[j]).squaredNorm(), k);
    }
    std::partial_sort(by_distance.begin(), by_distance.begin() + kK, by_distance.end());
    for (int k = 0; k < kK; ++k) neighbours[j][k] = by_distance[k].second;
  }
  // a(t) and b(t) from S2 and R.
  auto statistics = [&](const std::vector<double>& t) {
    double mean = 0.0;
    for (double v : t) mean += v / n;
    double s2 = 0.0, r = 0.0;
    for (int j = 0; j < n; ++j) {
      s2 += (t[j] - mean) * (t[j] - mean);
      for (int k : neighbours[j]) r += std::abs(t[j] - t[k]) / kK;
    }
    return std::pair<double, double>{
        std::log(s2 / n + model.variance_floor_k2),
        std::log((r / n + model.roughness_floor_k) / std::sqrt(s2 / n + model.variance_floor_k2))};
  };
  auto energies = [&](const std::vector<double>& t) {
    const auto [a, b] = statistics(t);
    std::array<double, kNumLabels> e{};
    const double nu = model.tail_dof;
    for (int l = 0; l < kNumLabels; ++l) {
      const LogStatParams& p = model.labels[l];
      const double za = (a - p.var_mean) / p.var_width, zb = (b - p.ratio_mean) / p.ratio_width;
      e[l] = nu / 2 * (std::log1p(za * za / nu) + std::log1p(zb * zb / nu));
    }
    return e;
  };
  Transcribed out;
  if (model.UsesForest()) {
    // label_forest.h: the inputs (no context: all NaN, then a and b), each
    // tree's leaf (NaN and values below the threshold go left), the mean leaf
    // frequencies, E = −log((p + ε)/(1 + 3ε)), no Z, posteriors at τ.
    std::vector<double> x(kNumContextFeatures + 2, std::nan(""));
    std::tie(x[kNumContextFeatures], x[kNumContextFeatures + 1]) =
        statistics(std::vector<double>(window.temperature_c.begin(), window.temperature_c.end()));
    std::array<double, kNumLabels> p{};
    for (const auto& tree : model.forest.trees) {
      int i = 0;
      while (tree[i].feature >= 0) {
        const double v = x[tree[i].feature];
        i = (std::isnan(v) || v < tree[i].threshold) ? tree[i].left : tree[i].right;
      }
      for (int l = 0; l < kNumLabels; ++l) p[l] += tree[i].p[l] / model.forest.trees.size();
    }
    double total = 0.0;
    for (int l = 0; l < kNumLabels; ++l) {
      out.energy[l] = -std::log((p[l] + 1e-3) / (1.0 + 3e-3));
      total += std::exp(-out.energy[l] / model.posterior_temperature);
    }
    for (int l = 0; l < kNumLabels; ++l) {
      out.posterior[l] = std::exp(-out.energy[l] / model.posterior_temperature) / total;
    }
    return out;
  }
  out.energy =
      energies(std::vector<double>(window.temperature_c.begin(), window.temperature_c.end()));
  constexpr int kDraws = 4000;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uniform(0.0, model.box_width);
  std::array<double, kNumLabels> sum{}, sum_squares{};
  std::vector<double> t(n);
  for (int s = 0; s < kDraws; ++s) {
    for (double& v : t) v = uniform(rng);
    const std::array<double, kNumLabels> e = energies(t);
    for (int l = 0; l < kNumLabels; ++l) {
      const double w = std::exp(-e[l]);
      sum[l] += w;
      sum_squares[l] += w * w;
    }
  }
  std::array<double, kNumLabels> score{};
  for (int l = 0; l < kNumLabels; ++l) {
    const double mean = sum[l] / kDraws;
    const double variance = sum_squares[l] / kDraws - mean * mean;
    out.log_z[l] = n * std::log(model.box_width) + std::log(mean);
    out.log_z_se[l] = std::sqrt(std::max(variance, 0.0) / kDraws) / mean;
    score[l] = (-out.energy[l] - out.log_z[l]) / model.posterior_temperature;
  }
  const double top = *std::max_element(score.begin(), score.end());
  double total = 0.0;
  for (double v : score) total += std::exp(v - top);
  for (int l = 0; l < kNumLabels; ++l) out.posterior[l] = std::exp(score[l] - top) / total;
  return out;
}

TEST(DefaultLabelModel, IsValid) {
  const LogStatModel& model = scenarios::DefaultLabelModel();
  std::string error;
  EXPECT_TRUE(model.IsValid(&error)) << error;
  EXPECT_FALSE(model.provenance.empty());
}

TEST(DefaultLabelModel, PosteriorsMatchADirectTranscription) {
  LabelingOptions options;
  options.model = scenarios::DefaultLabelModel();
  for (const LabelTrainingWindow& window : MakeSuite(300, 2)) {
    const LabelingResult result = LabelWindow(window.points, window.temperature_c, options);
    ASSERT_TRUE(result.ok) << result.failure;
    const Transcribed expected = Transcribe(window, options.model);
    for (int l = 0; l < kNumLabels; ++l) {
      EXPECT_NEAR(result.energy[l], expected.energy[l], 1e-6 * (1 + std::abs(expected.energy[l])))
          << ToString(window.label) << " label " << l;
      const double tolerance = 4.0 * std::hypot(result.log_z_std_error[l], expected.log_z_se[l]);
      EXPECT_NEAR(result.log_z[l], expected.log_z[l], tolerance)
          << ToString(window.label) << " label " << l;
      EXPECT_NEAR(result.posterior[l], expected.posterior[l], 0.01)
          << ToString(window.label) << " label " << l;
    }
    std::printf("%-8s posterior %.3f %.3f %.3f (transcribed %.3f %.3f %.3f) log Z se %.1e %.1e\n",
                ToString(window.label), result.posterior[0], result.posterior[1],
                result.posterior[2], expected.posterior[0], expected.posterior[1],
                expected.posterior[2], result.log_z_std_error[0], expected.log_z_se[0]);
  }
}

}  // namespace
}  // namespace thermo::core
