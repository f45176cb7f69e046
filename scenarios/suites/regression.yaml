# Regression suite: every hand-written room (each tests one thing; see the
# comment at the top of each file) plus 60 seeded random rooms.
schema: thermo-suite/1
name: regression
role: dev
rooms:
  - ../rooms/smoke_two_windows.yaml
  - ../rooms/closed_single.yaml
  - ../rooms/open_single.yaml
  - ../rooms/tilted_single.yaml
  - ../rooms/damaged_low.yaml
  - ../rooms/damaged_high.yaml
  - ../rooms/wall_three_windows.yaml
  - ../rooms/windows_four_walls.yaml
  - ../rooms/heater_under_window.yaml
  - ../rooms/hot_computers.yaml
  - ../rooms/cold_fridge.yaml
  - ../rooms/heavy_clutter.yaml
  - ../rooms/rotated_45.yaml
  - ../rooms/rotated_3.yaml
  - ../rooms/station_near_wall.yaml
  - ../rooms/station_near_corner.yaml
  - ../rooms/two_stations_noise.yaml
  - ../rooms/three_stations_noise.yaml
  - ../rooms/low_dt_8k.yaml
  - ../rooms/high_dt_25k.yaml
  - ../rooms/cooling_season.yaml
  - ../rooms/lab_four_windows.yaml
generate:
  count: 60
  seed: 1000
  ranges:
    scanner_step_deg: [0.25, 0.3]
