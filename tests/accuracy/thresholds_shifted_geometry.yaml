# Accuracy thresholds of the `shifted_geometry` suite, checked by the ctest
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
suite: shifted_geometry
variants:
  robust:  # measured on suite shifted_geometry, role shifted
    walls.success_rate: {min: 0.9366, measured: 0.9667}
    walls.mean_offset_error_m: {max: 0.0095, measured: 0.0036}
    walls.mean_angle_error_deg: {max: 0.0127, measured: 0.0061}
    windows.precision: {min: 0.9028, measured: 0.9329}
    windows.recall: {min: 0.8741, measured: 0.9041}
    windows.f1: {min: 0.8882, measured: 0.9183}
    windows.mean_iou: {min: 0.8820, measured: 0.9121}
    labels.accuracy: {min: 0.7389, measured: 0.7689}
    labels.log_loss: {max: 0.6601, measured: 0.5241}
    mapping.median_abs_error_k: {max: 0.1675, measured: 0.1299}
