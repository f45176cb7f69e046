# Accuracy thresholds of the `regression` suite, checked by the ctest
# `accuracy_regression` (label accuracy) through `thermo check`.
# Each bound is a measured value minus a margin, never loosened silently:
#   min (rates, accuracies): measured - max(0.03, 1 / n), n the count the rate is over
#     (rooms; detected, true or matched windows), so that 1 flip(s) in a small count do not fail
#   max (errors, log loss):  measured * (1 + 0.25) + 0.005
# `measured` is the value the bound came from. Regenerate from fresh summaries with
#   thermo thresholds OUT/robust/summary.json OUT/paper/summary.json \
#     --margin 0.03 --items 1 --error-margin 0.25 --out tests/accuracy/thresholds.yaml --force
# (or `tools/regenerate_results.sh --thresholds` from its fresh reference run).
# Values: reference runs of the regression suite (role dev), both variants,
# 2026-12-13 22:51–23:02 UTC.
schema: thermo-thresholds/1
suite: regression
variants:
  robust:  # measured on suite regression, role dev
    walls.success_rate: {min: 0.9700, measured: 1.0000}
    walls.mean_offset_error_m: {max: 0.0073, measured: 0.0018}
    walls.mean_angle_error_deg: {max: 0.0087, measured: 0.0029}
    windows.precision: {min: 0.9661, measured: 0.9961}
    windows.recall: {min: 0.9361, measured: 0.9662}
    windows.f1: {min: 0.9509, measured: 0.9809}
    windows.mean_iou: {min: 0.8923, measured: 0.9224}
    labels.accuracy: {min: 0.9233, measured: 0.9533}
    labels.log_loss: {max: 0.2028, measured: 0.1582}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1158}
  paper:  # measured on suite regression, role dev
    walls.success_rate: {min: 0.1773, measured: 0.2073}
    walls.mean_offset_error_m: {max: 2.9854, measured: 2.3843}
    walls.mean_angle_error_deg: {max: 12.7933, measured: 10.2306}
    # windows.precision: no bound (measured 0.0185 is within the margin of 0: any value would pass)
    windows.recall: {min: 0.0038, measured: 0.0338}
    # windows.f1: no bound (measured 0.0239 is within the margin of 0: any value would pass)
    windows.mean_iou: {min: 0.6898, measured: 0.7199}
    labels.accuracy: {min: 0.4444, measured: 0.5556}
    labels.log_loss: {max: 1.5095, measured: 1.2036}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1158}
