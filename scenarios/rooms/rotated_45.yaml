# Room turned 45° in the world: the data-frame walls are diagonal.
schema: thermo-scenario/1
name: rotated_45
seed: 13
room: {size: [5.5, 4.0, 2.8], yaw_deg: 45}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 1.0, sill: 0.9, size: [1.4, 1.3], state: closed}
  - {id: w2, wall: west, offset: 1.5, sill: 0.9, size: [1.2, 1.3], state: tilted, opening: 0.5}
stations:
  - {position: [2.7, 2.0, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
