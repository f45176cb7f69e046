# Two cells of one small one-station room each at a coarse 0.5° scanner step,
# robust only, so that a whole sweep takes seconds: sweep_cli_test runs it on
# 1 and 2 threads and kills and resumes it.
schema: thermo-sweep/1
name: tiny
role: other
seed: 9901
rooms_per_cell: 1
variants: [robust]
base:
  ranges:
    size_x: [3.5, 4.0]
    size_y: [3.0, 3.5]
    size_z: [2.5, 2.7]
    windows_total: [1, 2]
    clutter: [0, 0]
    heaters: [0, 0]
    stations: [1, 1]
    scanner_step_deg: [0.5, 0.5]
parameters:
  - key: delta_tk
    values: [8, 20]
