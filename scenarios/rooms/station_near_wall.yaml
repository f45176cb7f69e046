# Station 0.6 m from the south wall: the near wall is inside the 1.5 m minimum range.
schema: thermo-scenario/1
name: station_near_wall
seed: 15
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 2.0, sill: 0.9, size: [1.4, 1.3], state: closed}
  - {id: w2, wall: north, offset: 1.5, sill: 0.9, size: [1.4, 1.3], state: open, opening: 0.8}
stations:
  - {position: [2.5, 0.6, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
