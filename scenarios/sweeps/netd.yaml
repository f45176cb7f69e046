# The envelope in the thermal camera's temporal noise (NETD, 1σ): 0.02 to 0.5 K.
# Reporting only (role test, fresh seed 8105); every cell is a suite of
# 30 generated rooms with camera_netd_k fixed to one value. `thermo sweep` runs it
# (scenarios/README.md, "Sweep files").
schema: thermo-sweep/1
name: netd
role: test
seed: 8105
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
  - key: camera_netd_k
    values: [0.02, 0.05, 0.08, 0.15, 0.3, 0.5]
