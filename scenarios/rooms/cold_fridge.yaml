# A cold object that is not a window: a 6 °C fridge against the wall, one closed window.
schema: thermo-scenario/1
name: cold_fridge
seed: 11
room: {size: [5.5, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 2.8, sill: 0.9, size: [1.4, 1.3], state: closed}
objects:
  - {kind: box, center: [0.45, 3.6, 0.9], size: [0.6, 0.6, 1.8], yaw_deg: 0, temp_c: 6}
stations:
  - {position: [2.8, 2.0, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
