# Accuracy thresholds of the `regression` suite, checked by the ctest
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
suite: regression
variants:
  robust:  # measured on suite regression, role dev
    walls.success_rate: {min: 0.9700, measured: 1.0000}
    walls.mean_offset_error_m: {max: 0.0073, measured: 0.0018}
    walls.mean_angle_error_deg: {max: 0.0087, measured: 0.0029}
    windows.precision: {min: 0.9240, measured: 0.9540}
    windows.recall: {min: 0.9060, measured: 0.9361}
    windows.f1: {min: 0.9149, measured: 0.9450}
    windows.mean_iou: {min: 0.8936, measured: 0.9237}
    labels.accuracy: {min: 0.8093, measured: 0.8394}
    labels.log_loss: {max: 0.5478, measured: 0.4342}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1158}
  paper:  # measured on suite regression, role dev
    walls.success_rate: {min: 0.5675, measured: 0.5976}
    walls.mean_offset_error_m: {max: 0.1428, measured: 0.1102}
    walls.mean_angle_error_deg: {max: 0.3510, measured: 0.2768}
    windows.precision: {min: 0.0928, measured: 0.1228}
    windows.recall: {min: 0.2068, measured: 0.2368}
    windows.f1: {min: 0.1317, measured: 0.1617}
    windows.mean_iou: {min: 0.7311, measured: 0.7612}
    labels.accuracy: {min: 0.5414, measured: 0.5714}
    labels.log_loss: {max: 1.7947, measured: 1.4317}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1158}
