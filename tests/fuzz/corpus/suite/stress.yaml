# Stress suite: 300 seeded random rooms over wide ranges (bigger rooms, more
# windows and clutter, low and high ΔT, some cooling-season rooms, up to three
# stations). Slow: run it on purpose, not in ctest.
schema: thermo-suite/1
name: stress
role: other
generate:
  count: 300
  seed: 7000
  ranges:
    size_x: [3.0, 12.0]
    size_y: [3.0, 8.0]
    size_z: [2.4, 3.6]
    windows_per_wall: [0, 3]
    windows_total: [1, 8]
    clutter: [0, 10]
    heaters: [0, 3]
    delta_t_k: [6.0, 30.0]
    cooling_fraction: 0.15
    stations: [1, 3]
    scanner_step_deg: [0.25, 0.35]
