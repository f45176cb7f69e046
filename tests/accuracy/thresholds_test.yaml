# Accuracy thresholds of the `test` suite, checked by the ctest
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
suite: test
variants:
  robust:  # measured on suite test, role test
    walls.success_rate: {min: 0.9575, measured: 0.9875}
    walls.mean_offset_error_m: {max: 0.0075, measured: 0.0020}
    walls.mean_angle_error_deg: {max: 0.0094, measured: 0.0035}
    windows.precision: {min: 0.9257, measured: 0.9557}
    windows.recall: {min: 0.8917, measured: 0.9217}
    windows.f1: {min: 0.9084, measured: 0.9384}
    windows.mean_iou: {min: 0.8795, measured: 0.9096}
    labels.accuracy: {min: 0.7846, measured: 0.8147}
    labels.log_loss: {max: 0.5545, measured: 0.4396}
    mapping.median_abs_error_k: {max: 0.1277, measured: 0.0981}
  paper:  # measured on suite test, role test
    walls.success_rate: {min: 0.6825, measured: 0.7125}
    walls.mean_offset_error_m: {max: 0.1274, measured: 0.0979}
    walls.mean_angle_error_deg: {max: 0.1295, measured: 0.0996}
    windows.precision: {min: 0.0932, measured: 0.1232}
    windows.recall: {min: 0.2155, measured: 0.2456}
    windows.f1: {min: 0.1340, measured: 0.1641}
    windows.mean_iou: {min: 0.7014, measured: 0.7314}
    labels.accuracy: {min: 0.3178, measured: 0.3478}
    labels.log_loss: {max: 2.1574, measured: 1.7218}
    mapping.median_abs_error_k: {max: 0.1277, measured: 0.0981}
