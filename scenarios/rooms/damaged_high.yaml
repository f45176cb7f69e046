# State: a badly damaged window leaking along three edges (severity 0.9).
schema: thermo-scenario/1
name: damaged_high
seed: 6
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - id: w1
    wall: north
    offset: 1.8
    sill: 0.9
    size: [1.4, 1.3]
    state: damaged
    glazing_u: 2.8
    leak: {severity: 0.9, edges: [top, left, right]}
stations:
  - {position: [2.5, 1.8, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
