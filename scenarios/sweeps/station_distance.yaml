# The envelope in the distance from the (only) station to the nearest wall
# that carries a window: 0.5 to 3 m (the scanner's minimum range is 1.5 m).
# Rooms are large enough for 3 m (6.5–8 m × 5–6.5 m); a draw whose other
# window walls are nearer than the distance is redrawn.
# Reporting only (role test, fresh seed 8107). `thermo sweep` runs it
# (scenarios/README.md, "Sweep files").
schema: thermo-sweep/1
name: station_distance
role: test
seed: 8107
rooms_per_cell: 20
variants: [robust, paper]
base:
  ranges:
    size_x: [6.5, 8.0]
    size_y: [5.0, 6.5]
    size_z: [2.6, 3.0]
    windows_total: [1, 3]
    clutter: [0, 2]
    heaters: [0, 1]
    stations: [1, 1]
    scanner_step_deg: [0.3, 0.3]
    station_wall_clearance_m: 0.4
    max_attempts: 400
parameters:
  - key: station_window_wall_distance_m
    values: [0.5, 0.8, 1.2, 1.6, 2.2, 3.0]
