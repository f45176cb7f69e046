# Hot computers near a wall (boxes at 35-45 °C) beside a closed window.
schema: thermo-scenario/1
name: hot_computers
seed: 10
room: {size: [6.0, 4.5, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: north, offset: 3.5, sill: 0.9, size: [1.4, 1.3], state: closed}
objects:
  - {kind: box, center: [0.8, 4.1, 0.25], size: [0.2, 0.5, 0.5], yaw_deg: 0, temp_c: 38}
  - {kind: box, center: [1.6, 4.1, 0.25], size: [0.2, 0.5, 0.5], yaw_deg: 0, temp_c: 42}
  - {kind: box, center: [2.4, 4.15, 0.9], size: [0.5, 0.2, 0.4], yaw_deg: 0, temp_c: 35}
  - {kind: box, center: [5.6, 1.5, 0.3], size: [0.5, 0.25, 0.6], yaw_deg: 0, temp_c: 45}
stations:
  - {position: [3.0, 2.0, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
