// The committed fitted parameters, held-out evaluation through LabelWindow and
// the labeling options of a fit (label_training.h).
#include "thermo/core/label_training.h"

#include <algorithm>
#include <cmath>

namespace thermo::core {
namespace {

constexpr int kC = static_cast<int>(WindowLabel::kClosed);
constexpr int kO = static_cast<int>(WindowLabel::kOpen);
constexpr int kD = static_cast<int>(WindowLabel::kDamaged);

}  // namespace

FittedLabelParams ExtendedStartParams() {
  FittedLabelParams start;
  start.params[kD].a_var = 0.05;
  start.params[kD].a_smooth = 0.5;
  start.damaged_energy = DamagedEnergyForm::kWithClosedTerms;
  return start;
}

FittedLabelParams CommittedFittedLabelParams() {
  // From `thermo fit` of scenarios/suites/train.yaml against a 48-room
  // evaluation draw of seed 7200 (48 + 48 generated rooms, 75 matched training windows, fit_samples
  // 2048, seed 0, DamagedEnergyForm::kWithClosedTerms); results/labeling/fit.md.
  FittedLabelParams fitted;
  fitted.params[kC] = EnergyParams{0.5870141874988228, 0.5518031144428296, 0.0, 1.0};
  fitted.params[kO] = EnergyParams{0.3534273631063359, 3.298152370375487, 0.0, 1.0};
  fitted.params[kD] = EnergyParams{0.6772079018428233, 0.2878398598212629, 0.3956947487466873, 1.0};
  fitted.box_width = 19.66603544455712;
  fitted.damaged_energy = DamagedEnergyForm::kWithClosedTerms;
  return fitted;
}

FittedLabelParams FittedTableTwoLabelParams() {
  // From the same `thermo fit` run (DamagedEnergyForm::kTableTwo, 56 iterations,
  // train log loss 1.141 -> 0.976); results/labeling/fit.json, fitted_table2.
  FittedLabelParams fitted;
  fitted.params[kC] = EnergyParams{0.27413450043184706, 0.17667787669222976, 0.0, 1.0};
  fitted.params[kO] = EnergyParams{0.3873289369895904, 0.07816746348564026, 0.0, 1.0};
  fitted.params[kD] = EnergyParams{0.0, 0.0, 0.04932204927947777, 1.0};
  fitted.box_width = 4.798350114302409;
  fitted.damaged_energy = DamagedEnergyForm::kTableTwo;
  return fitted;
}

LabelEvaluation EvaluateLabeling(const std::vector<LabelTrainingWindow>& windows,
                                 const LabelingOptions& options) {
  LabelEvaluation evaluation;
  evaluation.windows = static_cast<int>(windows.size());
  int counted = 0;
  int correct = 0;
  double loss = 0.0;
  for (const LabelTrainingWindow& window : windows) {
    const LabelingResult result =
        LabelWindow(window.points, window.temperature_c, window.context, window.frame, options);
    if (!result.ok) {
      ++evaluation.failed;
      continue;
    }
    const int truth = static_cast<int>(window.label);
    ++evaluation.confusion[truth][static_cast<int>(result.label)];
    evaluation.posteriors.push_back(result.posterior);
    evaluation.labels.push_back(truth);
    ++counted;
    if (result.label == window.label) ++correct;
    loss -= std::log(std::max(result.posterior[truth], 1e-300));
  }
  if (counted > 0) {
    evaluation.accuracy = static_cast<double>(correct) / counted;
    evaluation.log_loss = loss / counted;
    evaluation.ece = ExpectedCalibrationError(evaluation.posteriors, evaluation.labels);
  }
  return evaluation;
}

LabelingOptions WithFittedParams(LabelingOptions options, const FittedLabelParams& fitted) {
  options.variant = Variant::kRobust;
  options.params = fitted.params;
  options.box_width = fitted.box_width;
  options.damaged_energy = fitted.damaged_energy;
  options.robust_energy = RobustEnergy::kTableTwo;
  return options;
}

LabelingOptions WithLogStatModel(LabelingOptions options, const LogStatModel& model) {
  options.variant = Variant::kRobust;
  options.robust_energy = RobustEnergy::kLogStatistics;
  options.model = model;
  return options;
}

}  // namespace thermo::core
