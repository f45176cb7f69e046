# Room turned 3°: nearly axis-aligned walls (a trap for axis-extreme wall search).
schema: thermo-scenario/1
name: rotated_3
seed: 14
room: {size: [5.5, 4.0, 2.8], yaw_deg: 3}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: east, offset: 1.4, sill: 0.9, size: [1.2, 1.3], state: closed}
  - id: w2
    wall: north
    offset: 2.0
    sill: 0.9
    size: [1.4, 1.3]
    state: damaged
    leak: {severity: 0.6, edges: [top, right]}
stations:
  - {position: [2.7, 2.0, 1.2], yaw_deg: 10}
scanner: {step_deg: 0.2}
