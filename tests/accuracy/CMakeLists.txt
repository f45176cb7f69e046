# End-to-end tests through the `thermo` command and the whole harness.

# thermo_cli_test(<name> SOURCES <files...> [LABELS ...] [TIMEOUT s]): a
# thermo_test linked with thermo_scenarios that runs the built `thermo`
# (THERMO_EXE is its path; the test depends on it).
function(thermo_cli_test name)
  thermo_test(${name} ${ARGN} LIBS thermo_scenarios)
  target_compile_definitions(${name} PRIVATE THERMO_EXE="$<TARGET_FILE:thermo>")
  add_dependencies(${name} thermo)
endfunction()

thermo_cli_test(smoke_suite_test SOURCES smoke_suite_test.cpp LABELS accuracy TIMEOUT 900)
thermo_cli_test(cli_errors_test SOURCES cli_errors_test.cpp LABELS unit)
thermo_cli_test(simulation_id_test SOURCES simulation_id_test.cpp LABELS unit)
# Exit codes of suite and run on tiny rooms, --threads on simulate and run.
thermo_cli_test(cli_exit_codes_test SOURCES cli_exit_codes_test.cpp LABELS accuracy TIMEOUT 900)
# The stress suite (300+ generated rooms): label `slow`, not part of the default
# test command or CI. Run with `ctest --test-dir build -L slow`.
add_test(NAME stress_suite
  COMMAND thermo suite ${PROJECT_SOURCE_DIR}/scenarios/suites/stress.yaml
          --out ${PROJECT_BINARY_DIR}/test_out/stress --no-progress --force)
set_tests_properties(stress_suite PROPERTIES LABELS slow TIMEOUT 7200)
# `thermo suite` resume and thread independence on a 4-room suite.
thermo_cli_test(suite_resume_test SOURCES suite_resume_test.cpp LABELS accuracy TIMEOUT 900)
# The accuracy regression: the regression suite, both variants, against the
# committed thresholds (minutes; label accuracy, not unit).
add_test(NAME accuracy_regression
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression_accuracy.sh $<TARGET_FILE:thermo>
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/accuracy_regression)
# COST: the longest test starts first under `ctest -j`, so the short ones fill
# the other core instead of queueing behind it (ctest has no timing history on
# a clean clone).
set_tests_properties(accuracy_regression PROPERTIES LABELS accuracy TIMEOUT 5400 COST 400)
# The reporting suites against thresholds measured on them (label `slow`: each
# is minutes; run with `ctest --test-dir build -L slow -E stress`). Their bounds
# catch regressions; nothing is chosen on these suites.
foreach(item "test:robust;paper" "shifted_wide:robust" "shifted_geometry:robust"
        "shifted_flow:robust")
  string(REPLACE ":" ";" parts "${item}")
  list(GET parts 0 suite)
  list(SUBLIST parts 1 -1 variants)
  add_test(NAME accuracy_${suite}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/suite_accuracy.sh $<TARGET_FILE:thermo>
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/accuracy_${suite} ${suite}
            ${PROJECT_SOURCE_DIR}/tests/accuracy/thresholds_${suite}.yaml ${variants})
  set_tests_properties(accuracy_${suite} PROPERTIES LABELS slow TIMEOUT 5400)
endforeach()
# `thermo run --model`: a one-window room simulated and labelled with the
# default and with a swapped model (seconds).
thermo_cli_test(label_model_cli_test SOURCES label_model_cli_test.cpp LABELS unit TIMEOUT 300)
# A room record's rerun command (simulate && run && score through the shell,
# `thermo` on PATH) scores the room as the suite recorded it (seconds).
thermo_cli_test(rerun_command_test SOURCES rerun_command_test.cpp LABELS unit TIMEOUT 300)
# Bad input refused with exit 2 before anything is written or allocated.
thermo_cli_test(cli_bad_input_test SOURCES cli_bad_input_test.cpp LABELS unit TIMEOUT 300)
# `thermo suite --shard` and `thermo summarize` on the 4-room resume suite:
# shards summarize to the unsharded summary, concurrent shards, the per-shard
# lock, missing shards, --partial, bad input.
thermo_cli_test(suite_shard_test SOURCES suite_shard_test.cpp LABELS accuracy TIMEOUT 900)
# Atomic dataset folders: mixed folders refused by run and score, a killed
# simulate --force leaves a complete dataset, stale staging folders (about a
# minute: it simulates a coarse room several times).
thermo_cli_test(dataset_atomic_test SOURCES dataset_atomic_test.cpp LABELS unit TIMEOUT 900)
# The faults suite (scenarios/suites/faults.yaml): every fault room recovered
# (same labels as its clean twin) or refused with a message, never silently
# different; clean twins without warnings (label `slow`: about 15 minutes).
# The head-angle time shift goes undetected; --known-silent reports those rooms
# instead of failing on them.
add_test(NAME faults_suite
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/faults/faults_check.py --thermo $<TARGET_FILE:thermo>
          --out ${PROJECT_BINARY_DIR}/test_out/faults
          --known-silent head_angle_shift_small,head_angle_shift_large)
set_tests_properties(faults_suite PROPERTIES LABELS slow TIMEOUT 5400)
# `thermo sweep` on a two-cell sweep of one coarse room per cell (seconds):
# the same sweep.csv for 1 and 2 threads and after a kill and resume.
thermo_cli_test(sweep_cli_test SOURCES sweep_cli_test.cpp LABELS unit TIMEOUT 300)
