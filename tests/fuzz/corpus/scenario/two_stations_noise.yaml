# Two stations with odometry noise (0.05 m, 2°): registration must fix it.
schema: thermo-scenario/1
name: two_stations_noise
seed: 17
room: {size: [7.0, 4.5, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 1.0, sill: 0.9, size: [1.4, 1.3], state: closed}
  - {id: w2, wall: south, offset: 4.5, sill: 0.9, size: [1.4, 1.3], state: open, opening: 0.6}
objects:
  - {kind: box, center: [3.5, 2.3, 0.6], size: [1.2, 0.8, 1.2], yaw_deg: 0, temp_c: 21.5}
stations:
  - {position: [1.8, 2.2, 1.2], yaw_deg: 0}
  - {position: [5.2, 2.4, 1.2], yaw_deg: 90}
scanner: {step_deg: 0.2}
pose_noise: {translation_m: 0.05, rotation_deg: 2.0}
