# Accuracy thresholds of the `regression` suite, checked by the ctest
# `accuracy_regression` (label accuracy) through `thermo check`.
# Each bound is a measured value minus a margin, never loosened silently:
#   min (rates, accuracies): measured - max(0.03, 1 / n), n the count the rate is over
#     (rooms; detected, true or matched windows), so that 1 flip(s) in a small count do not fail
#   max (errors, log loss):  measured * (1 + 0.25) + 0.005
# `measured` is the value the bound came from. Regenerate from fresh summaries with
#   thermo thresholds OUT/robust/summary.json OUT/paper/summary.json \
#     --margin 0.03 --items 1 --error-margin 0.25 --out tests/accuracy/thresholds.yaml
# (or `tools/regenerate_results.sh --thresholds` from its fresh reference run).
# Values: session 2 final runs (2026-12-13 ~11:15 UTC, out/final-{robust,paper}), both variants.
schema: thermo-thresholds/1
suite: regression
variants:
  robust:
    walls.success_rate: {min: 0.9456, measured: 0.9756}
    walls.mean_offset_error_m: {max: 0.0074, measured: 0.0019}
    walls.mean_angle_error_deg: {max: 0.0087, measured: 0.0029}
    windows.precision: {min: 0.8839, measured: 0.9139}
    windows.recall: {min: 0.8020, measured: 0.8321}
    windows.f1: {min: 0.8410, measured: 0.8711}
    windows.mean_iou: {min: 0.9002, measured: 0.9302}
    labels.accuracy: {min: 0.6202, measured: 0.6502}
    labels.log_loss: {max: 0.9727, measured: 0.7741}
    mapping.median_abs_error_k: {max: 0.1478, measured: 0.1142}
  paper:
    walls.success_rate: {min: 0.1529, measured: 0.1829}
    walls.mean_offset_error_m: {max: 3.0529, measured: 2.4383}
    walls.mean_angle_error_deg: {max: 12.8055, measured: 10.2404}
    windows.precision: {min: 0.0000, measured: 0.0225}
    windows.recall: {min: 0.0110, measured: 0.0410}
    windows.f1: {min: 0.0000, measured: 0.0291}
    windows.mean_iou: {min: 0.6955, measured: 0.7255}
    labels.accuracy: {min: 0.6363, measured: 0.7273}
    labels.log_loss: {max: 0.7250, measured: 0.5760}
    mapping.median_abs_error_k: {max: 0.1478, measured: 0.1142}
