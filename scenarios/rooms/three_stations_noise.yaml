# Three stations with odometry noise (0.05 m, 2°) around an occluding cabinet.
schema: thermo-scenario/1
name: three_stations_noise
seed: 18
room: {size: [8.0, 6.0, 3.0]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: north, offset: 1.0, sill: 0.9, size: [1.5, 1.4], state: closed}
  - {id: w2, wall: north, offset: 5.0, sill: 0.9, size: [1.5, 1.4], state: tilted, opening: 0.5}
  - id: w3
    wall: east
    offset: 2.2
    sill: 0.9
    size: [1.4, 1.4]
    state: damaged
    leak: {severity: 0.7, edges: [left, bottom]}
objects:
  - {kind: box, center: [4.0, 3.0, 0.9], size: [2.0, 1.0, 1.8], yaw_deg: 0, temp_c: 21.0}
stations:
  - {position: [2.0, 2.0, 1.2], yaw_deg: 0}
  - {position: [6.0, 2.0, 1.2], yaw_deg: 120}
  - {position: [4.0, 4.8, 1.2], yaw_deg: 240}
scanner: {step_deg: 0.25}
pose_noise: {translation_m: 0.05, rotation_deg: 2.0}
