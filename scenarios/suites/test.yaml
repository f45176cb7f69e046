# Test suite: 80 generated rooms from the distribution of the regression
# suite's generated rooms (generator defaults, scanner step 0.25–0.3°). For
# reporting only: nothing is fitted, selected or tuned on it, and no number
# measured on it feeds a choice. Its seed is fixed once and never changed.
schema: thermo-suite/1
name: test
role: test
generate:
  count: 80
  seed: 424242
  ranges:
    scanner_step_deg: [0.25, 0.3]
