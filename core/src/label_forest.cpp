// Inference and validation of the label forest (label_forest.h).
#include "thermo/core/label_forest.h"

#include <cmath>
#include <cstring>

namespace thermo::core {
namespace {

std::uint64_t Fnv(std::uint64_t hash, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 0x100000001b3ull;
  }
  return hash;
}

bool ValidNode(const std::vector<ForestNode>& tree, std::size_t i, std::string* why) {
  const ForestNode& node = tree[i];
  const int size = static_cast<int>(tree.size());
  if (node.feature < 0) {
    double sum = 0.0;
    for (const double p : node.p) {
      if (!(p >= 0.0) || !std::isfinite(p)) {
        *why = "leaf frequencies must be finite and >= 0";
        return false;
      }
      sum += p;
    }
    if (std::abs(sum - 1.0) > 1e-6) {
      *why = "leaf frequencies must sum to 1";
      return false;
    }
    return true;
  }
  if (node.feature >= kForestInputs) {
    *why = "feature must be in [0, " + std::to_string(kForestInputs) + ")";
    return false;
  }
  if (!std::isfinite(node.threshold)) {
    *why = "threshold must be finite";
    return false;
  }
  const int self = static_cast<int>(i);
  if (node.left <= self || node.left >= size || node.right <= self || node.right >= size) {
    *why = "left and right must be later nodes of the same tree";
    return false;
  }
  return true;
}

}  // namespace

const char* ForestInputName(int input) {
  if (input >= 0 && input < kNumContextFeatures)
    return ToString(static_cast<ContextFeature>(input));
  if (input == kForestLogVariance) return "log_variance";
  if (input == kForestLogRatio) return "log_ratio";
  return "unknown";
}

bool LabelForest::IsValid(std::string* error) const {
  for (std::size_t t = 0; t < trees.size(); ++t) {
    const std::vector<ForestNode>& tree = trees[t];
    if (tree.empty()) {
      if (error != nullptr) *error = "label forest tree " + std::to_string(t) + " has no nodes";
      return false;
    }
    for (std::size_t i = 0; i < tree.size(); ++i) {
      std::string why;
      if (!ValidNode(tree, i, &why)) {
        if (error != nullptr) {
          *error =
              "label forest tree " + std::to_string(t) + " node " + std::to_string(i) + ": " + why;
        }
        return false;
      }
    }
  }
  return true;
}

std::array<double, kForestInputs> ForestInputs(
    const std::array<double, kNumContextFeatures>& context, double log_variance, double log_ratio) {
  std::array<double, kForestInputs> x{};
  for (int k = 0; k < kNumContextFeatures; ++k) x[k] = context[k];
  x[kForestLogVariance] = log_variance;
  x[kForestLogRatio] = log_ratio;
  return x;
}

std::array<double, kNumLabels> ForestProbabilities(const LabelForest& forest,
                                                   const std::array<double, kForestInputs>& x) {
  std::array<double, kNumLabels> sum{};
  for (const std::vector<ForestNode>& tree : forest.trees) {
    int i = 0;
    while (tree[i].feature >= 0) {
      const ForestNode& node = tree[i];
      const double value = x[node.feature];
      // NaN compares false: `!(value >= threshold)` sends it left.
      i = !(value >= node.threshold) ? node.left : node.right;
    }
    for (int label = 0; label < kNumLabels; ++label) sum[label] += tree[i].p[label];
  }
  if (!forest.trees.empty()) {
    for (double& s : sum) s /= static_cast<double>(forest.trees.size());
  }
  return sum;
}

std::array<double, kNumLabels> ForestEnergies(const std::array<double, kNumLabels>& p) {
  std::array<double, kNumLabels> energy{};
  const double norm = 1.0 + kNumLabels * kForestSmoothing;
  for (int label = 0; label < kNumLabels; ++label) {
    energy[label] = -std::log((p[label] + kForestSmoothing) / norm);
  }
  return energy;
}

std::uint64_t HashLabelForest(const LabelForest& forest, std::uint64_t hash) {
  for (const std::vector<ForestNode>& tree : forest.trees) {
    const std::uint64_t size = tree.size();
    hash = Fnv(hash, &size, sizeof size);
    for (const ForestNode& node : tree) {
      hash = Fnv(hash, &node.feature, sizeof node.feature);
      hash = Fnv(hash, &node.threshold, sizeof node.threshold);
      hash = Fnv(hash, &node.left, sizeof node.left);
      hash = Fnv(hash, &node.right, sizeof node.right);
      hash = Fnv(hash, node.p.data(), sizeof(double) * node.p.size());
    }
  }
  return hash;
}

}  // namespace thermo::core
