// MAP window labeling of the paper's Section IV: energies (Eq. 5a–5c), Z per
// label (Eq. 6, by the paper's estimator of Eq. 8–11 or on a box of width Δ),
// posteriors with equal priors (Eq. 2–3) in log space, p_error = 1 − max
// posterior (Table III).
#include "thermo/core/labeling.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "estimator_internal.h"

namespace thermo::core {
namespace {

constexpr int kPaperSamples = 1000;    // §V: "approximated with 1000 samples"
constexpr int kRobustSamples = 16384;  // 16 Sobol' replicates × 1024 points
constexpr int kRobustReplicates = 16;

// n points on a near-square grid with 0.1 m spacing: the canonical window of
// the offline mode (the octree subsample of a window is roughly regular).
std::vector<Eigen::Vector3f> CanonicalWindow(int n) {
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::vector<Eigen::Vector3f> points;
  points.reserve(n);
  for (int j = 0; j < n; ++j) {
    points.emplace_back(0.1f * static_cast<float>(j % columns),
                        0.1f * static_cast<float>(j / columns), 0.0f);
  }
  return points;
}

std::uint64_t HashClusters(std::uint64_t hash, const std::vector<int>& cluster) {
  for (int index : cluster) {
    hash ^= static_cast<std::uint64_t>(index) + 0x9e3779b97f4a7c15ull + (hash << 6) + (hash >> 2);
  }
  return hash;
}

// The robust variant's normalised-statistics model (label_model.h) labels:
// its energies, its Z on the model's box and its temperatures in the room's frame.
bool UsesLogStatistics(const LabelingOptions& options) {
  return options.variant != Variant::kPaper &&
         options.robust_energy == RobustEnergy::kLogStatistics;
}

// "" when LabelWindow's inputs are usable, else its failure message.
std::string InputFailure(const std::vector<Eigen::Vector3f>& points,
                         const std::vector<float>& temperature_c, const ContextFrame& frame,
                         const LabelingOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return error;
  if (points.size() != temperature_c.size()) {
    return "labeling got " + std::to_string(points.size()) + " points but " +
           std::to_string(temperature_c.size()) + " temperatures";
  }
  if (!(frame.scale_k > 0.0) || !std::isfinite(frame.scale_k) || !std::isfinite(frame.sign)) {
    return "labeling got a temperature frame with a non-positive or non-finite scale";
  }
  return "";
}

// The points with a finite position and temperature, in input order, and
// their temperatures times `factor`.
void FinitePoints(const std::vector<Eigen::Vector3f>& points,
                  const std::vector<float>& temperature_c, double factor,
                  std::vector<Eigen::Vector3f>* used_points, std::vector<double>* t) {
  for (std::size_t j = 0; j < points.size(); ++j) {
    if (std::isfinite(temperature_c[j]) && points[j].allFinite()) {
      used_points->push_back(points[j]);
      t->push_back(factor * temperature_c[j]);
    }
  }
}

// What every label's Z estimate of one window shares: the graph and points Z
// is computed for (the window's, or the canonical one offline), the paper's
// clusters, the cache-key hashes, the cache and the sample count.
struct ZSetting {
  std::vector<Eigen::Vector3f> points;
  NeighbourGraph graph;
  std::vector<int> clusters;
  std::uint64_t graph_hash = 0, damaged_hash = 0, model_hash = 0;
  ZCache* cache = nullptr;
  std::int64_t samples = 0;
};

ZSetting MakeZSetting(const std::vector<Eigen::Vector3f>& used_points, const NeighbourGraph& graph,
                      const LabelingOptions& options) {
  const bool paper = options.variant == Variant::kPaper;
  const bool offline = options.z_mode == ZMode::kOffline;
  const int n = static_cast<int>(used_points.size());
  ZSetting z;
  z.points = offline ? CanonicalWindow(n) : used_points;
  z.graph = offline ? BuildNeighbourGraph(z.points, options.k_neighbours) : graph;
  z.graph_hash = z.graph.Hash();
  if (paper) {
    z.clusters = PaperClusters(z.points, options.paper_clusters);
    z.graph_hash = HashClusters(z.graph_hash, z.clusters);
  }
  // The extended damaged form changes E_D for the same parameters: keep its
  // cache entries apart (the key has no field for the form).
  z.damaged_hash = options.damaged_energy == DamagedEnergyForm::kWithClosedTerms
                       ? HashClusters(z.graph_hash, {0x44414d47})
                       : z.graph_hash;
  // The normalised-statistics model's numbers go into the cache key through
  // the graph hash (the key has no field for them).
  z.model_hash = z.graph_hash ^ (HashLogStatModel(options.model) + 0x9e3779b97f4a7c15ull +
                                 (z.graph_hash << 6) + (z.graph_hash >> 2));
  z.cache = options.z_cache != nullptr ? options.z_cache : &DefaultZCache();
  z.samples = options.z_samples > 0 ? options.z_samples : (paper ? kPaperSamples : kRobustSamples);
  return z;
}

// log Z of `label` from the cache, or estimated and cached; *cached tells which.
ZEstimate LabelLogZ(WindowLabel label, const EnergyParams& params, const ZSetting& setting,
                    const LabelingOptions& options, bool* cached) {
  const bool paper = options.variant == Variant::kPaper;
  const bool log_stat = UsesLogStatistics(options);
  const int label_index = static_cast<int>(label);
  const NeighbourGraph& z_graph = setting.graph;
  ZCacheKey key;
  key.label = label;
  key.n = static_cast<int>(setting.points.size());
  key.k = options.k_neighbours;
  key.box_width = paper ? 0.0 : (log_stat ? options.model.box_width : options.box_width);
  key.params = params;
  key.estimator = paper ? ZEstimatorKind::kPaper : options.robust_estimator;
  key.n_samples = setting.samples;
  key.seed = internal::MixSeed(options.seed, static_cast<std::uint64_t>(label_index));
  key.graph_hash = log_stat                         ? setting.model_hash
                   : label == WindowLabel::kDamaged ? setting.damaged_hash
                                                    : setting.graph_hash;
  ZEstimate z;
  *cached = setting.cache->Lookup(key, &z);
  if (*cached) return z;
  LogWeightFn log_weight = LabelLogWeight(label, params, z_graph);
  if (log_stat) {
    const LogStatModel& model = options.model;
    const LogStatParams stat_params = model.labels[label_index];
    log_weight = [&model, stat_params, &z_graph](const double* x) {
      return -LogStatEnergy(
          stat_params, ComputeLogStatFeatures(ComputeEnergyTerms(z_graph, x), z_graph.n, model),
          model.tail_dof);
    };
  } else if (label == WindowLabel::kDamaged &&
             options.damaged_energy == DamagedEnergyForm::kWithClosedTerms) {
    const double inv_t = 1.0 / params.temperature;
    log_weight = [params, inv_t, &z_graph](const double* x) {
      return -LabelingEnergy(WindowLabel::kDamaged, params, DamagedEnergyForm::kWithClosedTerms,
                             ComputeEnergyTerms(z_graph, x), z_graph.n) *
             inv_t;
    };
  }
  if (paper) {
    z = EstimatePaperLogZ(key.n, log_weight, PaperProposalFor(label, setting.clusters),
                          setting.samples, key.seed, options.threads);
  } else {
    BoxEstimatorOptions box;
    box.kind = options.robust_estimator;
    box.n_samples = setting.samples;
    box.seed = key.seed;
    box.threads = options.threads;
    box.replicates = kRobustReplicates;
    z = EstimateBoxLogZ(key.n, log_weight, key.box_width, box);
  }
  setting.cache->Insert(key, z);
  return z;
}

// Every label's score log p(L | t) + const of the energy models (Eq. 2–4 with
// equal priors: −E_L/T_L − log Z_L), with energy, log Z, its standard error
// and z_from_cache written to *result.
std::array<double, kNumLabels> EnergyScores(
    const std::vector<Eigen::Vector3f>& used_points, const NeighbourGraph& graph,
    const EnergyTerms& terms, const LogStatFeatures& features,
    const std::array<double, kNumContextFeatures>& context_features, const LabelingOptions& options,
    LabelingResult* result) {
  const bool log_stat = UsesLogStatistics(options);
  const int n = static_cast<int>(used_points.size());
  const ZSetting setting = MakeZSetting(used_points, graph, options);
  std::array<double, kNumLabels> log_score{};
  bool all_cached = true;
  for (int label_index = 0; label_index < kNumLabels; ++label_index) {
    const WindowLabel label = static_cast<WindowLabel>(label_index);
    // The log-statistics model has T = 1 (the default EnergyParams).
    const EnergyParams params = log_stat ? EnergyParams{} : options.params[label_index];
    result->energy[label_index] =
        log_stat
            ? LogStatEnergy(options.model.labels[label_index], features, options.model.tail_dof)
            : LabelingEnergy(label, params, options.damaged_energy, terms, n);
    bool cached = false;
    ZEstimate z = LabelLogZ(label, params, setting, options, &cached);
    all_cached = all_cached && cached;
    result->log_z[label_index] = z.log_z;
    result->log_z_std_error[label_index] = z.std_error;
    if (log_stat) {
      // The context factors: energy and closed-form log Z (label_model.h).
      double context_energy = 0.0, context_log_z = 0.0;
      ContextTerms(options.model, label_index, context_features, &context_energy, &context_log_z);
      result->energy[label_index] += context_energy;
      result->log_z[label_index] += context_log_z;
      z.log_z += context_log_z;
    }
    log_score[label_index] = -result->energy[label_index] / params.temperature - z.log_z;
  }
  result->z_from_cache = all_cached;
  return log_score;
}

// The posteriors of the scores divided by `temperature` (the calibrated
// model's τ, label_model.h; 1 otherwise), the label and p_error, in *result.
void FinishPosterior(std::array<double, kNumLabels> log_score, double temperature,
                     LabelingResult* result) {
  for (double& score : log_score) score /= temperature;
  const double max_score = *std::max_element(log_score.begin(), log_score.end());
  if (!(max_score > -std::numeric_limits<double>::infinity()) || !std::isfinite(max_score)) {
    result->failure = "every label has zero likelihood (infinite energy or Z estimate)";
    return;
  }
  double total = 0.0;
  for (double score : log_score) total += std::exp(score - max_score);
  const double log_total = max_score + std::log(total);
  int best = 0;
  for (int label_index = 0; label_index < kNumLabels; ++label_index) {
    result->posterior[label_index] = std::exp(log_score[label_index] - log_total);
    if (log_score[label_index] > log_score[best]) best = label_index;
  }
  result->label = static_cast<WindowLabel>(best);
  result->p_error = 1.0 - result->posterior[best];
  result->ok = true;
}

}  // namespace

const char* ToString(DamagedEnergyForm form) {
  return form == DamagedEnergyForm::kTableTwo ? "table2" : "with_closed_terms";
}

double LabelingEnergy(WindowLabel label, const EnergyParams& params, DamagedEnergyForm form,
                      const EnergyTerms& terms, int n) {
  double energy = EnergyFromTerms(label, params, terms, n);
  if (label == WindowLabel::kDamaged && form == DamagedEnergyForm::kWithClosedTerms) {
    energy += (params.a_var * terms.variance_sum + params.a_smooth * terms.roughness_sum) / n;
  }
  return energy;
}

const char* ToString(RobustEnergy energy) {
  return energy == RobustEnergy::kLogStatistics ? "log_statistics" : "table2";
}

std::array<EnergyParams, kNumLabels> PaperEnergyParamsAll() {
  return {PaperEnergyParams(WindowLabel::kClosed), PaperEnergyParams(WindowLabel::kOpen),
          PaperEnergyParams(WindowLabel::kDamaged)};
}

bool LabelingOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (k_neighbours < 1) {
    return fail("labeling k_neighbours must be >= 1, is " + std::to_string(k_neighbours));
  }
  for (int label = 0; label < kNumLabels; ++label) {
    std::string why;
    if (!params[label].IsValid(&why)) {
      return fail(std::string("labeling params[") + ToString(static_cast<WindowLabel>(label)) +
                  "]: " + why);
    }
  }
  if (!(box_width > 0.0) || !std::isfinite(box_width)) {
    return fail("labeling box_width (Δ, kelvin) must be finite and > 0");
  }
  if (robust_estimator == ZEstimatorKind::kPaper) {
    return fail("labeling robust_estimator must be uniform, sobol or ais");
  }
  if (z_samples < 0) return fail("labeling z_samples must be >= 0 (0 = default)");
  if (z_samples > 0 && z_samples < 2 * kRobustReplicates) {
    return fail("labeling z_samples must be 0 or >= " + std::to_string(2 * kRobustReplicates));
  }
  if (paper_clusters < 1 || paper_clusters > 1024) {
    return fail("labeling paper_clusters must be in [1, 1024]");
  }
  if (threads < 1) return fail("labeling threads must be >= 1");
  if (variant == Variant::kRobust && robust_energy == RobustEnergy::kLogStatistics) {
    std::string why;
    if (!model.IsValid(&why)) return fail("labeling " + why);
  }
  return true;
}

