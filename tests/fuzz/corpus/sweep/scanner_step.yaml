# The envelope in the scanner's angular step: 0.04° (a real fine scan) to
# 0.5°. Rooms are kept small (3.5–4.5 m × 3–3.5 m, one station, no clutter)
# so that the 0.04° cells stay affordable: the rays grow as 1 / step².
# Reporting only (role test, fresh seed 8106). `thermo sweep` runs it
# (scenarios/README.md, "Sweep files").
schema: thermo-sweep/1
name: scanner_step
role: test
seed: 8106
rooms_per_cell: 4
variants: [robust, paper]
base:
  ranges:
    size_x: [3.5, 4.5]
    size_y: [3.0, 3.5]
    size_z: [2.5, 2.8]
    windows_total: [2, 3]
    clutter: [0, 0]
    heaters: [0, 1]
    stations: [1, 1]
parameters:
  - key: scanner_step_deg
    values: [0.04, 0.08, 0.12, 0.2, 0.3, 0.5]
