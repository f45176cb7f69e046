# Tests of scenarios/: scenario and suite files, the room generator, ground
# truth and scoring. All fast (unit).
thermo_test(scenario_test SOURCES scenario_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(ground_truth_test SOURCES ground_truth_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(scoring_test SOURCES scoring_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(generator_test SOURCES generator_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(scenario_fuzz_test SOURCES scenario_fuzz_test.cpp LIBS thermo_scenarios LABELS unit)
# Label fit: training windows from suites and the `thermo fit` report.
thermo_test(training_test SOURCES training_test.cpp LIBS thermo_scenarios LABELS unit)
thermo_test(thresholds_test SOURCES thresholds_test.cpp LIBS thermo_scenarios LABELS unit)
