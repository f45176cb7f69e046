// Fitting the labeling's free parameters: the energy weights
// α of Eq. 5a–5c per label and the box width Δ of the robust Z, by minimizing
// the cross-entropy (mean log loss) of the MAP posteriors of Eq. 2–4 over
// labelled training windows with Ceres (L-BFGS, analytic gradient).
//
// log Z_L is recomputed for every parameter vector exactly for the window's
// structure: all energies depend on t only through S2 and R (energy.h), and on
// the box t = Δ·u, u ∈ [0,1]^n, S2 = Δ²·S2(u) and R = Δ·R(u). So the statistics
// (S2(u_m), R(u_m)) of M randomized Sobol' points are computed once per window
// (its own neighbour graph, as ZMode::kOnline) and
//   log Z_L(α, Δ) = n·log Δ + log (1/M) Σ_m exp(−E_L(Δ·u_m)/T_L)
// is a cheap, smooth function of (α, Δ) with common random numbers. The n·log Δ
// term is the same for every label and cancels from the posteriors.
//
// T_L is not identifiable: E_L/T_L is linear in α_L/T_L, so the fit keeps
// T_L = 1 and reports α_L/T_L. Evaluation goes through LabelWindow (the real
// estimator), which is the final check of the fitting approximation.
#pragma once
//
// The fits live in thermo_core_fit (core/fit/), the only part of core that
// links Ceres; the windows and fitted parameters they share with the pipeline
// are in thermo/core/label_training.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/label_model.h"
#include "thermo/core/label_training.h"
#include "thermo/core/labeling.h"
#include "thermo/core/pipeline.h"

namespace thermo::core {

struct LabelFitOptions {
  int k_neighbours = 4;
  // Energy form of the damaged label (labeling.h); kWithClosedTerms also fits
  // the damaged a_var and a_smooth (the initial values must then be > 0).
  DamagedEnergyForm damaged_energy = DamagedEnergyForm::kTableTwo;
  // Sobol' points per window for log Z during fitting (one scrambling).
  int fit_samples = 2048;
  std::uint64_t seed = 0;
  // Starting point (its weights must be > 0: the fit works on log α).
  FittedLabelParams initial{};
  bool fit_box_width = true;
  int max_iterations = 200;
  // Gaussian prior on the log-parameters around `initial`, added to the mean
  // log loss as prior_weight/2·‖x − x0‖²: keeps separable data from driving
  // the weights to infinity. 0 disables it.
  double prior_weight = 1e-3;
  int threads = 1;  // results do not depend on it
  bool IsValid(std::string* error) const;
};

struct LabelFitResult {
  bool ok = false;
  std::string failure;
  FittedLabelParams fitted;
  double initial_log_loss = 0.0;  // mean cross-entropy at `initial` (fit approximation)
  double final_log_loss = 0.0;    // the same at the optimum (without the prior term)
  int iterations = 0;
  int windows_used = 0;
  int windows_skipped = 0;    // < K+1 finite points, or S2 = 0 / R = 0 (infinite energy)
  std::string solver_report;  // Ceres' brief report
};

// The training objective with its precomputed per-window statistics; exposed
// so tests can check value and gradient against finite differences.
// Parameter vector x (8): log α of closed a_var, closed a_smooth, open a_var,
// open a_smooth, damaged a_rough, damaged a_var, damaged a_smooth (the last two
// used by DamagedEnergyForm::kWithClosedTerms only), then log Δ.
class LabelFitObjective {
 public:
  static constexpr int kNumParams = 8;
  static constexpr int kLogBoxWidth = 7;
  // Precomputes graphs and Sobol' statistics; windows that cannot be used are
  // counted in skipped(). Throws std::invalid_argument on invalid options.
  LabelFitObjective(const std::vector<LabelTrainingWindow>& windows,
                    const LabelFitOptions& options);
  int used() const { return static_cast<int>(windows_.size()); }
  int skipped() const { return skipped_; }
  // Mean log loss at x; fills gradient[0..kNumParams) when non-null.
  double Evaluate(const double* x, double* gradient) const;
  // log posteriors (fit approximation) of used window i at x.
  std::array<double, kNumLabels> LogPosterior(int i, const double* x) const;

  static std::array<double, kNumParams> ToVector(const FittedLabelParams& params);
  static FittedLabelParams FromVector(const double* x, DamagedEnergyForm form);

