# Several windows on one wall: three closed windows 0.5 m apart (cluster separation).
schema: thermo-scenario/1
name: wall_three_windows
seed: 7
room: {size: [7.0, 4.5, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 0.6, sill: 0.9, size: [1.5, 1.3], state: closed}
  - {id: w2, wall: south, offset: 2.6, sill: 0.9, size: [1.5, 1.3], state: closed}
  - {id: w3, wall: south, offset: 4.6, sill: 0.9, size: [1.5, 1.3], state: closed}
stations:
  - {position: [3.5, 2.6, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
