# Accuracy thresholds of the `shifted_flow` suite, checked by the ctest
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
suite: shifted_flow
variants:
  robust:  # measured on suite shifted_flow, role shifted
    walls.success_rate: {min: 0.9700, measured: 1.0000}
    walls.mean_offset_error_m: {max: 0.0073, measured: 0.0018}
    walls.mean_angle_error_deg: {max: 0.0106, measured: 0.0045}
    windows.precision: {min: 0.9607, measured: 0.9907}
    windows.recall: {min: 0.9296, measured: 0.9596}
    windows.f1: {min: 0.9449, measured: 0.9749}
    windows.mean_iou: {min: 0.8831, measured: 0.9131}
    labels.accuracy: {min: 0.5681, measured: 0.5981}
    labels.log_loss: {max: 1.0893, measured: 0.8674}
    mapping.median_abs_error_k: {max: 0.1159, measured: 0.0887}