 private:
  struct Window {
    int n = 0;
    int label = 0;
    double variance_sum = 0.0;               // S2 of the window
    double roughness_sum = 0.0;              // R of the window
    std::vector<double> unit_variance_sum;   // S2(u_m) per Sobol' point
    std::vector<double> unit_roughness_sum;  // R(u_m)
  };
  double WindowLoss(const Window& window, const double* x, double* gradient,
                    std::array<double, kNumLabels>* log_posterior) const;
  std::vector<Window> windows_;
  bool damaged_closed_terms_ = false;
  int skipped_ = 0;
  int threads_ = 1;
};

// Fits α's and (optionally) Δ. Never throws: invalid options or no usable
// window give ok == false with a reason.
LabelFitResult FitLabelParams(const std::vector<LabelTrainingWindow>& windows,
                              const LabelFitOptions& options);

// ---------------------------------------------------------------------------
// Fitting the normalised-statistics model of label_model.h (the robust
// variant's default): per label the centres and widths of the log variance and
// the log roughness ratio, and Δ, by minimum mean cross-entropy of the MAP
// posteriors with Ceres L-BFGS and an analytic gradient. As above, log Z_L is
// recomputed for every parameter vector from per-window Sobol' statistics on
// the unit box (S2(Δu) = Δ²·S2(u), R(Δu) = Δ·R(u)), common random numbers.

struct LogStatFitOptions {
  int k_neighbours = 4;
  int fit_samples = 1024;  // Sobol' points per window for log Z while fitting
  std::uint64_t seed = 0;
  // Start: the per-label mean and standard deviation of the training windows'
  // statistics (moment_start), else `initial`. Floors are taken from `initial`.
  bool moment_start = true;
  LogStatModel initial{};
  bool fit_box_width = true;
  int max_iterations = 300;
  // Gaussian prior on the parameter vector around the (moment) start: keeps
  // nearly separable classes from shrinking the widths until held-out
  // posteriors are 0 or 1.
  double prior_weight = 0.02;
  int threads = 1;  // results do not depend on it
  // Fit the context factors too (label_model.h ContextParams) of the features
  // in initial.context_mask; the fitted model then has use_context = true.
  // Needs ν = initial.tail_dof > 1.
  bool fit_context = false;
  // Fit the open label's context law as a two-component mixture
  // (label_model.h open_mixture). Needs fit_context. The moment start splits
  // the open training windows by the sign of their vertical_tilt feature (a
  // tilted sash is colder at the top, a casement at the bottom), π = the share
  // with negative tilt.
  bool fit_open_mixture = false;
  bool IsValid(std::string* error) const;
};

struct LogStatFitResult {
  bool ok = false;
  std::string failure;
  LogStatModel model;
  LogStatModel start;             // the starting point actually used
  double initial_log_loss = 0.0;  // mean cross-entropy at the start (fit approximation)
  double final_log_loss = 0.0;    // at the optimum, without the prior term
  int iterations = 0;
  int windows_used = 0;
  int windows_skipped = 0;  // fewer than K+1 finite points
  std::string solver_report;
};

// Per-label moments of the windows' statistics (widths at least 0.05), Δ and
// floors from `base`: the moment-matched start of the fit.
LogStatModel MomentStartModel(const std::vector<LabelTrainingWindow>& windows, int k_neighbours,
                              const LogStatModel& base);

// The objective; exposed so tests can check value and gradient against finite
// differences. x: per label (closed, open, damaged) m, log s, c, log w, then
// log Δ (13); then per label and context feature (label_context.h) its mean
// and log width (index ContextIndex); then the open label's second component
// per feature (SecondIndex) and logit π (kLogitSecondWeight). The context
// entries are used only with LogStatFitOptions::fit_context, the second
// component only with fit_open_mixture.
class LogStatFitObjective {
 public:
  static constexpr int kNumStatParams = 13;
  static constexpr int kNumContextParams = 2 * kNumLabels * kNumContextFeatures;
  static constexpr int kNumParams =
      kNumStatParams + kNumContextParams + 2 * kNumContextFeatures + 1;
  static constexpr int kLogBoxWidth = 12;
  static constexpr int kLogitSecondWeight = kNumParams - 1;
  static constexpr int ContextIndex(int label, int feature) {
    return kNumStatParams + 2 * (label * kNumContextFeatures + feature);
  }
  static constexpr int SecondIndex(int feature) {
    return kNumStatParams + kNumContextParams + 2 * feature;
  }
  // Throws std::invalid_argument on invalid options.
  LogStatFitObjective(const std::vector<LabelTrainingWindow>& windows,
                      const LogStatFitOptions& options);
  int used() const { return static_cast<int>(windows_.size()); }
  int skipped() const { return skipped_; }
  double Evaluate(const double* x, double* gradient) const;
  std::array<double, kNumLabels> LogPosterior(int i, const double* x) const;
  static std::array<double, kNumParams> ToVector(const LogStatModel& model);
  // The model of x with the floors, ν (and provenance) of `base`.
  static LogStatModel FromVector(const double* x, const LogStatModel& base);

