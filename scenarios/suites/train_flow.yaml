# Training suite of the cross-family fit (`thermo fit
# scenarios/suites/train_flow.yaml scenarios/suites/test.yaml`): train.yaml's
# domain-randomized ranges with every room's thermal field from the flow
# family (docs/physics-families.md) instead of the fingers family. A model
# fitted here and scored on fingers rooms is the reverse direction of
# shifted_flow.yaml. Disjoint from every other suite by its generator seed.
# Training only.
schema: thermo-suite/1
name: train_flow
role: train
generate:
  count: 120
  seed: 7200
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
    model_family_mix: {flow: 1}
