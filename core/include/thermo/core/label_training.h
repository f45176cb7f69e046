// Labelled training windows, the committed fitted labeling parameters and the
// held-out evaluation through LabelWindow: what the pipeline, `thermo fit` and
// the fits (thermo_core_fit, thermo/core/label_fit.h) share. No Ceres here.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "thermo/core/energy.h"
#include "thermo/core/label_model.h"
#include "thermo/core/labeling.h"

namespace thermo::core {

// One labelled window: its (subsampled) points, temperatures and true label.
struct LabelTrainingWindow {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> temperature_c;
  WindowLabel label = WindowLabel::kClosed;
  // Context features (label_context.h) of the window; NaN = unknown.
  std::array<double, kNumContextFeatures> context = NoContextFeatures();
  ContextFrame frame;  // the room's temperature frame (label_context.h)
};

// Fitted parameters: per-label energy weights (T_L = 1), the box width Δ and
// the damaged energy form they belong to.
struct FittedLabelParams {
  std::array<EnergyParams, kNumLabels> params = PaperEnergyParamsAll();
  double box_width = kDefaultBoxWidthK;
  DamagedEnergyForm damaged_energy = DamagedEnergyForm::kTableTwo;
};

// Table II with the damaged a_var = 0.05 and a_smooth = 0.5 (half the closed
// smoothness weight) and DamagedEnergyForm::kWithClosedTerms: the starting
// point for fitting the extended damaged energy.
FittedLabelParams ExtendedStartParams();

// The committed fit (extended damaged energy) of the training suite
// scenarios/suites/train.yaml, for LabelingOptions via WithFittedParams. On
// its 48-room evaluation draw (seed 7200) it labeled 0.72 of matched windows right (Table II robust
// 0.52, paper 0.27) with the detection code of that run; refit before relying
// on it with today's detection (results/labeling/fit.md).
FittedLabelParams CommittedFittedLabelParams();

// The committed fit of the paper's own energy forms (Eq. 5a–5c,
// DamagedEnergyForm::kTableTwo: only the α's and Δ fitted) on the same
// training suite; results/labeling/fit.md, configuration fitted_table2.
FittedLabelParams FittedTableTwoLabelParams();

// Held-out evaluation of a labeling configuration through LabelWindow.
struct LabelEvaluation {
  int windows = 0;
  int failed = 0;  // LabelWindow returned ok == false (not counted below)
  double accuracy = 0.0;
  double log_loss = 0.0;  // mean −log P(true label), posteriors clamped at 1e-300
  std::array<std::array<int, kNumLabels>, kNumLabels> confusion{};  // [true][predicted]
  double ece = 0.0;  // ExpectedCalibrationError (label_model.h), 10 bins
  // Per labelled window: its posterior and true label index (for calibration).
  std::vector<std::array<double, kNumLabels>> posteriors;
  std::vector<int> labels;
};
LabelEvaluation EvaluateLabeling(const std::vector<LabelTrainingWindow>& windows,
                                 const LabelingOptions& options);

// `options` with the fitted energy weights, box width and damaged form (variant kRobust).
LabelingOptions WithFittedParams(LabelingOptions options, const FittedLabelParams& fitted);

// `options` (variant kRobust) labelling with `model`.
LabelingOptions WithLogStatModel(LabelingOptions options, const LogStatModel& model);

}  // namespace thermo::core