LabelingResult LabelWindow(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<float>& temperature_c,
                           const LabelingOptions& options) {
  std::array<double, kNumContextFeatures> none;
  none.fill(std::numeric_limits<double>::quiet_NaN());
  return LabelWindow(points, temperature_c, none, options);
}

LabelingResult LabelWindow(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<float>& temperature_c,
                           const std::array<double, kNumContextFeatures>& context_features,
                           const LabelingOptions& options) {
  return LabelWindow(points, temperature_c, context_features, ContextFrame{}, options);
}

LabelingResult LabelWindow(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<float>& temperature_c,
                           const std::array<double, kNumContextFeatures>& context_features,
                           const ContextFrame& frame, const LabelingOptions& options) {
  LabelingResult result;
  result.failure = InputFailure(points, temperature_c, frame, options);
  if (!result.failure.empty()) return result;
  // Keep the points with a finite position and temperature; the
  // normalised-statistics model sees them in the room's frame (label_context.h).
  const bool log_stat = UsesLogStatistics(options);
  std::vector<Eigen::Vector3f> used_points;
  std::vector<double> t;
  FinitePoints(points, temperature_c, log_stat ? frame.sign / frame.scale_k : 1.0, &used_points,
               &t);
  const int n = static_cast<int>(t.size());
  result.points_used = n;
  if (n < options.k_neighbours + 1) {
    result.failure =
        "labeling needs at least k_neighbours + 1 = " + std::to_string(options.k_neighbours + 1) +
        " points with finite position and temperature, has " + std::to_string(n);
    result.no_evidence = true;
    return result;
  }
  try {
    const NeighbourGraph graph = BuildNeighbourGraph(used_points, options.k_neighbours);
    const EnergyTerms terms = ComputeEnergyTerms(graph, t.data());
    const LogStatFeatures features = ComputeLogStatFeatures(terms, n, options.model);
    std::array<double, kNumLabels> log_score{};
    if (log_stat && options.model.UsesForest()) {
      // The forest (label_forest.h) replaces the energies and their Z.
      const std::array<double, kNumLabels> energy = ForestEnergies(ForestProbabilities(
          options.model.forest,
          ForestInputs(context_features, features.log_variance, features.log_ratio)));
      for (int label_index = 0; label_index < kNumLabels; ++label_index) {
        result.energy[label_index] = energy[label_index];
        result.log_z[label_index] = 0.0;
        result.log_z_std_error[label_index] = 0.0;
        log_score[label_index] = -energy[label_index];
      }
      result.z_from_cache = true;  // no Z is needed, so none was estimated
    } else {
      log_score =
          EnergyScores(used_points, graph, terms, features, context_features, options, &result);
    }
    FinishPosterior(log_score, log_stat ? options.model.posterior_temperature : 1.0, &result);
  } catch (const std::exception& exception) {
    result.failure = std::string("labeling failed: ") + exception.what();
    result.ok = false;
  }
  return result;
}

}  // namespace thermo::core
