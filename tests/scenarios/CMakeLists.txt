# Tests of scenarios/: scenario and suite files, the room generator, ground
# truth and scoring. All fast (unit).
thermo_test(scenario_test SOURCES scenario_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(ground_truth_test SOURCES ground_truth_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(scoring_test SOURCES scoring_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(generator_test SOURCES generator_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(scenario_fuzz_test SOURCES scenario_fuzz_test.cpp LIBS thermo_scenarios LABELS unit)
# Label fit: training windows from suites and the `thermo fit` command (its
# source lives in scenarios/cli/ and is compiled here until main.cpp wires it).
thermo_test(training_test SOURCES training_test.cpp
            ${PROJECT_SOURCE_DIR}/scenarios/cli/fit_command.cpp LIBS thermo_scenarios LABELS unit)
add_executable(fit_run fit_run_main.cpp ${PROJECT_SOURCE_DIR}/scenarios/cli/fit_command.cpp)
target_link_libraries(fit_run PRIVATE thermo_scenarios)
thermo_project_target(fit_run)
