# The envelope in the windows' glazing U: 0.5 to 6 W/(m²K).
# Reporting only (role test, fresh seed 8102); every cell is a suite of
# 30 generated rooms with glazing_u fixed to one value. `thermo sweep` runs it
# (scenarios/README.md, "Sweep files").
schema: thermo-sweep/1
name: glazing_u
role: test
seed: 8102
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
  - key: glazing_u
    values: [0.5, 1, 1.5, 2.5, 4, 6]
