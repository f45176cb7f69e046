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
# Values: session 3 final runs (2026-12-13 ~14:25 UTC, out/s3/{robust,paper}), both variants.
# Loosened against session 2 (said in the session-3 note): robust mapping.median_abs_error_k
# (0.1478 → 0.1499; the 24-view calibration and cross-station line-of-sight check moved the
# median 0.114 → 0.116 K) and the paper baseline (shared pipeline changes).
schema: thermo-thresholds/1
suite: regression
variants:
  robust:
    walls.success_rate: {min: 0.9456, measured: 0.9756}
    walls.mean_offset_error_m: {max: 0.0074, measured: 0.0019}
    walls.mean_angle_error_deg: {max: 0.0086, measured: 0.0029}
    windows.precision: {min: 0.9121, measured: 0.9421}
    windows.recall: {min: 0.8207, measured: 0.8507}
    windows.f1: {min: 0.8641, measured: 0.8941}
    windows.mean_iou: {min: 0.9000, measured: 0.9301}
    labels.accuracy: {min: 0.8515, measured: 0.8816}
    labels.log_loss: {max: 0.3944, measured: 0.3115}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1159}
  paper:
    walls.success_rate: {min: 0.1529, measured: 0.1829}
    walls.mean_offset_error_m: {max: 3.0965, measured: 2.4731}
    walls.mean_angle_error_deg: {max: 12.7937, measured: 10.2309}
    windows.precision: {min: 0.0000, measured: 0.0184}
    windows.recall: {min: 0.0035, measured: 0.0336}
    windows.f1: {min: 0.0000, measured: 0.0237}
    windows.mean_iou: {min: 0.6962, measured: 0.7262}
    labels.accuracy: {min: 0.6666, measured: 0.7778}
    labels.log_loss: {max: 0.7999, measured: 0.6359}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1159}
