# Shifted suite (generalization, reporting only): 60 generated rooms with the
# geometry the default generator never draws — walls 0.12–0.6 m thick, French
# doors (sill 0, 2.0–2.5 m tall), panorama windows up to 3.2 m wide, windows
# down to 0.05 m apart (the default keeps 0.15 m), halls up to 16 m long,
# stations down to 0.35 m from a wall (the default keeps 0.8 m) —
# and the other ranges moderately wider than train.yaml's and
# regression.yaml's. Nothing is fitted, selected or tuned on it. Its seed is
# fixed once and never changed.
schema: thermo-suite/1
name: shifted_geometry
role: shifted
generate:
  count: 60
  seed: 626262
  ranges:
    size_x: [3.0, 16.0]
    size_y: [2.8, 8.0]
    size_z: [2.4, 4.0]
    windows_per_wall: [0, 3]
    windows_total: [1, 7]
    window_width: [0.5, 3.2]
    window_height: [0.7, 1.9]
    sill: [0.3, 1.2]
    glazing_u: [0.7, 4.0]
    opening: [0.2, 1.0]
    leak_severity: [0.2, 1.0]
    leak_edges: [1, 4]
    clutter: [0, 8]
    clutter_size: [0.25, 1.7]
    clutter_height: [0.35, 2.1]
    clutter_temp_offset_k: [-2.0, 4.0]
    heaters: [0, 3]
    heater_temp_c: [38.0, 70.0]
    indoor_c: [17.0, 25.0]
    delta_t_k: [6.0, 28.0]
    cooling_fraction: 0.15
    stations: [1, 3]
    pose_noise_translation_m: [0.0, 0.07]
    pose_noise_rotation_deg: [0.0, 2.5]
    scanner_step_deg: [0.22, 0.32]
    wall_thickness: [0.12, 0.6]
    facade_distance: [2.0, 30.0]
    station_wall_clearance_m: 0.35
    window_gap_m: 0.05
    french_door_fraction: 0.35
    french_door_height: [2.0, 2.5]
    camera_netd_k: [0.05, 0.15]
