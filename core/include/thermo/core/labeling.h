// Window labeling of the paper's Section IV: Boltzmann energies E_C, E_O, E_D
// (Eq. 5a–5c, docs/z-math.md), normalization constants Z on a box of width Δ,
// and the MAP decision with posteriors (Eq. 3, Table III).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"
#include "thermo/core/label_model.h"
#include "thermo/core/normalization.h"
#include "thermo/core/types.h"

namespace thermo::core {

// Default box width Δ (kelvin) of the robust variant's Z; see core/README.md
// ("Labeling") for why this value.
inline constexpr double kDefaultBoxWidthK = 4.0;

// Where Z comes from: the window's own neighbour graph (online), or a canonical
// window of the same n (points on a regular grid), computed once and reused
// for every window of that size as the paper does offline (§IV-C).
enum class ZMode { kOnline, kOffline };

// Form of the damaged energy.
// kTableTwo: E_D = a_rough·n/R (Eq. 5c; the damaged a_var, a_smooth are
// ignored). kWithClosedTerms: E_D = a_rough·n/R + a_var·S2/n + a_smooth·R/n,
// i.e. a broader closed-like law that does not punish roughness as hard;
// with a_var = a_smooth = 0 it equals kTableTwo. Why: with Eq. 5c alone no
// choice of α, T or Δ labels streaky damaged glazing (results/labeling/fit.md).
enum class DamagedEnergyForm { kTableTwo, kWithClosedTerms };
const char* ToString(DamagedEnergyForm form);  // "table2" | "with_closed_terms"

// E_L from the statistics (S2, R) of n points under the damaged form `form`
// (EnergyFromTerms for every other case); +inf where a positive weight divides by 0.
double LabelingEnergy(WindowLabel label, const EnergyParams& params, DamagedEnergyForm form,
                      const EnergyTerms& terms, int n);

// Energies of the robust variant: the normalised-statistics
// model of label_model.h (default; parameters fitted offline, passed in
// LabelingOptions::model), or
// the Table II forms of Eq. 5a–5c with LabelingOptions::params.
enum class RobustEnergy { kLogStatistics, kTableTwo };
const char* ToString(RobustEnergy energy);  // "log_statistics" | "table2"

// Table II parameters for all three labels, indexed by WindowLabel.
std::array<EnergyParams, kNumLabels> PaperEnergyParamsAll();

struct LabelingOptions {
  Variant variant = Variant::kRobust;
  int k_neighbours = 4;  // K of d(x_j, K)
  unsigned seed = 0;
  // --- Added by the labeling module (all have defaults). ---
  // Energy parameters per label (Table II); both variants use them.
  std::array<EnergyParams, kNumLabels> params = PaperEnergyParamsAll();
  // Robust variant: Z on the box [c − Δ/2, c + Δ/2]^n by this estimator.
  double box_width = kDefaultBoxWidthK;
  ZEstimatorKind robust_estimator = ZEstimatorKind::kSobol;
  // Samples (energy evaluations) per Z; 0 = variant default (paper 1000 as in
  // §V, robust 16384 = 16 Sobol' replicates of 1024).
  std::int64_t z_samples = 0;
  int paper_clusters = 8;  // paper variant: clusters of the Eq. 8 chain
  ZMode z_mode = ZMode::kOnline;
  ZCache* z_cache = nullptr;  // nullptr = DefaultZCache()
  int threads = 1;            // for the Z estimators; results do not depend on it
  // --- Added by the label fit (core/label_fit.h). ---
  DamagedEnergyForm damaged_energy = DamagedEnergyForm::kTableTwo;
  // --- Added for the robust model (label_model.h). The paper variant ignores
  // both; with kLogStatistics the robust variant ignores params,
  // damaged_energy and box_width (the model carries its own Δ). ---
  RobustEnergy robust_energy = RobustEnergy::kLogStatistics;
  // The model of the normalised-statistics energies. core/ holds no fitted
  // model: a default-constructed one gives every label the same parameters
  // (every window ties), so callers pass a fitted one, e.g.
  // scenarios::DefaultLabelModel() (models/label_model.json).
  LogStatModel model;
  bool IsValid(std::string* error) const;
};

struct LabelingResult {
  bool ok = false;
  std::string failure;
  WindowLabel label = WindowLabel::kClosed;
  std::array<double, kNumLabels> posterior{};
  std::array<double, kNumLabels> energy{};
  std::array<double, kNumLabels> log_z{};
  double p_error = 1.0;
  // --- Added by the labeling module. ---
  std::array<double, kNumLabels> log_z_std_error{};  // delta-method s.e. of log_z
  int points_used = 0;                               // finite points labelled
  bool z_from_cache = false;                         // every Z came from the cache
  // ok == false because the window had fewer than
  // k_neighbours + 1 finite points (no evidence), not because of bad options.
  bool no_evidence = false;
};

// Labels one window from its (subsampled) points and temperatures. Needs at
// least k_neighbours + 1 finite points; otherwise ok == false with a reason.
LabelingResult LabelWindow(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<float>& temperature_c, const LabelingOptions& options);

// The same with the window's context features (label_context.h; NaN entries
// are left out). With the robust log-statistics model and model.use_context,
// each finite feature adds its per-label Student-t energy to E_L and its
// closed-form log Z to log Z_L; a model with a forest (label_forest.h) takes
// E_L from the forest over the features and the two statistics, with no Z;
// otherwise the features are ignored.
LabelingResult LabelWindow(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<float>& temperature_c,
                           const std::array<double, kNumContextFeatures>& context_features,
                           const LabelingOptions& options);

// The same with the room's temperature frame (label_context.h): the
// normalised-statistics model sees the samples as frame.sign·t/frame.scale_k,
// the features' frame; the paper and Table II energies keep kelvins.
LabelingResult LabelWindow(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<float>& temperature_c,
                           const std::array<double, kNumContextFeatures>& context_features,
                           const ContextFrame& frame, const LabelingOptions& options);

}  // namespace thermo::core
