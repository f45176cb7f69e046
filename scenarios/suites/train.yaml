# Training suite of the label fit (core/label_fit.h, `thermo fit`): a
# domain-randomized draw of generated rooms, wider than the regression and
# test draws in every range the labeling's inputs depend on (room size,
# glazing U, ΔT, season, clutter, heaters, stations and odometry noise, leak
# severity, opening), so the fitted model does not learn one narrow room
# family. Window states balanced (a third each closed, open/tilted, damaged).
# Disjoint from every other suite by its generator seed. Training only.
schema: thermo-suite/1
name: train
role: train
generate:
  count: 120
  seed: 7100
  ranges:
    size_x: [2.6, 14.0]
    size_y: [2.5, 10.0]
    size_z: [2.3, 4.5]
    glazing_u: [0.5, 6.0]
    delta_t_k: [4.0, 32.0]
    cooling_fraction: 0.35
    opening: [0.08, 1.0]
    leak_severity: [0.12, 1.0]
    clutter: [0, 10]
    heaters: [0, 3]
    stations: [1, 3]
    pose_noise_translation_m: [0.0, 0.1]
    pose_noise_rotation_deg: [0.0, 3.0]
    scanner_step_deg: [0.25, 0.35]
    windows_total: [2, 5]
    state_mix: {closed: 0.34, open: 0.17, tilted: 0.16, damaged: 0.33}
