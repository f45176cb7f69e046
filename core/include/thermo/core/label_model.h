// The robust variant's window-label energies: Boltzmann energies over
// two normalised statistics of a window's temperatures instead of the raw
// kelvin-scaled terms of Eq. 5a–5c, with the parameters fitted offline by
// maximum likelihood (minimum cross-entropy of the MAP posteriors). core/ takes
// the model as a value; the fitted default is the versioned JSON file
// models/label_model.json (written by `thermo fit`, read and validated by
// thermo/scenarios/label_model_file.h, docs/file-formats.md).
//
// Statistics (from S2 = Σ(t_j − μ)² and R = Σ_j d(x_j, K) of energy.h):
//   a(t) = log(S2/n + v0)                       log variance (K²)
//   b(t) = log((R/n + r0) / sqrt(S2/n + v0))    log roughness ratio
// b is invariant to the room's temperature difference ΔT (both R and √S2 scale
// with it): ≈ log(2/√π) ≈ 0.12 for spatially white temperatures (a leaking,
// streaky pane), far below for a smooth field (an open or tilted sash: one
// cold gradient). a separates glazing at the sensor's noise floor (closed)
// from windows where outdoor air reaches the surface; it scales with ΔT² and
// its fitted width absorbs that spread. v0, r0 keep a constant window finite.
//
// Energy of label L (paper Eq. 4 with T_L = 1; α/T is all that is identifiable),
// a Student-t form with ν degrees of freedom in each statistic:
//   E_L(t) = ν/2 · [log(1 + z_a²/ν) + log(1 + z_b²/ν)],
//   z_a = (a(t) − m_L)/s_L, z_b = (b(t) − c_L)/w_L.
// Why not the Gaussian ½(z_a² + z_b²): on the box, Z_L is dominated by the
// uniform law's typical configuration (b ≈ log(2/√3)·…, far from every real
// window), so log Z_L ≈ −E_L(typical) and a quadratic energy turns that
// distance into score offsets of tens of nats: right labels, but held-out
// posteriors of 1e-30 for the few windows on the wrong side (synthetic
// log loss 4.4 at 0.97 accuracy). The t form grows logarithmically.
// p(t | L) = exp(−E_L(t)) / Z_L with Z_L on the box [c − Δ/2, c + Δ/2]^n exactly
// as for the Table II energies (docs/z-math.md): E_L is shift invariant and
// bounded below, so Z_L is finite on the box.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/label_context.h"
#include "thermo/core/label_forest.h"
#include "thermo/core/types.h"

