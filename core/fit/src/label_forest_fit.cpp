// Growing the label forest (label_fit.h FitLabelForest): bootstrap draws,
// CART trees with Gini impurity, out-of-bag calibration.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "cross_entropy_fit.h"
#include "estimator_internal.h"
#include "thermo/base/parallel.h"
#include "thermo/core/label_fit.h"

namespace thermo::core {
namespace {

using Inputs = std::array<double, kForestInputs>;

// SplitMix64: a small generator whose sequence is the same on every platform
// (the standard distributions are not).
struct SplitMix {
  std::uint64_t state;
  std::uint64_t Next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::size_t Below(std::size_t n) { return static_cast<std::size_t>(Next() % n); }
};

// NaN sorts below every number (it goes left at every split).
double SortKey(double value) {
  return std::isnan(value) ? -std::numeric_limits<double>::infinity() : value;
}

double Gini(const std::array<double, kNumLabels>& counts, double total) {
  if (!(total > 0.0)) return 0.0;
  double sum = 0.0;
  for (const double c : counts) sum += (c / total) * (c / total);
  return 1.0 - sum;
}

struct Split {
  int feature = -1;
  double threshold = 0.0;
  double gain = 0.0;
};

// One tree on the windows of weight > 0 (bootstrap multiplicities).
class TreeBuilder {
 public:
  TreeBuilder(const std::vector<Inputs>& x, const std::vector<int>& y,
              const std::vector<int>& weight, const LabelForestFitOptions& options,
              int features_per_split, std::uint64_t seed)
      : x_(x),
        y_(y),
        weight_(weight),
        options_(options),
        per_split_(features_per_split),
        rng_{seed} {}

  std::vector<ForestNode> Build() {
    std::vector<int> index;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      if (weight_[i] > 0) index.push_back(static_cast<int>(i));
    }
    Grow(&index, 0, index.size());
    return std::move(nodes_);
  }

 private:
  int Grow(std::vector<int>* index, std::size_t begin, std::size_t end) {
    const int self = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    std::array<double, kNumLabels> counts{};
    for (std::size_t k = begin; k < end; ++k) counts[y_[(*index)[k]]] += weight_[(*index)[k]];
    const double total = counts[0] + counts[1] + counts[2];
    const Split split = BestSplit(*index, begin, end, counts, total, end - begin);
    if (split.feature < 0) {
      for (int label = 0; label < kNumLabels; ++label)
        nodes_[self].p[label] = counts[label] / total;
      return self;
    }
    const auto middle =
        std::stable_partition(index->begin() + static_cast<std::ptrdiff_t>(begin),
                              index->begin() + static_cast<std::ptrdiff_t>(end),
                              [&](int i) { return !(x_[i][split.feature] >= split.threshold); });
    const auto mid = static_cast<std::size_t>(middle - index->begin());
    nodes_[self].feature = split.feature;
    nodes_[self].threshold = split.threshold;
    const int left = Grow(index, begin, mid);
    const int right = Grow(index, mid, end);
    nodes_[self].left = left;
    nodes_[self].right = right;
    return self;
  }

