// A classification forest over a window's label features: the robust
// labeler's discriminative law, fitted offline on the training suite (`thermo
// fit`, core/fit label_fit.h FitLabelForest) and carried in the label model
// (label_model.h LogStatModel::forest, models/label_model.json).
//
// Why a forest: the context features (label_context.h) and the two sample
// statistics are strongly dependent (an edge's coldness, its streaks and the
// pane's dips all rise with a leak; all of them fall with a high-U pane), and
// what a value means depends on others (weak cold fingers are a leak on a
// well-insulated pane and noise on a cold one). The per-feature Student-t
// laws multiply as if the features were independent; axis-aligned trees learn
// the interactions and the missing-value patterns directly.
//
// Inputs (ForestInputs): the kNumContextFeatures context features in
// ContextFeature order, then the window's log variance a(t) and log roughness
// ratio b(t) (label_model.h). A NaN input (a feature the window lacks) goes
// to the left child at every split: the forest is trained with the same rule,
// so "unknown" is a value of its own, below every threshold.
//
// Output (ForestProbabilities): the mean over trees of the class frequencies
// of the training windows in the leaf each tree reaches, in label order. The
// labeling turns them into Boltzmann energies E_L = −log((p_L + ε)/(1 + 3ε))
// (ε = kForestSmoothing keeps a label no tree voted for finite) and posteriors
// p(L | window) ∝ exp(−E_L / τ) with the model's posterior temperature τ.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/label_context.h"
#include "thermo/core/types.h"

namespace thermo::core {

inline constexpr int kForestInputs = kNumContextFeatures + 2;
inline constexpr int kForestLogVariance = kNumContextFeatures;
inline constexpr int kForestLogRatio = kNumContextFeatures + 1;
// ε of the energies above: one vote in a thousand.
inline constexpr double kForestSmoothing = 1e-3;

// "coldness", …, "glass_streak", "log_variance", "log_ratio".
const char* ForestInputName(int input);

// One node: an internal node sends x to `left` when x[feature] < threshold or
// x[feature] is NaN, else to `right` (indices into the tree's nodes, always
// larger than the node's own); a leaf (feature < 0) holds the class
// frequencies p of its training windows (non-negative, summing to 1).
struct ForestNode {
  int feature = -1;
  double threshold = 0.0;
  int left = -1;
  int right = -1;
  std::array<double, kNumLabels> p{};
};

struct LabelForest {
  std::vector<std::vector<ForestNode>> trees;  // node 0 is each tree's root
  bool empty() const { return trees.empty(); }
  // Returns false with *error naming the tree and node when a tree is empty,
  // a split's feature is outside [0, kForestInputs), its threshold is not
  // finite, a child index does not point forward inside the tree, or a leaf's
  // frequencies are not finite, non-negative and summing to 1 (±1e-6).
  bool IsValid(std::string* error) const;
};

// The forest's inputs of a window (see above).
std::array<double, kForestInputs> ForestInputs(
    const std::array<double, kNumContextFeatures>& context, double log_variance, double log_ratio);

// The mean leaf frequencies over the trees (label order); all zero for an
// empty forest. The forest must be valid.
std::array<double, kNumLabels> ForestProbabilities(const LabelForest& forest,
                                                   const std::array<double, kForestInputs>& x);

// E_L = −log((p_L + ε)/(1 + 3ε)) of ForestProbabilities (see above).
std::array<double, kNumLabels> ForestEnergies(const std::array<double, kNumLabels>& p);

// FNV-1a over every number of the forest.
std::uint64_t HashLabelForest(const LabelForest& forest, std::uint64_t hash);

}  // namespace thermo::core
