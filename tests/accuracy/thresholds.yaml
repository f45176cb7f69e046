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
    labels.accuracy: {min: 0.8655, measured: 0.8956}
    labels.log_loss: {max: 0.4324, measured: 0.3419}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1158}
  paper:  # measured on suite regression, role dev
    walls.success_rate: {min: 0.7992, measured: 0.8293}
    walls.mean_offset_error_m: {max: 0.1280, measured: 0.0984}
    walls.mean_angle_error_deg: {max: 0.1005, measured: 0.0764}
    windows.precision: {min: 0.1024, measured: 0.1325}
    windows.recall: {min: 0.2707, measured: 0.3008}
    windows.f1: {min: 0.1539, measured: 0.1839}
    windows.mean_iou: {min: 0.7020, measured: 0.7321}
    labels.accuracy: {min: 0.5325, measured: 0.5625}
    labels.log_loss: {max: 1.6317, measured: 1.3013}
    mapping.median_abs_error_k: {max: 0.1499, measured: 0.1158}
