# Issue 5 (session 4) subset of the regression suite: the five hand-written
# one-window rooms plus the first 4 generated rooms (noise-off twin: sub-nonoise).
schema: thermo-suite/1
name: thermal-sub
role: dev
rooms:
  - ../../scenarios/rooms/closed_single.yaml
  - ../../scenarios/rooms/open_single.yaml
  - ../../scenarios/rooms/tilted_single.yaml
  - ../../scenarios/rooms/damaged_low.yaml
  - ../../scenarios/rooms/damaged_high.yaml
generate:
  count: 4
  seed: 1000
  ranges:
    scanner_step_deg: [0.25, 0.3]
