# Accuracy thresholds of the `shifted_wide` suite, checked by the ctest
# accuracy tests (tests/accuracy/CMakeLists.txt) through `thermo check`.
# Each bound is a measured value minus a margin, never loosened silently:
#   min (rates, accuracies): measured - min(max(0.03, 1 / n), measured / 2), n the count the rate is over
#     (rooms; detected, true or matched windows), so that 1 flip(s) in a small count do not fail
#   max (errors, log loss):  measured * (1 + 0.25) + 0.005
# `measured` is the value the bound came from. Regenerate from fresh summaries with
#   thermo thresholds OUT/<variant>/summary.json ... \
#     --margin 0.03 --items 1 --error-margin 0.25 --out tests/accuracy/<this file> --force
# (or `tools/regenerate_results.sh --thresholds` from its fresh reference run).
schema: thermo-thresholds/1
suite: shifted_wide
variants:
  robust:  # measured on suite shifted_wide, role shifted
    walls.success_rate: {min: 0.8866, measured: 0.9167}
    walls.mean_offset_error_m: {max: 0.0143, measured: 0.0074}
    walls.mean_angle_error_deg: {max: 0.0141, measured: 0.0072}
    windows.precision: {min: 0.8693, measured: 0.8994}
    windows.recall: {min: 0.8340, measured: 0.8640}
    windows.f1: {min: 0.8513, measured: 0.8814}
    windows.mean_iou: {min: 0.8691, measured: 0.8991}
    labels.accuracy: {min: 0.6867, measured: 0.7168}
    labels.log_loss: {max: 0.8580, measured: 0.6824}
    mapping.median_abs_error_k: {max: 0.1708, measured: 0.1326}