  // The best split over features_per_split inputs drawn for this node, or
  // none (feature −1) for a pure node, a node with fewer than 2·min_leaf
  // distinct windows or one without a split that leaves min_leaf distinct
  // windows on both sides and lowers the impurity. (Distinct windows, not
  // draws: a window drawn three times is still one window, and a leaf of one
  // window repeated would fit it alone.)
  Split BestSplit(const std::vector<int>& index, std::size_t begin, std::size_t end,
                  const std::array<double, kNumLabels>& counts, double total,
                  std::size_t distinct) {
    Split best;
    const double parent = Gini(counts, total);
    const auto min_leaf = static_cast<std::size_t>(options_.min_leaf);
    if (parent <= 0.0 || distinct < 2 * min_leaf) return best;
    std::array<int, kForestInputs> order{};
    std::iota(order.begin(), order.end(), 0);
    std::vector<std::pair<double, int>> sorted(end - begin);
    for (int f = 0; f < per_split_; ++f) {
      std::swap(order[f], order[f + static_cast<int>(rng_.Below(kForestInputs - f))]);
      const int feature = order[f];
      for (std::size_t k = begin; k < end; ++k) {
        sorted[k - begin] = {SortKey(x_[index[k]][feature]), index[k]};
      }
      std::stable_sort(sorted.begin(), sorted.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      std::array<double, kNumLabels> left{};
      double left_total = 0.0;
      for (std::size_t k = 1; k < sorted.size(); ++k) {
        const int previous = sorted[k - 1].second;
        left[y_[previous]] += weight_[previous];
        left_total += weight_[previous];
        if (!(sorted[k].first > sorted[k - 1].first)) continue;
        const double right_total = total - left_total;
        if (k < min_leaf || sorted.size() - k < min_leaf) continue;
        std::array<double, kNumLabels> right{};
        for (int label = 0; label < kNumLabels; ++label) right[label] = counts[label] - left[label];
        const double gain =
            parent -
            (left_total * Gini(left, left_total) + right_total * Gini(right, right_total)) / total;
        if (gain > best.gain + 1e-12) {
          best.feature = feature;
          best.gain = gain;
          best.threshold = Threshold(sorted[k - 1].first, sorted[k].first);
        }
      }
    }
    return best;
  }

  // Between neighbouring sorted keys a < b: the midpoint, or b when a is the
  // NaN key (−∞) or the midpoint rounds onto a.
  static double Threshold(double a, double b) {
    if (!std::isfinite(a)) return b;
    const double mid = a + 0.5 * (b - a);
    return mid > a ? mid : b;
  }

  const std::vector<Inputs>& x_;
  const std::vector<int>& y_;
  const std::vector<int>& weight_;
  const LabelForestFitOptions& options_;
  int per_split_;
  SplitMix rng_;
  std::vector<ForestNode> nodes_;
};

// The leaf frequencies tree `tree` gives x.
const std::array<double, kNumLabels>& TreeLeaf(const std::vector<ForestNode>& tree,
                                               const Inputs& x) {
  int i = 0;
  while (tree[i].feature >= 0) {
    i = !(x[tree[i].feature] >= tree[i].threshold) ? tree[i].left : tree[i].right;
  }
  return tree[i].p;
}

// The out-of-bag posteriors (smoothed as the labeling smooths them) of the
// windows some tree did not draw, into *posteriors / *labels.
void OutOfBag(const LabelForest& forest, const std::vector<Inputs>& x, const std::vector<int>& y,
              const std::vector<std::vector<int>>& weights,
              std::vector<std::array<double, kNumLabels>>* posteriors, std::vector<int>* labels) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::array<double, kNumLabels> sum{};
    int trees = 0;
    for (std::size_t t = 0; t < forest.trees.size(); ++t) {
      if (weights[t][i] > 0) continue;
      const std::array<double, kNumLabels>& p = TreeLeaf(forest.trees[t], x[i]);
      for (int label = 0; label < kNumLabels; ++label) sum[label] += p[label];
      ++trees;
    }
    if (trees == 0) continue;
    for (double& s : sum) s /= trees;
    const std::array<double, kNumLabels> energy = ForestEnergies(sum);
    std::array<double, kNumLabels> posterior{};
    for (int label = 0; label < kNumLabels; ++label) posterior[label] = std::exp(-energy[label]);
    posteriors->push_back(posterior);
    labels->push_back(y[i]);
  }
}

}  // namespace

bool LabelForestFitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (trees < 1 || trees > 10000) return fail("label forest: trees must be in [1, 10000]");
  if (min_leaf < 1) return fail("label forest: min_leaf must be >= 1");
  if (features_per_split < 0 || features_per_split > kForestInputs) {
    return fail("label forest: features_per_split must be in [0, " + std::to_string(kForestInputs) +
                "]");
  }
  if (k_neighbours < 1) return fail("label forest: k_neighbours must be >= 1");
  return base.IsValid(error);
}

