# Shifted suite (generalization, reporting only): 60 generated rooms whose
# ranges are wider than those of train.yaml and regression.yaml in every
# dimension — sizes, glazing, ΔT and season, clutter, heaters, stations and
# pose noise, leak severity and opening, window geometry, wall thickness,
# facade distance, near-wall stations, French doors and camera noise. Nothing
# is fitted, selected or tuned on it. Its seed is fixed once and never changed.
schema: thermo-suite/1
name: shifted_wide
role: shifted
generate:
  count: 60
  seed: 515151
  ranges:
    size_x: [2.6, 14.0]
    size_y: [2.5, 10.0]
    size_z: [2.3, 4.5]
    windows_per_wall: [0, 3]
    windows_total: [1, 8]
    window_width: [0.4, 2.6]
    window_height: [0.6, 2.0]
    sill: [0.2, 1.3]
    glazing_u: [0.6, 5.8]
    opening: [0.1, 1.0]
    leak_severity: [0.15, 1.0]
    leak_edges: [1, 4]
    clutter: [0, 10]
    clutter_size: [0.2, 2.0]
    clutter_height: [0.3, 2.2]
    clutter_temp_offset_k: [-3.0, 6.0]
    heaters: [0, 3]
    heater_temp_c: [35.0, 75.0]
    indoor_c: [16.0, 27.0]
    delta_t_k: [5.0, 30.0]
    cooling_fraction: 0.3
    stations: [1, 3]
    pose_noise_translation_m: [0.0, 0.1]
    pose_noise_rotation_deg: [0.0, 3.0]
    scanner_step_deg: [0.22, 0.35]
    wall_thickness: [0.12, 0.6]
    facade_distance: [3.0, 40.0]
    station_wall_clearance_m: 0.45
    window_gap_m: 0.08
    french_door_fraction: 0.15
    french_door_height: [2.0, 2.4]
    camera_netd_k: [0.05, 0.2]
