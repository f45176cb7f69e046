# Training suite of the label fit (core/label_fit.h, `thermo fit`): generated
# rooms only, window states balanced (a third each closed, open/tilted,
# damaged), one station and a 0.3° scanner step so each room takes seconds.
# Disjoint from test.yaml by its generator seed.
schema: thermo-suite/1
name: train
role: train
generate:
  count: 48
  seed: 7100
  ranges:
    scanner_step_deg: [0.3, 0.3]
    stations: [1, 1]
    windows_total: [2, 5]
    state_mix: {closed: 0.34, open: 0.17, tilted: 0.16, damaged: 0.33}
