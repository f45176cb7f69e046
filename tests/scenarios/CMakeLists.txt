# Tests of scenarios/: scenario and suite files, the room generator, ground
# truth and scoring. All fast (unit).
thermo_test(scenario_test SOURCES scenario_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(ground_truth_test SOURCES ground_truth_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(scoring_test SOURCES scoring_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(generator_test SOURCES generator_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(scenario_fuzz_test SOURCES scenario_fuzz_test.cpp LIBS thermo_scenarios LABELS unit)
# The room memory estimate and budget (thermo simulate/suite --max-memory).
thermo_test(memory_budget_test SOURCES memory_budget_test.cpp LIBS thermo_scenarios LABELS unit)
# Label fit: training windows from suites and the `thermo fit` report.
thermo_test(training_test SOURCES training_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(thresholds_test SOURCES thresholds_test.cpp LIBS thermo_scenarios LABELS unit)
# `thermo report`: the OSMesa renders (unit) and the page over a one-room suite
# (seconds), and the page in headless Chromium (label report; skipped with exit
# 77 when chromium is not installed, as tools/setup.sh installs it in CI).
thermo_test(report_render_test SOURCES report_render_test.cpp LIBS thermo_scenarios LABELS unit)
# The 3D view's payload: decimation cap, quantization, recorded posteriors.
thermo_test(report_view3d_test SOURCES report_view3d_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(report_page_test SOURCES report_page_test.cpp LIBS thermo_scenarios LABELS unit report
            TIMEOUT 300)
add_test(NAME report_chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_chromium_test.sh $<TARGET_FILE:thermo>
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/report_chromium)
set_tests_properties(report_chromium PROPERTIES LABELS report SKIP_RETURN_CODE 77 TIMEOUT 300)
# tools/suite_table.py (python3 standard library only).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME suite_table_test
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/suite_table_test.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(suite_table_test PROPERTIES LABELS unit TIMEOUT 60)
endif()
# The label model file (thermo-label-model/1): the committed default, round
# trips, errors; result.json's labeled flag.
thermo_test(label_model_file_test SOURCES label_model_file_test.cpp LIBS thermo_scenarios
            LABELS unit)
# The built-in label model's posteriors against a direct transcription, and its
# labels of synthetic windows.
thermo_test(default_label_model_test SOURCES default_label_model_test.cpp LIBS thermo_scenarios
            LABELS unit)
# Sweep files (thermo-sweep/1), the sweep's intervals and crossings, the
# generator's station-to-window-wall distance.
thermo_test(sweep_test SOURCES sweep_test.cpp LIBS thermo_scenarios LABELS unit)
