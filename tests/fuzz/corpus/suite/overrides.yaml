schema: thermo-suite/1
name: overrides
role: dev
generate: {count: 2, seed: 5, ranges: {size_x: [3.0, 6.0], stations: [1, 2]}}
scanner: {step_deg: 0.3}
camera: {lens: 48x37, images_per_turn: 9}