namespace thermo::core {

// Per-label parameters of the normalised-statistics energy.
struct LogStatParams {
  double var_mean = 0.0;     // m_L, centre of log variance (log K²)
  double var_width = 1.0;    // s_L > 0
  double ratio_mean = 0.0;   // c_L, centre of the log roughness ratio
  double ratio_width = 1.0;  // w_L > 0
};

// Per-label parameters of one context feature (label_context.h): a
// normalised Student-t law with ν = tail_dof, centre `mean`, scale `width`.
// Its energy E = ν/2·log(1 + z²/ν), z = (f − mean)/width, has the closed-form
// normalization Z = width·√(νπ)·Γ((ν−1)/2)/Γ(ν/2) over f ∈ ℝ (ν > 1), so the feature
// enters the label's Boltzmann law as a proper factor exp(−E)/Z and a
// feature the labeler cannot compute is marginalised by leaving it out.
struct ContextParams {
  double mean = 0.0;
  double width = 1.0;  // > 0
};

// A complete robust labeling model: per-label parameters, the box width Δ of
// Z, the floors v0, r0, and where the numbers come from.
struct LogStatModel {
  std::array<LogStatParams, kNumLabels> labels{};
  double box_width = 4.0;           // Δ (kelvin)
  double variance_floor_k2 = 1e-4;  // v0 (0.01 K standard deviation)
  double roughness_floor_k = 1e-2;  // r0
  double tail_dof = 2.0;            // ν of the Student-t energy
  std::string provenance;           // how the parameters were obtained
  // The context features of label_context.h. With use_context false (the
  // default, and for a window without context) the energy is the two-statistic
  // one above.
  bool use_context = false;
  std::array<std::array<ContextParams, kNumContextFeatures>, kNumLabels> context{};
  // Which context features the model uses (bit k = ContextFeature k).
  unsigned context_mask = (1u << kNumContextFeatures) - 1u;
  // The open label as two sub-states (a tilted sash and an open casement put
  // their cold in opposite places). With open_mixture the open
  // label's context law is the mixture (1 − π)·Π_k p_k(f | context[open]) +
  // π·Π_k p_k(f | open_second), each component a product of the normalised
  // Student-t factors above (its own closed-form Z), π = open_second_weight;
  // the label posterior sums both components (log-sum-exp). The box Z of the
  // sample statistics is the open label's one, as without the mixture.
  bool open_mixture = false;
  std::array<ContextParams, kNumContextFeatures> open_second{};
  double open_second_weight = 0.5;  // π in (0, 1)
  // Temperature scaling τ > 0 of the posteriors: p(L | t) ∝ exp(score_L / τ),
  // fitted after the model by minimum log loss on out-of-fold predictions
  // (FitPosteriorTemperature), so that the max posterior is calibrated; the
  // MAP label does not depend on it.
  double posterior_temperature = 1.0;
  // The label forest (label_forest.h). When it is not empty it replaces the
  // energies above: E_L = ForestEnergies of the window's ForestInputs (its
  // context features and the two statistics a, b with this model's floors),
  // no Z is estimated, and p(L | t) ∝ exp(−E_L / τ).
  LabelForest forest;
  bool UsesForest() const { return !forest.empty(); }
  bool UsesContext(int feature) const { return use_context && ((context_mask >> feature) & 1u); }
  // Returns false and fills *error when a width, Δ, a floor or ν is not finite and > 0
  // (ν > 1 with use_context), or with open_mixture when π is not in (0, 1), or τ
  // is not finite and > 0, or the forest is not valid (LabelForest::IsValid).
  bool IsValid(std::string* error) const;
};

// The two statistics of a window.
struct LogStatFeatures {
  double log_variance = 0.0;
  double log_ratio = 0.0;
};

// a(t), b(t) from S2 and R of n points (n >= 1) with the model's floors.
LogStatFeatures ComputeLogStatFeatures(const EnergyTerms& terms, int n, const LogStatModel& model);

// E_L of the features (T_L = 1) with ν = nu > 0.
double LogStatEnergy(const LogStatParams& params, const LogStatFeatures& features, double nu);

// E_L of one context feature value f (Student-t with ν = nu), without the
// normalization; and log Z of that factor (log width + log √(νπ)Γ((ν−1)/2)/Γ(ν/2)).
double ContextEnergy(const ContextParams& params, double f, double nu);
double ContextLogZ(const ContextParams& params, double nu);

// Σ over the finite features of `features` of ContextEnergy and ContextLogZ
// for `label` (both 0 when !model.use_context). For the open label of a model
// with open_mixture the two components do not separate into an energy and a
// log Z: *energy is then −log of the mixture density (each component already
// normalised) and *log_z is 0; the sum energy + log_z is what enters the
// label's score in every case.
void ContextTerms(const LogStatModel& model, int label,
                  const std::array<double, kNumContextFeatures>& features, double* energy,
                  double* log_z);

// FNV-1a hash of every number of the model: keeps cached Z of different
// models apart.
std::uint64_t HashLogStatModel(const LogStatModel& model);

// Calibration. `posteriors` are a model's per-window posteriors at τ = 1,
// `labels` the true label indices.
// The posterior at temperature τ: softmax(log p / τ).
std::array<double, kNumLabels> TemperedPosterior(const std::array<double, kNumLabels>& posterior,
                                                 double temperature);
// Mean −log p_τ(true label) (posteriors clamped at 1e-300).
double MeanLogLoss(const std::vector<std::array<double, kNumLabels>>& posteriors,
                   const std::vector<int>& labels, double temperature);
// The τ in [0.05, 20] of minimum MeanLogLoss (1 for empty or mismatched input).
double FitPosteriorTemperature(const std::vector<std::array<double, kNumLabels>>& posteriors,
                               const std::vector<int>& labels);
// Expected calibration error over `bins` equal-width bins of the max
// posterior: Σ_b (n_b/N)·|acc_b − conf_b| (0 for empty input).
double ExpectedCalibrationError(const std::vector<std::array<double, kNumLabels>>& posteriors,
                                const std::vector<int>& labels, int bins = 10);

}  // namespace thermo::core