 private:
  struct Window {
    int n = 0;
    int label = 0;
    double variance = 0.0;                              // S2/n of the window
    double roughness = 0.0;                             // R/n
    std::vector<double> unit_variance;                  // S2(u_m)/n
    std::vector<double> unit_roughness;                 // R(u_m)/n
    std::array<double, kNumContextFeatures> context{};  // NaN = unknown
  };
  double WindowLoss(const Window& window, const double* x, double* gradient,
                    std::array<double, kNumLabels>* log_posterior) const;
  std::vector<Window> windows_;
  double variance_floor_ = 1e-4;
  double roughness_floor_ = 1e-2;
  double nu_ = 2.0;
  bool use_context_ = false;
  bool open_mixture_ = false;
  unsigned context_mask_ = ~0u;
  int skipped_ = 0;
  int threads_ = 1;
};

// Fits the model; never throws (ok == false with a reason instead).
LogStatFitResult FitLogStatModel(const std::vector<LabelTrainingWindow>& windows,
                                 const LogStatFitOptions& options);

// ---------------------------------------------------------------------------
// The label forest (label_forest.h): a random forest of classification trees
// (CART, Gini impurity) grown on bootstrap draws of the training windows.
//
// Each tree draws N windows with replacement (N = windows used) and is grown
// to purity or until a child would hold fewer than min_leaf distinct windows
// (the impurities weigh each window by its draws); every node
// tries `features_per_split` inputs drawn without replacement (0: round(√F),
// F = kForestInputs) and takes the split of largest weighted Gini decrease,
// at the midpoint between neighbouring distinct values (the smallest finite
// value when the split separates the NaN inputs, which sort below every
// number, from the rest). A leaf holds its draws' label frequencies. Tree t
// uses its own generator MixSeed(seed, t), so the forest does not depend on
// the thread count. The posterior temperature τ minimises the log loss of the
// out-of-bag posteriors (each window labelled by the trees that did not draw
// it; FitPosteriorTemperature), so the forest's probabilities are calibrated
// on windows it was not grown on.
struct LabelForestFitOptions {
  int trees = 100;
  int min_leaf = 3;
  int features_per_split = 0;  // 0: round(√kForestInputs)
  int k_neighbours = 4;        // the neighbour graph of the statistics a, b
  std::uint64_t seed = 0;
  int threads = 1;      // results do not depend on it
  LogStatModel base{};  // floors v0, r0 of a, b; copied into the result's model
  bool IsValid(std::string* error) const;
};

struct LabelForestFitResult {
  bool ok = false;
  std::string failure;
  LogStatModel model;  // base with the forest and τ
  int windows_used = 0;
  int windows_skipped = 0;     // fewer than k_neighbours + 1 finite points
  int out_of_bag_windows = 0;  // windows some tree did not draw
  double out_of_bag_accuracy = 0.0;
  double out_of_bag_log_loss_before = 0.0;  // at τ = 1
  double out_of_bag_log_loss_after = 0.0;   // at the fitted τ
  double out_of_bag_ece_before = 0.0, out_of_bag_ece_after = 0.0;
  int nodes = 0;  // over every tree
};

// The forest inputs (label_forest.h ForestInputs) of each window, computed as
// the labeling computes them (the room's frame, the K-neighbour graph of the
// finite points, the floors of `base`); *usable[i] is false for a window with
// fewer than k_neighbours + 1 finite points.
std::vector<std::array<double, kForestInputs>> WindowForestInputs(
    const std::vector<LabelTrainingWindow>& windows, int k_neighbours, const LogStatModel& base,
    int threads, std::vector<bool>* usable);

// Grows the forest; never throws (ok == false with a reason instead).
LabelForestFitResult FitLabelForest(const std::vector<LabelTrainingWindow>& windows,
                                    const LabelForestFitOptions& options);

}  // namespace thermo::core