std::vector<std::array<double, kForestInputs>> WindowForestInputs(
    const std::vector<LabelTrainingWindow>& windows, int k_neighbours, const LogStatModel& base,
    int threads, std::vector<bool>* usable) {
  internal::SobolWindowOptions prepare;
  prepare.k_neighbours = k_neighbours;
  prepare.fit_samples = 0;
  prepare.in_frame = true;
  prepare.threads = threads;
  const std::vector<internal::SobolWindow> prepared =
      internal::PrepareSobolWindows(windows, prepare);
  std::vector<std::array<double, kForestInputs>> inputs(windows.size());
  usable->assign(windows.size(), false);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    if (!prepared[i].usable) continue;
    const LogStatFeatures stats = ComputeLogStatFeatures(
        EnergyTerms{prepared[i].variance_sum, prepared[i].roughness_sum}, prepared[i].n, base);
    inputs[i] = ForestInputs(windows[i].context, stats.log_variance, stats.log_ratio);
    (*usable)[i] = true;
  }
  return inputs;
}

LabelForestFitResult FitLabelForest(const std::vector<LabelTrainingWindow>& windows,
                                    const LabelForestFitOptions& options) {
  LabelForestFitResult result;
  if (std::string why; !options.IsValid(&why)) {
    result.failure = why;
    return result;
  }
  std::vector<bool> usable;
  const std::vector<Inputs> all =
      WindowForestInputs(windows, options.k_neighbours, options.base, options.threads, &usable);
  std::vector<Inputs> x;
  std::vector<int> y;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    if (!usable[i]) continue;
    x.push_back(all[i]);
    y.push_back(static_cast<int>(windows[i].label));
  }
  result.windows_used = static_cast<int>(x.size());
  result.windows_skipped = static_cast<int>(windows.size() - x.size());
  if (x.size() < 2) {
    result.failure = "label forest: fewer than 2 usable training windows";
    return result;
  }
  const int per_split =
      options.features_per_split > 0
          ? options.features_per_split
          : std::max(1, static_cast<int>(std::lround(std::sqrt(double(kForestInputs)))));
  std::vector<std::vector<int>> weights(options.trees, std::vector<int>(x.size(), 0));
  result.model = options.base;
  result.model.forest.trees.assign(options.trees, {});
  base::ParallelFor(options.trees, 1, options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      SplitMix draw{internal::MixSeed(options.seed, 2 * t)};
      for (std::size_t k = 0; k < x.size(); ++k) ++weights[t][draw.Below(x.size())];
      TreeBuilder builder(x, y, weights[t], options, per_split,
                          internal::MixSeed(options.seed, 2 * t + 1));
      result.model.forest.trees[t] = builder.Build();
    }
  });
  for (const auto& tree : result.model.forest.trees) result.nodes += static_cast<int>(tree.size());

  std::vector<std::array<double, kNumLabels>> posteriors;
  std::vector<int> labels;
  OutOfBag(result.model.forest, x, y, weights, &posteriors, &labels);
  result.out_of_bag_windows = static_cast<int>(posteriors.size());
  const double tau = FitPosteriorTemperature(posteriors, labels);
  result.model.posterior_temperature = tau;
  int right = 0;
  for (std::size_t i = 0; i < posteriors.size(); ++i) {
    const auto best = std::max_element(posteriors[i].begin(), posteriors[i].end());
    right += static_cast<int>(best - posteriors[i].begin()) == labels[i] ? 1 : 0;
  }
  if (!posteriors.empty()) result.out_of_bag_accuracy = double(right) / posteriors.size();
  result.out_of_bag_log_loss_before = MeanLogLoss(posteriors, labels, 1.0);
  result.out_of_bag_log_loss_after = MeanLogLoss(posteriors, labels, tau);
  result.out_of_bag_ece_before = ExpectedCalibrationError(posteriors, labels);
  std::vector<std::array<double, kNumLabels>> tempered;
  for (const auto& p : posteriors) tempered.push_back(TemperedPosterior(p, tau));
  result.out_of_bag_ece_after = ExpectedCalibrationError(tempered, labels);
  result.ok = true;
  return result;
}

}  // namespace thermo::core
