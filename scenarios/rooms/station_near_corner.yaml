# Station near the north-east corner: two walls at grazing angles, two far away.
schema: thermo-scenario/1
name: station_near_corner
seed: 16
room: {size: [5.5, 4.5, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 1.0, sill: 0.9, size: [1.4, 1.3], state: closed}
  - {id: w2, wall: west, offset: 1.6, sill: 0.9, size: [1.2, 1.3], state: tilted, opening: 0.7}
stations:
  - {position: [4.8, 3.8, 1.2], yaw_deg: 30}
scanner: {step_deg: 0.2}
