# The envelope in ΔT = |indoor − outdoor|: 2 to 30 K.
# Reporting only (role test, fresh seed 8101); every cell is a suite of
# 30 generated rooms with delta_t_k fixed to one value. `thermo sweep` runs it
# (scenarios/README.md, "Sweep files").
schema: thermo-sweep/1
name: delta_t
role: test
seed: 8101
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
parameters:
  - key: delta_t_k
    values: [2, 4, 6, 8, 12, 20, 30]
