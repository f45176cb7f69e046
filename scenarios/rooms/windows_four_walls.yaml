# Windows on different walls: one per wall, all four states.
schema: thermo-scenario/1
name: windows_four_walls
seed: 8
room: {size: [6.0, 5.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: s1, wall: south, offset: 2.0, sill: 0.9, size: [1.4, 1.2], state: closed}
  - {id: e1, wall: east, offset: 1.5, sill: 0.9, size: [1.2, 1.2], state: open, opening: 0.7}
  - {id: n1, wall: north, offset: 2.5, sill: 0.9, size: [1.4, 1.2], state: tilted, opening: 0.5}
  - id: w1
    wall: west
    offset: 1.8
    sill: 0.9
    size: [1.2, 1.2]
    state: damaged
    leak: {severity: 0.7, edges: [bottom, left]}
stations:
  - {position: [3.0, 2.5, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
