# A real single-node Slurm cluster on localhost (munged, slurmctld, slurmd in a
# temporary folder) runs the 4-room resume suite (smoke-sized rooms at 0.3°;
# the one-room smoke suite would leave one of the two tasks empty) as a 2-task
# job array plus the summarize job of tools/slurm/, and the summary must equal
# a local unsharded run's, timings aside. Label `slurm` (CI runs it: every label but `slow`); skipped (code 77)
# only when slurm-wlm and munge are missing and cannot be installed.
add_test(NAME slurm_array
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:thermo>
          ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/accuracy/suites/resume.yaml)
set_tests_properties(slurm_array PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE)
