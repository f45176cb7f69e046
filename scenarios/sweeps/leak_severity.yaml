# The envelope in leak severity, damaged windows only: 0.05 to 1.
# Reporting only (role test, fresh seed 8103); every cell is a suite of
# 30 generated rooms with leak_severity fixed to one value. `thermo sweep` runs it
# (scenarios/README.md, "Sweep files").
schema: thermo-sweep/1
name: leak_severity
role: test
seed: 8103
rooms_per_cell: 30
variants: [robust, paper]
base:
  ranges:
    size_x: [4.0, 6.0]
    size_y: [3.0, 5.0]
    size_z: [2.6, 3.0]
    windows_total: [2, 4]
    clutter: [0, 3]
    heaters: [0, 1]
    stations: [1, 1]
    scanner_step_deg: [0.3, 0.3]
    state_mix: {damaged: 1}
parameters:
  - key: leak_severity
    values: [0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1]
